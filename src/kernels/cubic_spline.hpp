#pragma once
// The cubic spline kernel of Monaghan (1992) with compact support h, in the normalisation
// SPlisHSPlasH uses: W(r) = k (6q^3 - 6q^2 + 1) for q = r/h <= 1/2, k 2 (1-q)^3 for q <= 1,
// zero beyond, with k = 8 / (pi h^3). It integrates to 1 over R^3.
//
// A value type: construct it with the support radius h (metres, > 0) and pass it to the
// stages that need it. Gradients are taken with respect to x_i of W(x_i - x_j).

#include <cmath>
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
        minR_(Real(1e-6) * h) {}

  Real supportRadius() const { return h_; }
  Real supportRadius2() const { return h2_; }

  // Both pieces in one branch-free expression: W = k (2 (1-q)+^3 - 8 (1/2-q)+^3) with
  // (x)+ = max(x, 0), which is the piecewise definition above on every interval. Neighbours
  // fall on both sides of q = 1/2 at random; a mispredicted branch would cost more. (x)+ is
  // written (x + |x|) / 2, exact in floating point, because compilers turn max(x, 0)
  // followed by x^3 back into a branch.
  Real W(Real r) const {
    const Real q = r * invH_;
    const Real a = positivePart(Real(1) - q), b = positivePart(Real(0.5) - q);
    return k_ * (Real(2) * a * a * a - Real(8) * b * b * b);
  }
  Real W0() const { return k_; }

  // dW/dr divided by r, so that grad W = x_ij * gradFactor(r); dW/dq = k (24 (1/2-q)+^2 -
  // 6 (1-q)+^2). Zero at r = 0 (where dW/dq = 0) and for r >= h.
  Real gradFactor(Real r) const {
    const Real q = r * invH_;
    const Real a = positivePart(Real(1) - q), b = positivePart(Real(0.5) - q);
    const Real dWdq = k_ * (Real(24) * b * b - Real(6) * a * a);
    return dWdq * invH_ / (minR_ + positivePart(r - minR_));  // r, kept away from 0
  }

  Vec3 gradW(const Vec3& x_ij, Real r) const { return x_ij * gradFactor(r); }
  Vec3 gradW(const Vec3& x_ij) const { return gradW(x_ij, norm(x_ij)); }

 private:
  static Real positivePart(Real x) { return Real(0.5) * (x + std::abs(x)); }

  Real h_, h2_, invH_, k_, minR_;
};

// V0 sum_j W(x_i - x_j) over an infinite lattice of the given steps per axis, j = i included,
// with the lattice compressed by the factor `squeeze` along the unit vector `along`: the density
// ratio of fluid at rest on it (V0 the rest volume). For a cubic lattice of the particle spacing
// it is a little under 1 (about 1 - 3e-5 for h = 2 s).
inline double latticeDensityRatio(const CubicSplineKernel& kernel, const Vec3d& step, double V0,
                                  const Vec3d& along = {0, 1, 0}, double squeeze = 1) {
  const double h = kernel.supportRadius() / std::min(1.0, squeeze);
  const int ra = int(std::ceil(h / step.x)), rb = int(std::ceil(h / step.y)), rc = int(std::ceil(h / step.z));
  double sum = 0;
  for (int a = -ra; a <= ra; ++a)
    for (int b = -rb; b <= rb; ++b)
      for (int c = -rc; c <= rc; ++c) {
        Vec3d x(a * step.x, b * step.y, c * step.z);
        x -= along * ((1 - squeeze) * dot(x, along));
        sum += kernel.W(Real(std::sqrt(dot(x, x))));
      }
  return sum * V0;
}

}  // namespace mixsph
