// The libFuzzer entry point of every harness; VTRECON_FUZZ_TARGET (set per executable in CMakeLists.txt) names
// the function of fuzz_targets.hpp it drives.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    vtrecon::fuzz::VTRECON_FUZZ_TARGET(data, size);
  } catch (const vtrecon::Error&) {
    // bad input, reported as the library promises
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: a non-vtrecon exception escaped: %s\n", e.what());
    std::abort();
  }
  return 0;
}
