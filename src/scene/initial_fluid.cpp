#include "scene/initial_fluid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace mixsph {

namespace {

// Whether [a0, a1] and [b0, b1] overlap by more than tol.
bool overlap(double a0, double a1, double b0, double b1, double tol) {
  return std::min(a1, b1) - std::max(a0, b0) > tol;
}

}  // namespace

BoxContact wallContacts(const Vec3d& lo, const Vec3d& hi, const std::vector<WallSpec>& walls, double spacing) {
  static const char* minusName[3] = {"-x", "-y", "-z"};
  static const char* plusName[3] = {"+x", "+y", "+z"};
  const double tol = 0.5 * spacing;
  BoxContact c;
  for (const WallSpec& w : walls) {
    if (!w.isBox()) continue;  // shapes are not fitted to
    for (int d = 0; d < 3; ++d) {
      const int e = (d + 1) % 3, f = (d + 2) % 3;
      const bool covers = overlap(lo[e], hi[e], w.min[e], w.max[e], tol) && overlap(lo[f], hi[f], w.min[f], w.max[f], tol);
      if (!covers) continue;
      if (w.type == "tank") {
        auto open = [&](const char* face) { return std::find(w.open.begin(), w.open.end(), face) != w.open.end(); };
        c.minus[d] |= std::abs(lo[d] - w.min[d]) < tol && !open(minusName[d]);
        c.plus[d] |= std::abs(hi[d] - w.max[d]) < tol && !open(plusName[d]);
      } else {  // solid_box: the fluid lies against its outer faces
        c.minus[d] |= std::abs(lo[d] - w.max[d]) < tol;
        c.plus[d] |= std::abs(hi[d] - w.min[d]) < tol;
      }
    }
  }
  return c;
}

LatticeResponse latticeResponse(const CubicSplineKernel& kernel, const Vec3d& step, double V0, const Vec3d& gravity) {
  const double g = std::sqrt(dot(gravity, gravity));
  const Vec3d along = g > 0 ? gravity / g : Vec3d(0, 1, 0);
  constexpr double kDelta = 1e-3;
  const double more = latticeDensityRatio(kernel, step, V0, along, 1 - kDelta);
  const double less = latticeDensityRatio(kernel, step, V0, along, 1 + kDelta);
  return {latticeDensityRatio(kernel, step, V0), (less - more) / (2 * kDelta)};
}

double compressHydrostatically(InitialFluid& fluid, const PhaseTable& phases, double kappa, const Vec3d& gravity,
                               double spacing, std::span<const LatticeResponse> lattice) {
  const double gNorm = std::sqrt(dot(gravity, gravity));
  const std::size_t n = fluid.x.size();
  if (gNorm == 0 || n == 0) return 0;
  const Vec3d down = gravity / gNorm;
  // Two directions across gravity, for the columns.
  const Vec3d helper = std::abs(down.x) < 0.9 ? Vec3d(1, 0, 0) : Vec3d(0, 1, 0);
  const Vec3d e1 = cross(down, helper) / std::sqrt(dot(cross(down, helper), cross(down, helper)));
  const Vec3d e2 = cross(down, e1);
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> columns;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3d x(fluid.x[i]);
    const auto a = std::int64_t(std::llround(dot(x, e1) / spacing)), b = std::int64_t(std::llround(dot(x, e2) / spacing));
    columns[(std::uint64_t(a) << 32) ^ (std::uint64_t(b) & 0xffffffffu)].push_back(i);
  }
  const Index K = phases.count();
  auto restDensity = [&](std::size_t i) { return double(phases.mixtureRestDensity(&fluid.alpha[i * K])); };
  // The compression lambda that brings particle i's lattice to the density of pressure p.
  auto squeeze = [&](double p, std::size_t i) {
    const double target = std::pow(1 + p / (kappa * restDensity(i)), 1.0 / 7.0);
    return 1 + (target - lattice[i].ratio) / lattice[i].slope;
  };
  double largest = 0;
  for (auto& entry : columns) {
    std::vector<std::size_t>& column = entry.second;  // (Clang 14 cannot capture a structured binding)
    // Highest first (least far along gravity).
    std::sort(column.begin(), column.end(),
              [&](std::size_t a, std::size_t b) { return dot(Vec3d(fluid.x[a]), down) < dot(Vec3d(fluid.x[b]), down); });
    // S[m]: how much the gaps above particle m shrink, summed from its free surface down.
    // The column keeps its lowest particle (where it rests on a floor) and each particle
    // moves down by how much the gaps below it shrink, S[bottom] - S[m].
    std::vector<double> S(column.size());
    std::size_t surface = 0;  // where the current stretch of the column starts
    double p = 0, lambda = 1, depthPrev = 0, rhoPrev = 0;
    auto settle = [&](std::size_t begin, std::size_t end) {
      // The gap below the lowest particle (to a floor, or to nothing) shrinks as if the column
      // went on, so that the lowest particle is compressed like the others.
      const double below = spacing * (1 - lambda);
      for (std::size_t m = begin; m < end; ++m) {
        const double shift = below + S[end - 1] - S[m];
        fluid.x[column[m]] = Vec3(Vec3d(fluid.x[column[m]]) + down * shift);
        largest = std::max(largest, shift);
      }
    };
    for (std::size_t m = 0; m < column.size(); ++m) {
      const std::size_t i = column[m];
      const double depth = dot(Vec3d(fluid.x[i]), down), rhoM = restDensity(i);
      const double gap = depth - depthPrev;
      if (m == 0 || gap > 1.5 * spacing) {
        if (m > 0) settle(surface, m);
        surface = m;
        // A free surface half a spacing above the particle.
        p = rhoM * gNorm * 0.5 * spacing;
        lambda = squeeze(p, i);
        S[m] = 0;
      } else {
        p += 0.5 * (rhoPrev + rhoM) * gNorm * gap;
        const double next = squeeze(p, i);
        S[m] = S[m - 1] + gap * (1 - 0.5 * (lambda + next));
        lambda = next;
      }
      depthPrev = depth;
      rhoPrev = rhoM;
    }
    settle(surface, column.size());
  }
  return largest;
}

}  // namespace mixsph
