#include "control/control_particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "neighbors/neighbor_lanes.hpp"

namespace mixsph {

namespace {

// cos x for x in [0, pi / 4] (r in [0, h]): its Taylor polynomial to x^6, within 2e-6.
inline Real cosQuarter(Real x) {
  const Real x2 = x * x;
  return Real(1) + x2 * (Real(-1.0 / 2) + x2 * (Real(1.0 / 24) + x2 * Real(-1.0 / 720)));
}

// Gathers into buf the points of cell c's neighbourhood within h of the box `near`, with the
// kLanes slots after the last moved more than h from every point of the box, so that a loop
// over whole groups of kLanes sums nothing for them; false if they do not fit (buf unused).
bool gatherNear(const UniformGrid& grid, Index c, ConstVec3ArrayView points, const Index* cellStart,
                const Bounds& near, Real h, CandidateBuffer& buf) {
  const auto& d = grid.dims();
  const int x = int(c % Index(d[0])), y = int((c / Index(d[0])) % Index(d[1])), z = int(c / (Index(d[0]) * Index(d[1])));
  if (!gatherCandidates(grid, x, y, z, points, cellStart, near, h * h, buf)) return false;
  for (Index o = buf.count; o < buf.count + kLanes; ++o) {
    buf.x[o] = near.lo.x - 2 * h;
    buf.y[o] = near.lo.y - 2 * h;
    buf.z[o] = near.lo.z - 2 * h;
  }
  return true;
}

}  // namespace

ControlParticles::ControlParticles(std::vector<ControlTarget> targets, RigidMotion motion, double blend, Real k2,
                                   Real k3)
    : targets_(std::move(targets)), motion_(std::move(motion)), blend_(blend), k2_(k2), k3_(k3), still_(motion_.still()) {}

std::vector<double> ControlParticles::targetWeights(double t) const {
  std::vector<double> w;
  targetWeights(t, w);
  return w;
}

void ControlParticles::targetWeights(double t, std::vector<double>& w) const {
  const std::size_t n = targets_.size();
  w.assign(n, 0.0);
  std::size_t current = 0;  // the last target whose time has come (the first before any)
  for (std::size_t i = 1; i < n; ++i)
    if (t >= targets_[i].time) current = i;
  w[current] = 1;
  if (blend_ > 0 && current > 0 && t < targets_[current].time + blend_) {
    const double f = (t - targets_[current].time) / blend_;
    w[current] = f;
    w[current - 1] = 1 - f;
  }
}

void ControlParticles::place(const ExecutionPolicy& policy, double t, const UniformGrid& grid) {
  targetWeights(t, weights_);
  const std::vector<double>& w = weights_;
  if (still_ && w.size() == placedWeights_.size()) {
    // Still targets: the same ones pulling, the particles stay where they were sorted; only
    // the weights change (during a blend).
    bool samePulling = true;
    for (std::size_t i = 0; i < w.size(); ++i) samePulling = samePulling && (w[i] > 0) == (placedWeights_[i] > 0);
    if (samePulling) {
      if (w != placedWeights_)
        for (std::size_t j = 0; j < weight_.size(); ++j) weight_[j] = Real(w[target_[j]]);
      placedWeights_ = w;
      return;
    }
  }
  placedWeights_ = w;
  const RigidState pose = motion_.state(t);
  posed_.resize(0);
  posedTarget_.clear();
  for (std::size_t i = 0; i < targets_.size(); ++i) {
    if (w[i] <= 0) continue;
    for (const Vec3d& p : targets_[i].points) {
      posed_.push_back(Vec3(pose.position(p)));
      posedTarget_.push_back(Index(i));
    }
  }
  const double big = std::numeric_limits<double>::max();
  sort_.sort(policy, grid, Box{{-big, -big, -big}, {big, big, big}}, posed_.view());
  const Index m = posed_.size();
  sorted_.resize(m);
  weight_.resize(m);
  target_.resize(m);
  density_.resize(m);
  const auto order = sort_.order();
  const auto to = sorted_.view();
  const auto from = posed_.view();
  reach_ = Aabb{};
  for (Index j = 0; j < m; ++j) {
    to.set(j, from[order[j]]);
    target_[j] = posedTarget_[order[j]];
    weight_[j] = Real(w[target_[j]]);
    reach_.grow(Vec3d(to[j]));
  }
  cellsStale_ = true;
}

void ControlParticles::findCells(const UniformGrid& grid, Real h) {
  // The cells holding control particles, in increasing order.
  controlCells_.clear();
  const auto cellOf = sort_.cellStart();
  for (Index j = 0; j < sorted_.size();) {
    const Index c = grid.cellIndex(sorted_.view()[j]);
    controlCells_.push_back(c);
    j = cellOf[c + 1];
  }
  // The cells of the fluid particles that may be within h of one: those meeting the box.
  reachCells_.clear();
  if (sorted_.size() > 0) {
    const Aabb reach = reach_.expanded(h);
    const auto lo = grid.cellCoords(Vec3(reach.lo)), hi = grid.cellCoords(Vec3(reach.hi));
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x) reachCells_.push_back(grid.cellIndex(x, y, z));
  }
  cellsStale_ = false;
}

