vtrecon_add_test(test_viewer_offscreen
  SOURCES test_render_meshes.cpp test_camera.cpp test_plots.cpp test_sequence.cpp test_badin.cpp test_render_cli.cpp test_frame_section_plots.cpp
    test_tract_frame_from_openings.cpp test_load_plane_draws.cpp
  LIBS vtrecon_viewer_offscreen vtrecon_biomech vtrecon_mesh)
