# The vtrecon command-line tool: one cmd_<name>.cpp per subcommand.
add_executable(vtrecon
  main.cpp
  cmd_check.cpp
  cmd_compare.cpp
  cmd_acoustics.cpp
  cmd_acoustics3d.cpp
  cmd_quality.cpp
  cmd_volume.cpp
  cmd_phantom.cpp
  cmd_render.cpp
  cmd_reconstruct.cpp
  cmd_bench.cpp
  cmd_simulate.cpp
  progress.cpp
  cmd_sequence.cpp
  sequence_manifest.cpp
  sequence_frames.cpp
  sequence_volume.cpp
  sequence_series.cpp
  sequence_movie.cpp
  output_staging.cpp
)
target_compile_definitions(vtrecon PRIVATE VTRECON_VERSION="${PROJECT_VERSION}")
target_link_libraries(vtrecon PRIVATE vtrecon_mesh vtrecon_cavity vtrecon_acoustics vtrecon_biomech
  vtrecon_viewer_offscreen CLI11::CLI11 spdlog::spdlog)
vtrecon_warnings(vtrecon)
