#pragma once
// Runs a shell command for a test (a reader such as Praat or Python on a file we wrote); returns its exit status
// (-1 when it did not exit normally) and its standard output.
#include <sys/wait.h>

#include <cstdio>
#include <string>
#include <utility>

namespace vtrecon::test {

inline std::pair<int, std::string> run_command(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, out};
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

}  // namespace vtrecon::test
