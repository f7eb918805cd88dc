vtrecon_add_test(test_geom
  SOURCES
    test_embree_scene.cpp
    test_slice_mesh.cpp
    test_intersection_area.cpp
    test_point_segment.cpp
  LIBS vtrecon_geom)
