#pragma once
// Shared by the libFuzzer harnesses: the readers take paths, so each input is written to a file of the right
// extension in a per-process folder under /dev/shm (memory, no disk wear) and read back by the real reader.
// Only vtrecon::Error may escape a reader (the library's contract, error.hpp); anything else -- another
// exception type, a crash, a sanitizer report, a huge allocation (-rss_limit_mb, -malloc_limit_mb) -- is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include <vtrecon/error.hpp>

namespace vtrecon::fuzz {

inline std::filesystem::path scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
    std::filesystem::path d = std::filesystem::path(base) / ("vtrecon_fuzz_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::filesystem::path write_input(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path p = scratch_dir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

// Runs f; a vtrecon::Error is the expected outcome for bad input, anything else aborts (a finding).
template <class F>
void expect_only_vtrecon_errors(F&& f) {
  try {
    f();
  } catch (const vtrecon::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: a reader let through a non-vtrecon exception: %s\n", e.what());
    std::abort();
  }
}

}  // namespace vtrecon::fuzz
