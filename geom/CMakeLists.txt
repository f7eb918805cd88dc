# geom: plain geometric types (planes, 2D polygons), Embree acceleration, plane slicing, ray casting.
add_library(vtrecon_geom
  src/plane.cpp
  src/plane_from_point_normal.cpp
  src/rigid_transform.cpp
  src/ray_fan.cpp
  src/embree_scene.cpp
  src/slice_mesh.cpp
  src/polygon.cpp
  src/intersection_area.cpp
  src/deadline.cpp
)
target_include_directories(vtrecon_geom PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vtrecon_geom PUBLIC Eigen3::Eigen PRIVATE embree TBB::tbb)
vtrecon_warnings(vtrecon_geom)
