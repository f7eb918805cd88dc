# biomech: scene sources (phantom generator, sequences, kinematic drivers); client of cavity/ (DESIGN.md section 8).
add_library(vtrecon_biomech
  src/area_function_mm.cpp
  src/make_phantom.cpp
  src/phantom_defects.cpp
  src/phantom_boolean.cpp
  src/write_phantom.cpp
  src/hex_mooney_rivlin.cpp
  src/quasi_static_solver.cpp
  src/read_muscle_macros.cpp
  src/tongue_model.cpp
  src/jaw_kinematics.cpp
  src/rigid_contact.cpp
  src/tongue_simulation.cpp
  src/simulation_config.cpp
  src/simulate_sequence.cpp
)
target_include_directories(vtrecon_biomech PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# SuiteSparse CHOLMOD (Debian libsuitesparse-dev) through Eigen's CholmodSupport, for the FEM Newton steps.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
target_include_directories(vtrecon_biomech PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(vtrecon_biomech PRIVATE ${CHOLMOD_LIBRARY})
target_link_libraries(vtrecon_biomech PUBLIC vtrecon_cavity vtrecon_mesh PRIVATE CGAL::CGAL)
vtrecon_warnings(vtrecon_biomech)
