# mesh: the triangle-mesh type, IO (assimp + our writers), FEM surface extraction, checks (CGAL PMP), scenes.
add_library(vtrecon_mesh
  src/labels.cpp
)
target_include_directories(vtrecon_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vtrecon_mesh PUBLIC vtrecon_geom nlohmann_json::nlohmann_json PRIVATE assimp::assimp CGAL::CGAL TBB::tbb)
vtrecon_warnings(vtrecon_mesh)
