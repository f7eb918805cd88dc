# mesh module tests. Core (IO, welding, checks, FEM surfaces, scenes) in test_mesh.
vtrecon_add_test(test_mesh
  SOURCES test_io.cpp test_check.cpp test_fem.cpp test_scene.cpp test_signed_volume.cpp test_append_meshes.cpp test_write_tet_mesh_files.cpp test_write_file_atomic.cpp
  LIBS vtrecon_mesh)
# The self-intersection broad phase against brute force with CGAL's exact predicates.
vtrecon_add_test(test_self_intersections
  SOURCES test_self_intersections.cpp
  LIBS vtrecon_mesh CGAL::CGAL)
# Volume meshing (Mesh_3), tet quality, exports read back by gmsh and meshio, `vtrecon quality`.
vtrecon_add_test(test_volume
  SOURCES test_volume_mesh.cpp test_volume_quality.cpp test_volume_export.cpp test_read_physical_names.cpp
  LIBS vtrecon_mesh)
# Sequence files (issue 17): round trip, validation, schema.
vtrecon_add_test(test_sequence_io
  SOURCES test_sequence_io.cpp
  LIBS vtrecon_mesh)
# The deforming tet mesh (issue 17): affine reproduction, boundary on the surface, remesh bound.
vtrecon_add_test(test_deform_tet_mesh
  SOURCES test_deform_tet_mesh.cpp
  LIBS vtrecon_mesh)
