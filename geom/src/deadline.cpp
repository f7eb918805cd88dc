#include <vtrecon/deadline.hpp>

#include <cmath>
#include <cstdio>

namespace vtrecon {

namespace {
std::string seconds_text(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", s);
  return b;
}
}  // namespace

Deadline Deadline::after(double limit_s, std::string what, Clock::time_point start) {
  if (!std::isfinite(limit_s) || limit_s < 0)
    throw InputError(what + ": the time limit must be a finite number of seconds >= 0 (0 = none), got " +
                     std::to_string(limit_s));
  Deadline d;
  d.limit_s = limit_s;
  d.start = start;
  d.what = std::move(what);
  return d;
}

double Deadline::elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start).count(); }

void Deadline::check(const std::string& stage) const {
  if (!active()) return;
  const double e = elapsed_s();
  if (e > limit_s)
    throw TimeLimitError(what + ": stopped at the time limit of " + seconds_text(limit_s) + " s (wall clock, " +
                         seconds_text(e) + " s elapsed) in " + stage);
}

}  // namespace vtrecon
