vtrecon_add_test(test_geom
  SOURCES
    test_embree_scene.cpp
  LIBS vtrecon_geom)
