vtrecon_add_test(test_viewer_offscreen
  SOURCES test_render_meshes.cpp test_camera.cpp test_plots.cpp test_sequence.cpp test_badin.cpp test_render_cli.cpp test_frame_section_plots.cpp
  LIBS vtrecon_viewer_offscreen vtrecon_biomech vtrecon_mesh)
