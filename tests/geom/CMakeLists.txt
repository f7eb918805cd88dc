vtrecon_add_test(test_geom
  SOURCES
    test_embree_scene.cpp
    test_slice_mesh.cpp
    test_intersection_area.cpp
    test_point_segment.cpp
    test_rigid_transform.cpp
    test_plane_from_point_normal.cpp
    test_ray_fan.cpp
  LIBS vtrecon_geom)
