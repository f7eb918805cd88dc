# acoustics: area functions, transmission-line model, formants, synthesis (DESIGN.md section 8). SI units inside.
add_library(vtrecon_acoustics
  src/area_function.cpp
  src/tube_model.cpp
  src/find_formants.cpp
  src/synthesize_vowel.cpp
  src/synthesize_vowel_3d.cpp
  src/wall_pressure.cpp
  src/plot_canvas.cpp
  src/plot_spectrum.cpp
  src/analyse_tract.cpp
  src/write_frame_acoustics.cpp
  src/acoustic_mesh.cpp
  src/helmholtz_assembly.cpp
  src/helmholtz_solver.cpp
  src/helmholtz_modes.cpp
  src/helmholtz_formants.cpp
  src/write_pressure_vtu.cpp
  src/analyse_cavity_3d.cpp
  src/plot_transfer_comparison.cpp
  src/compare_1d_3d.cpp
  src/synthesize_utterance.cpp
  src/radiation_domain.cpp
)
target_include_directories(vtrecon_acoustics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vtrecon_acoustics PUBLIC vtrecon_cavity nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::SNDFILE PkgConfig::FFTW3 PkgConfig::CAIRO)
vtrecon_warnings(vtrecon_acoustics)

# 3D Helmholtz (acoustic_mesh, helmholtz_*): SuiteSparse UMFPACK through Eigen's UmfPackSupport, Spectra, TBB.
find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_path(SPECTRA_INCLUDE_DIR Spectra/SymGEigsShiftSolver.h REQUIRED)
target_include_directories(vtrecon_acoustics PRIVATE ${UMFPACK_INCLUDE_DIR} ${SPECTRA_INCLUDE_DIR})
target_link_libraries(vtrecon_acoustics PUBLIC vtrecon_mesh PRIVATE ${UMFPACK_LIBRARY} TBB::tbb)
