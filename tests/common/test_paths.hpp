#pragma once
// Paths the tests use. Tests needing ../shared data call VTRECON_REQUIRE_SHARED() first: they skip when absent.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

namespace vtrecon::test {

inline std::filesystem::path shared_dir() { return VTRECON_SHARED_DIR; }
inline std::filesystem::path source_dir() { return VTRECON_SOURCE_DIR; }
inline std::filesystem::path tool_path() { return VTRECON_TOOL; }
inline bool have_shared() { return std::filesystem::exists(shared_dir() / "meshes"); }

// A fresh, empty directory for one test's output, under the test's working directory. ctest runs every test case
// as its own process, in parallel: the process id keeps two processes from wiping each other's files.
inline std::filesystem::path scratch_dir(const std::string& name) {
  std::filesystem::path p =
      std::filesystem::current_path() / ("scratch_" + name + "_" + std::to_string(static_cast<long>(::getpid())));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace vtrecon::test

#define VTRECON_REQUIRE_SHARED()                                                          \
  do {                                                                                    \
    if (!::vtrecon::test::have_shared()) GTEST_SKIP() << "../shared is absent: skipped"; \
  } while (0)
