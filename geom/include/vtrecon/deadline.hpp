#pragma once
// A wall-clock limit on one unit of work (a frame of a sequence or a sweep), checked cooperatively: the work calls
// check(stage) at its stage boundaries (every plane, before each loft) and stops there with a TimeLimitError when the
// time is up. A plain value (start, limit, name) handed down in the options: nothing global, nothing that a check
// changes, and a unit without a limit (limit_s = 0, the default) runs exactly as before. The check reads the clock
// only; outputs never depend on it unless it trips.
#include <chrono>
#include <string>

#include <vtrecon/error.hpp>

namespace vtrecon {

// What Deadline::check throws: a RunError (the tool's exit code 1), of its own type so that code turning a stage's
// RunError into a diagnostic (a plane that leaked, a loft that failed) lets it through instead.
class TimeLimitError : public RunError {
 public:
  using RunError::RunError;
};

struct Deadline {
  using Clock = std::chrono::steady_clock;
  double limit_s = 0;          // seconds of wall clock from `start`; 0 = no limit
  Clock::time_point start{};   // when the unit of work began
  std::string what = "frame";  // names the unit of work in the message, e.g. "frame 7"

  // A limit of `limit_s` seconds starting at `start`. InputError unless limit_s is finite and >= 0.
  static Deadline after(double limit_s, std::string what, Clock::time_point start = Clock::now());

  bool active() const { return limit_s > 0; }
  double elapsed_s() const;
  bool expired() const { return active() && elapsed_s() > limit_s; }
  // Throws TimeLimitError "<what>: stopped at the time limit of L s (wall clock, E s elapsed) in <stage>" once the
  // limit has passed; does nothing without a limit.
  void check(const std::string& stage) const;
};

}  // namespace vtrecon
