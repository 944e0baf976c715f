#include "mixture/phase_control.hpp"

#include <algorithm>

namespace mixsph {

double ControlWindow::weight(double t) const {
  if (t < start || t >= end) return 0;
  // Over a fade of length d, from 0 at distance 0 to 1 at d (1 throughout without a fade).
  auto fade = [](double s, double d) {
    if (d <= 0) return 1.0;
    s = std::clamp(s / d, 0.0, 1.0);
    return s * s * (3 - 2 * s);
  };
  return fade(t - start, ramp) * fade(end - t, release);
}

}  // namespace mixsph
