vtrecon_add_test(test_biomech
  SOURCES test_phantom.cpp mesh_queries.cpp
  LIBS vtrecon_biomech vtrecon_mesh CGAL::CGAL)
