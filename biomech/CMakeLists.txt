# biomech: scene sources (phantom generator, sequences, kinematic drivers); client of cavity/ (DESIGN.md section 8).
add_library(vtrecon_biomech
  src/area_function.cpp
  src/make_phantom.cpp
  src/phantom_defects.cpp
  src/phantom_boolean.cpp
  src/write_phantom.cpp
)
target_include_directories(vtrecon_biomech PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vtrecon_biomech PUBLIC vtrecon_cavity vtrecon_mesh PRIVATE CGAL::CGAL)
vtrecon_warnings(vtrecon_biomech)
