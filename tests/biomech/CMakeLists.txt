vtrecon_add_test(test_biomech
  SOURCES test_phantom.cpp test_phantom_defects.cpp mesh_queries.cpp
  LIBS vtrecon_biomech vtrecon_mesh CGAL::CGAL)

vtrecon_add_test(test_biomech_fem
  SOURCES test_fem.cpp test_tongue_model.cpp
  LIBS vtrecon_biomech vtrecon_mesh)

# The tongue under each muscle (minutes on a loaded machine).
vtrecon_add_test(test_biomech_tongue
  SOURCES test_tongue_muscles.cpp test_simulate.cpp
  LIBS vtrecon_biomech vtrecon_mesh)
