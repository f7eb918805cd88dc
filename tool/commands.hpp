#pragma once
// Each subcommand lives in its own cmd_<name>.cpp and registers itself on the CLI11 app.
// A command's callback throws vtrecon::InputError (exit 2) or vtrecon::RunError (exit 1); main() maps them.
#include <CLI/CLI.hpp>
#include <functional>

namespace vtrecon::tool {

// Registered subcommands store their action here; main runs the one that was selected.
using Action = std::function<int()>;

void register_check(CLI::App& app, Action& action);
void register_phantom(CLI::App& app, Action& action);
void register_compare(CLI::App& app, Action& action);
void register_acoustics(CLI::App& app, Action& action);
void register_acoustics3d(CLI::App& app, Action& action);
void register_quality(CLI::App& app, Action& action);
void register_volume(CLI::App& app, Action& action);
void register_render(CLI::App& app, Action& action);
void register_reconstruct(CLI::App& app, Action& action);
void register_bench(CLI::App& app, Action& action);
void register_sequence(CLI::App& app, Action& action);
void register_simulate(CLI::App& app, Action& action);

}  // namespace vtrecon::tool
