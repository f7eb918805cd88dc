vtrecon_add_test(test_geom
  SOURCES
    test_embree_scene.cpp
    test_slice_mesh.cpp
  LIBS vtrecon_geom)
