#pragma once
// Error policy of the whole library (one policy, used everywhere):
//  * algorithms return result structs that carry diagnostics (what was bridged, what leaked, timings);
//  * conditions that make a result impossible are thrown at the API edge as one of the two types below,
//    with context in the message: which file, which field (JSON path), what was found, what was expected.
// The tool maps InputError to exit code 2 (bad usage or bad input) and RunError to exit code 1 (the run failed).
#include <stdexcept>
#include <string>

namespace vtrecon {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The caller's input is wrong: a missing or malformed file, a field of the wrong type, a parameter out of range.
class InputError : public Error {
 public:
  using Error::Error;
};

// The input was acceptable but the run could not produce a valid result (e.g. a surface failed certification).
class RunError : public Error {
 public:
  using Error::Error;
};

}  // namespace vtrecon
