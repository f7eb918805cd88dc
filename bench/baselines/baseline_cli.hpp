#pragma once
// What every baseline tool shares (not library API): its peak memory for the JSON line it prints, and a main()
// body that parses the command line and maps errors to vtrecon's exit codes (2: bad input, 1: the run failed).
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include <vtrecon/error.hpp>

namespace vtrecon::baseline {

// Peak resident set of this process, MiB (ru_maxrss is in KiB on Linux).
inline double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

inline double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Prints the tool's one JSON line with its peak memory added; the exit code of a finished run.
inline int report(nlohmann::json line) {
  line["peak_rss_mib"] = peak_rss_mib();
  std::cout << line.dump() << '\n';
  return 0;
}

// Parses argv into `app`, then returns run()'s exit code. Errors go to stderr prefixed with the tool's name.
// Some libraries (the Gmsh 4.8 API) throw their last error message as a bare std::string: `context` names what it
// was working on for that message.
template <class Run>
int run_main(CLI::App& app, int argc, char** argv, const std::string& tool, const std::string& context, Run&& run) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // bad arguments are bad input: exit 2 like vtrecon
  }
  try {
    return run();
  } catch (const InputError& e) {
    std::cerr << tool << ": " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << tool << ": " << e.what() << '\n';
    return 1;
  } catch (const std::string& e) {
    std::cerr << tool << ": failed on " << context << ": " << e << '\n';
    return 1;
  }
}

}  // namespace vtrecon::baseline
