vtrecon_add_test(test_acoustics
  SOURCES test_area_function.cpp test_tube_model.cpp test_reference_formants.cpp test_synthesis.cpp
  LIBS vtrecon_acoustics PkgConfig::SNDFILE)
