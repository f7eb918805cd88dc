# mesh: the triangle-mesh type, IO (assimp + our writers), FEM surface extraction, checks (CGAL PMP), scenes.
add_library(vtrecon_mesh
  src/labels.cpp
  src/scene.cpp
  src/weld.cpp
  src/io.cpp
  src/check.cpp
  src/signed_volume.cpp
  src/append_meshes.cpp
  src/is_closed_manifold.cpp
  src/self_intersections.cpp
  src/scene_io.cpp
  src/fem_io.cpp
  src/tet_mesh.cpp
  src/tetrahedralize.cpp
  src/tet_quality.cpp
  src/write_tet_mesh.cpp
  src/write_tet_mesh_files.cpp
  src/tetrahedralize_to_files.cpp
  src/read_tet_mesh.cpp
  src/sequence_io.cpp
  src/map_boundary_nodes.cpp
  src/deform_tet_mesh.cpp
  src/untangle_tet_mesh.cpp
  src/output_manifest.cpp
  src/validate_scene.cpp
)
target_include_directories(vtrecon_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vtrecon_mesh PUBLIC vtrecon_geom nlohmann_json::nlohmann_json PRIVATE assimp::assimp CGAL::CGAL TBB::tbb OpenSSL::Crypto)
vtrecon_warnings(vtrecon_mesh)
