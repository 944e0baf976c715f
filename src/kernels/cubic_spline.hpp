#pragma once
// The cubic spline kernel of Monaghan (1992) with compact support h, in the normalisation
// SPlisHSPlasH uses: W(r) = k (6q^3 - 6q^2 + 1) for q = r/h <= 1/2, k 2 (1-q)^3 for q <= 1,
// zero beyond, with k = 8 / (pi h^3). It integrates to 1 over R^3.
//
// A value type: construct it with the support radius h (metres, > 0) and pass it to the
// stages that need it. Gradients are taken with respect to x_i of W(x_i - x_j).

#include <numbers>

#include "core/vec3.hpp"

namespace mixsph {

class CubicSplineKernel {
 public:
  explicit CubicSplineKernel(Real h)
      : h_(h),
        h2_(h * h),
        invH_(Real(1) / h),
        k_(Real(8.0 / (std::numbers::pi * double(h) * h * h))),
        l_(Real(48.0 / (std::numbers::pi * double(h) * h * h))) {}

  Real supportRadius() const { return h_; }
  Real supportRadius2() const { return h2_; }

  Real W(Real r) const {
    const Real q = r * invH_;
    if (q <= Real(0.5)) return k_ * (Real(6) * q * q * (q - Real(1)) + Real(1));
    if (q < Real(1)) {
      const Real a = Real(1) - q;
      return k_ * Real(2) * a * a * a;
    }
    return Real(0);
  }
  Real W0() const { return k_; }

  // dW/dr divided by r, so that grad W = x_ij * dWdrOverR(r). Finite at r = 0 would need a
  // limit; callers never pass r = 0 (a particle is not its own neighbour), and two distinct
  // particles at the same position get a zero gradient.
  Real gradFactor(Real r) const {
    const Real q = r * invH_;
    if (r <= Real(0) || q >= Real(1)) return Real(0);
    Real dWdq;
    if (q <= Real(0.5)) {
      dWdq = l_ * q * (Real(3) * q - Real(2));
    } else {
      const Real a = Real(1) - q;
      dWdq = -l_ * a * a;
    }
    // dW/dr = dWdq / h, and grad W = dW/dr * x_ij / r.
    return dWdq * invH_ / r;
  }

  Vec3 gradW(const Vec3& x_ij, Real r) const { return x_ij * gradFactor(r); }
  Vec3 gradW(const Vec3& x_ij) const { return gradW(x_ij, norm(x_ij)); }

 private:
  Real h_, h2_, invH_, k_, l_;
};

}  // namespace mixsph