void ControlParticles::add(const ExecutionPolicy& policy, const ControlState& s, Index phase, Real weight,
                           std::span<Vec3> accel) {
  const UniformGrid& grid = *s.grid;
  const CubicSplineKernel& kernel = *s.kernel;
  const Real h = kernel.supportRadius(), h2 = h * h;
  place(policy, s.time, grid);
  const Index m = sorted_.size();
  if (m == 0) return;
  if (cellsStale_) findCells(grid, h);
  const Index K = s.phases;
  const auto cx = sorted_.view();
  const auto cellOf = sort_.cellStart();
  buffers_.resize(std::size_t(resolvedThreadCount(policy)));
  coef_.resize(m);
  // Fake densities: rho_j = V0 sum_i alpha_k,i W_ji over the fluid around control particle j,
  // a control cell at a time: its neighbourhood's fluid gathered once (near the cell's control
  // particles), then each of them sums over it in kLanes partial sums. W is 0 beyond h, so
  // every candidate is summed without a test.
  forEachParticle(policy, Index(controlCells_.size()), [&](Index q) {
    const Index c = controlCells_[q];
    const Index j0 = cellOf[c], j1 = cellOf[c + 1];
    CandidateBuffer& buf = buffers_[std::size_t(teamThread())];
    const Bounds near = boundsOf(cx, j0, j1);
    const bool buffered = gatherNear(grid, c, s.x, s.cellStart.data(), near, h, buf);
    for (Index j = j0; j < j1; ++j) {
      const Vec3 xj = cx[j];
      Real sum = 0;
      if (buffered) {
        Real part[kLanes] = {};
        for (Index g = 0; g < buf.count; g += kLanes)
          for (int t = 0; t < kLanes; ++t) {
            const Index o = g + Index(t);
            const Real dx = xj.x - buf.x[o], dy = xj.y - buf.y[o], dz = xj.z - buf.z[o];
            part[t] += s.alpha[std::size_t(buf.index[o]) * K + phase] * kernel.W(std::sqrt(dx * dx + dy * dy + dz * dz));
          }
        sum = laneSum(part);
      } else {
        grid.forEachNeighborRow(xj, [&](Index c0, Index c1) {
          for (Index i = s.cellStart[c0]; i < s.cellStart[c1 + 1]; ++i)
            sum += s.alpha[std::size_t(i) * K + phase] * kernel.W(std::sqrt(squaredNorm(s.x[i] - xj)));
        });
      }
      density_[j] = s.V0 * sum;
      coef_[j] = weight_[j] * k2_ / (density_[j] + k3_);
    }
  });
  // The force: over the control particles around each fluid particle holding the phase inside
  // the control particles' box grown by h, a fluid cell at a time as above.
  const Aabb reach = reach_.expanded(h);
  const Real quarterPiOverH = Real(std::numbers::pi / 4) / h, tiny = Real(1e-12) * h2;
  const auto controlled = [&](Index i) {
    return s.alpha[std::size_t(i) * K + phase] >= s.threshold && reach.contains(Vec3d(s.x[i]));
  };
  // The pull of control particle j on a fluid particle at distance r2 (d = x_i - x_j),
  // 0 beyond h and at j itself; without a branch, so that the loops over it vectorise.
  const Real* coef = coef_.data();
  const auto pull = [&](Index j, Real r2) {
    const Real r = std::sqrt(std::max(r2, tiny));
    const Real inside = Real(int(r2 < h2) & int(r2 > tiny));
    return inside * coef[j] * cosQuarter(quarterPiOverH * r) / r;
  };
  forEachParticle(policy, Index(reachCells_.size()), [&](Index q) {
    const Index c = reachCells_[q];
    const Index i0 = s.cellStart[c], i1 = s.cellStart[c + 1];
    Index first = i0;
    while (first < i1 && !controlled(first)) ++first;
    if (first == i1) return;
    CandidateBuffer& buf = buffers_[std::size_t(teamThread())];
    const bool buffered = gatherNear(grid, c, cx, cellOf.data(), boundsOf(s.x, i0, i1), h, buf);
    for (Index i = first; i < i1; ++i) {
      if (!controlled(i)) continue;
      const Vec3 xi = s.x[i];
      Vec3 f{};
      if (buffered) {
        Real fx[kLanes] = {}, fy[kLanes] = {}, fz[kLanes] = {};
        for (Index g = 0; g < buf.count; g += kLanes)
          for (int t = 0; t < kLanes; ++t) {
            const Index o = g + Index(t);
            const Real dx = xi.x - buf.x[o], dy = xi.y - buf.y[o], dz = xi.z - buf.z[o];
            const Real p = pull(buf.index[o], dx * dx + dy * dy + dz * dz);
            fx[t] -= dx * p;
            fy[t] -= dy * p;
            fz[t] -= dz * p;
          }
        f = laneSum(fx, fy, fz);
      } else {
        grid.forEachNeighborRow(xi, [&](Index c0, Index c1) {
          for (Index j = cellOf[c0]; j < cellOf[c1 + 1]; ++j) {
            const Vec3 d = xi - cx[j];
            f -= d * pull(j, squaredNorm(d));
          }
        });
      }
      accel[std::size_t(i) * K + phase] += f * (weight * s.rho[i] / s.rhoM[i]);
    }
  });
}

std::size_t ControlParticles::allocatedBytes() const {
  std::size_t bytes = sort_.allocatedBytes() + buffers_.capacity() * sizeof(CandidateBuffer);
  bytes += (weight_.capacity() + density_.capacity() + coef_.capacity()) * sizeof(Real);
  bytes += (posedTarget_.capacity() + target_.capacity() + controlCells_.capacity() + reachCells_.capacity()) *
           sizeof(Index);
  bytes += std::size_t(posed_.size() + sorted_.size()) * 3 * sizeof(Real);
  for (const ControlTarget& t : targets_) bytes += t.points.capacity() * sizeof(Vec3d);
  return bytes;
}

}  // namespace mixsph
