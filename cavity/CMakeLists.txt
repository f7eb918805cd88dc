# cavity: slicing grids, cross-sections, boundary detection (GB, CF, LoS, GC), lofting, reconstruction driver.
# Sources live in rooms that follow the pipeline (docs/architecture.md); public headers stay in one folder,
# include/vtrecon/cavity/, so clients include <vtrecon/cavity/NAME.hpp> whatever room the code is in.
add_library(vtrecon_cavity
  # grid/: slicing grids, midline and symmetry-plane estimates, landmarks, the Section type
  src/grid/estimate_midline.cpp
  src/grid/estimate_symmetry_plane.cpp
  src/grid/trace_clearance_path.cpp
  src/grid/section.cpp
  src/grid/slicing_grid.cpp
  src/grid/validate_landmarks.cpp
  # boundary/: per-plane boundary detection: GB, CF, LoS, GC, sealing, and what they share
  src/boundary/boundary_booleans.cpp
  src/boundary/boundary_common.cpp
  src/boundary/curve_seal.cpp
  src/boundary/detect_boundary_cf.cpp
  src/boundary/detect_boundary_gb.cpp
  src/boundary/detect_boundary_gc.cpp
  src/boundary/detect_boundary_los.cpp
  src/boundary/detect_boundary_sealed.cpp
  src/boundary/drop_touching_polygons.cpp
  src/boundary/gc_snap_rings.cpp
  src/boundary/tract_polygon.cpp
  # loft/: lofting: tube, branching, refinement, certification, remeshing
  src/loft/certify_surface.cpp
  src/loft/loft_branching.cpp
  src/loft/loft_cgal2d.cpp
  src/loft/loft_tube.cpp
  src/loft/refine_sections.cpp
  src/loft/remesh_surface.cpp
  # frame/: frame and sequence drivers, options, JSON, stretches, frame outputs
  src/frame/detect_sections.cpp
  src/frame/find_stretches.cpp
  src/frame/loft_stretches.cpp
  src/frame/frame_outputs.cpp
  src/frame/reconstruct_frame.cpp
  src/frame/reconstruct_options.cpp
  src/frame/reconstruct_sequence.cpp
  src/frame/section_json.cpp
  src/frame/sections_file_json.cpp
  src/frame/stretch_report.cpp
  src/frame/write_frame_files.cpp
  # compare/: comparison with ground truth
  src/compare/compare_near_walls.cpp
  src/compare/compare_sections.cpp
  src/compare/compare_stretch_volume.cpp
  src/compare/compare_surfaces.cpp
  src/compare/compare_frame_with_truth.cpp
  src/compare/load_ground_truth.cpp
)
target_include_directories(vtrecon_cavity PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vtrecon_cavity PUBLIC vtrecon_mesh PRIVATE CGAL::CGAL TBB::tbb)
vtrecon_warnings(vtrecon_cavity)
