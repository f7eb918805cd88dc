#pragma once
// Axis and colour-bar ticks shared by the plots (private to viewer_offscreen).
#include <algorithm>
#include <cmath>

namespace vtrecon::detail {

// Tick step 1, 2 or 5 x 10^n giving about `target` intervals over `span`.
inline double tick_step(double span, int target) {
  const double raw = span / std::max(target, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

}  // namespace vtrecon::detail
