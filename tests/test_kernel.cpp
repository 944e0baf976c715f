// The cubic spline kernel: normalisation, gradient consistency, compact support.

#include <gtest/gtest.h>

#include <cmath>

#include "kernels/cubic_spline.hpp"

using namespace mixsph;

namespace {

// Sums f over a cubic lattice of spacing s around the origin that covers the support.
template <class F>
double latticeSum(double s, double h, F&& f) {
  const int reach = int(std::ceil(h / s)) + 1;
  double sum = 0;
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j)
      for (int k = -reach; k <= reach; ++k) sum += f(Vec3(Real(i * s), Real(j * s), Real(k * s)));
  return sum;
}

}  // namespace

TEST(CubicSplineKernel, IntegratesToOneOnAFineLattice) {
  const CubicSplineKernel W(Real(0.1));
  const double s = 0.1 / 20;
  const double integral = latticeSum(s, 0.1, [&](const Vec3& x) { return double(W.W(norm(x))) * s * s * s; });
  EXPECT_NEAR(integral, 1.0, 1e-4);
}

TEST(CubicSplineKernel, LatticeSumAtTheParticleSpacingIsOne) {
  // h = 2 s: the number-density estimate of a particle inside a cubic lattice is rest density.
  const double s = 0.01;
  const CubicSplineKernel W(Real(2 * s));
  const double sum = latticeSum(s, 2 * s, [&](const Vec3& x) { return double(W.W(norm(x))) * s * s * s; });
  EXPECT_NEAR(sum, 1.0, 1e-3);
}

TEST(CubicSplineKernel, ZeroAtAndBeyondTheSupport) {
  const CubicSplineKernel W(Real(0.02));
  EXPECT_EQ(W.W(Real(0.02)), Real(0));
  EXPECT_EQ(W.W(Real(0.03)), Real(0));
  EXPECT_EQ(W.gradFactor(Real(0.02)), Real(0));
  EXPECT_EQ(norm(W.gradW(Vec3(Real(0.025), 0, 0))), Real(0));
  EXPECT_GT(W.W(Real(0.0199)), Real(0));
}

TEST(CubicSplineKernel, GradientIsFiniteAndZeroAtTheOrigin) {
  const CubicSplineKernel W(Real(0.02));
  const Vec3 g = W.gradW(Vec3{}, Real(0));
  EXPECT_TRUE(isFinite(g));
  EXPECT_EQ(norm(g), Real(0));
}

TEST(CubicSplineKernel, GradientMatchesFiniteDifferences) {
  const double h = 0.02;
  const CubicSplineKernel W{Real(h)};
  for (double q : {0.1, 0.3, 0.49, 0.51, 0.7, 0.95}) {
    const double r = q * h, d = 1e-4 * h;
    const double fd = (double(W.W(Real(r + d))) - double(W.W(Real(r - d)))) / (2 * d);
    const double analytic = double(W.gradFactor(Real(r))) * r;  // dW/dr
    EXPECT_NEAR(analytic, fd, 2e-3 * std::abs(fd) + 1e-2) << "q = " << q;
  }
}

TEST(CubicSplineKernel, GradientIsAntisymmetricAndPointsTowardsTheNeighbour) {
  const CubicSplineKernel W(Real(0.02));
  const Vec3 xi(Real(0.001), Real(0.002), Real(-0.003)), xj(Real(0.008), Real(-0.001), Real(0.002));
  const Vec3 gij = W.gradW(xi - xj), gji = W.gradW(xj - xi);
  EXPECT_EQ(gij.x, -gji.x);
  EXPECT_EQ(gij.y, -gji.y);
  EXPECT_EQ(gij.z, -gji.z);
  // W decreases with distance, so its gradient in x_i points from i to j.
  EXPECT_GT(dot(gij, xj - xi), Real(0));
}

TEST(CubicSplineKernel, GradientIntegratesToZeroAndItsFirstMomentToIdentity) {
  const double h = 0.1, s = h / 20;
  const CubicSplineKernel W{Real(h)};
  const double V = s * s * s;
  const double gx = latticeSum(s, h, [&](const Vec3& x) { return double(W.gradW(x).x) * V; });
  // sum_j V_j (x_j - x_i) (grad W_ij)^T = I in the continuum; here x_i = 0 and x_j = -x.
  const double xx = latticeSum(s, h, [&](const Vec3& x) { return -double(x.x) * double(W.gradW(x).x) * V; });
  const double xy = latticeSum(s, h, [&](const Vec3& x) { return -double(x.x) * double(W.gradW(x).y) * V; });
  EXPECT_NEAR(gx, 0.0, 1e-9);
  EXPECT_NEAR(xx, 1.0, 1e-3);
  EXPECT_NEAR(xy, 0.0, 1e-9);
}
