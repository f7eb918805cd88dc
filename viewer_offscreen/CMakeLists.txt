# viewer_offscreen: off-screen pictures (OSMesa renders, cairo plots, PNG sequences); client of cavity/.
add_library(vtrecon_viewer_offscreen
  src/palette.cpp
  src/image.cpp
  src/camera.cpp
  src/tract_frame_from_openings.cpp
  src/render_meshes.cpp
  src/render_scene.cpp
  src/load_plane_draws.cpp
  src/plot_section.cpp
  src/plot_area_function.cpp
  src/render_sequence.cpp
  src/write_standard_pictures.cpp
  src/frame_section_plots.cpp
  src/write_frame_pictures.cpp
  src/plot_time_series.cpp
  src/render_surface_field.cpp
)
target_include_directories(vtrecon_viewer_offscreen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vtrecon_viewer_offscreen PUBLIC vtrecon_cavity
  PRIVATE PkgConfig::OSMESA PkgConfig::CAIRO PNG::PNG)
vtrecon_warnings(vtrecon_viewer_offscreen)
