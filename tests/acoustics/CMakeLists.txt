vtrecon_add_test(test_acoustics
  SOURCES test_area_function.cpp test_tube_model.cpp test_reference_formants.cpp test_synthesis.cpp
  LIBS vtrecon_acoustics PkgConfig::SNDFILE)
# 3D Helmholtz: analytic cylinder ducts (structured meshes), bad input, gmsh-made meshes read by name.
vtrecon_add_test(test_acoustics3d
  SOURCES test_helmholtz_cylinder.cpp test_helmholtz_gmsh.cpp
  LIBS vtrecon_acoustics)

# The time-domain synthesis of a moving tract (issue 17), cross-checked with Praat.
vtrecon_add_test(test_synthesize_utterance
  SOURCES test_synthesize_utterance.cpp
  LIBS vtrecon_acoustics)

# The radiation outlet (half-ball beyond a baffle, Bayliss-Turkel ABC) on the analytic cylinder.
vtrecon_add_test(test_acoustics_radiation
  SOURCES test_helmholtz_radiation.cpp
  LIBS vtrecon_acoustics)

# 3D against 1D on the phantom tract (coarse mesh), the 3D vowel (libsndfile, Praat) and the |p| wall pictures.
vtrecon_add_test(test_acoustics3d_phantom
  SOURCES test_acoustics3d_phantom.cpp
  LIBS vtrecon_acoustics vtrecon_biomech vtrecon_viewer_offscreen PkgConfig::SNDFILE)

# The free-field (unflanged) radiation outlet on the analytic cylinder: end correction 0.61 a.
vtrecon_add_test(test_acoustics_free_field
  SOURCES test_helmholtz_free_field.cpp
  LIBS vtrecon_acoustics)
