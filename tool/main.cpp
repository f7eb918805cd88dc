// vtrecon: the command-line tool. Exit codes: 0 success, 1 the run failed, 2 bad usage or bad input.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include <vtrecon/error.hpp>

#ifndef VTRECON_VERSION
#define VTRECON_VERSION "0.0.0"
#endif

int main(int argc, char** argv) {
  CLI::App app{"vtrecon " VTRECON_VERSION
               " - reconstruct the vocal tract (the air between articulator meshes) as watertight, labelled "
               "surfaces and tetrahedral meshes"};
  app.set_version_flag("--version", std::string("vtrecon ") + VTRECON_VERSION);
  app.require_subcommand(1);
  std::string level = "info";
  bool quiet = false, verbose = false;
  app.add_option("--log-level", level, "Log level on stderr: trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.add_flag("-q,--quiet", quiet, "Only warnings and errors on stderr");
  app.add_flag("-v,--verbose", verbose, "Debug output on stderr");

  vtrecon::tool::Action action;
  vtrecon::tool::register_check(app, action);
  vtrecon::tool::register_reconstruct(app, action);
  vtrecon::tool::register_bench(app, action);
  vtrecon::tool::register_phantom(app, action);
  vtrecon::tool::register_compare(app, action);
  vtrecon::tool::register_acoustics(app, action);
  vtrecon::tool::register_acoustics3d(app, action);
  vtrecon::tool::register_quality(app, action);
  vtrecon::tool::register_volume(app, action);
  vtrecon::tool::register_render(app, action);
  vtrecon::tool::register_sequence(app, action);
  vtrecon::tool::register_simulate(app, action);

  // Logs go to stderr so that --json reports on stdout stay machine-readable.
  auto logger = spdlog::stderr_color_mt("vtrecon");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%^[%l]%$ %v");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (verbose) level = "debug";
  if (quiet) level = "warn";
  spdlog::set_level(spdlog::level::from_str(level));
  try {
    return action ? action() : 2;
  } catch (const vtrecon::InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const vtrecon::RunError& e) {
    spdlog::error("{}", e.what());
    return 1;
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return 1;
  }
}
