vtrecon_add_test(test_biomech
  SOURCES test_phantom.cpp test_phantom_defects.cpp mesh_queries.cpp
  LIBS vtrecon_biomech vtrecon_mesh CGAL::CGAL)

vtrecon_add_test(test_biomech_fem
  SOURCES test_fem.cpp test_tongue_model.cpp
  LIBS vtrecon_biomech vtrecon_mesh)
