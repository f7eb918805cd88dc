# mesh module tests. Core (IO, welding, checks, FEM surfaces, scenes) in test_mesh.
vtrecon_add_test(test_mesh
  SOURCES test_io.cpp test_check.cpp test_fem.cpp test_scene.cpp
  LIBS vtrecon_mesh)
