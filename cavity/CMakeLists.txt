# cavity: slicing grids, cross-sections, boundary detection (GB, CF, LoS, GC), lofting, reconstruction driver.
add_library(vtrecon_cavity
  src/section.cpp
  src/slicing_grid.cpp
  src/estimate_midline.cpp
  src/estimate_symmetry_plane.cpp
  src/loft_cgal2d.cpp
  src/loft_tube.cpp
  src/loft_branching.cpp
  src/refine_sections.cpp
  src/find_stretches.cpp
  src/drop_touching_polygons.cpp
  src/certify_surface.cpp
  src/compare_surfaces.cpp
  src/remesh_surface.cpp
  src/boundary_booleans.cpp
  src/boundary_common.cpp
  src/detect_boundary_gb.cpp
  src/detect_boundary_cf.cpp
  src/detect_boundary_gc.cpp
  src/detect_boundary_los.cpp
  src/detect_boundary_sealed.cpp
  src/validate_landmarks.cpp
  src/reconstruct_frame.cpp
  src/reconstruct_sequence.cpp
  src/reconstruct_options.cpp
  src/section_json.cpp
  src/compare_sections.cpp
  src/compare_near_walls.cpp
  src/frame_outputs.cpp
  src/load_ground_truth.cpp
  src/compare_stretch_volume.cpp
  src/stretch_report.cpp
  src/sections_file_json.cpp
)
target_include_directories(vtrecon_cavity PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vtrecon_cavity PUBLIC vtrecon_mesh PRIVATE CGAL::CGAL TBB::tbb)
vtrecon_warnings(vtrecon_cavity)
