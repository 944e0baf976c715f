#include "mixture/phase_control.hpp"

#include <algorithm>

namespace mixsph {

double ControlWindow::weight(double t) const {
  if (t < start || t >= end) return 0;
  if (ramp <= 0) return 1;
  auto smooth = [](double s) {
    s = std::clamp(s, 0.0, 1.0);
    return s * s * (3 - 2 * s);
  };
  return smooth((t - start) / ramp) * smooth((end - t) / ramp);
}

}  // namespace mixsph
