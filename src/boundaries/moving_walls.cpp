#include "boundaries/moving_walls.hpp"

namespace mixsph {

void MovingWalls::add(WallSamples samples, RigidMotion motion) {
  // Back to the pose the motion starts from: x0 = R(0)^T (x - p - c(0)) + p.
  const RigidState start = motion.state(0);
  const Mat3d back = start.R.transposed();
  for (std::size_t b = 0; b < samples.x.size(); ++b) {
    samples.x[b] = Vec3(back * (Vec3d(samples.x[b]) - start.pivot - start.c) + start.pivot);
    samples.normal[b] = Vec3(back * Vec3d(samples.normal[b]));
  }
  pending_.push_back(std::move(samples));
  motions_.push_back(std::move(motion));
  wallOf_.insert(wallOf_.end(), pending_.back().x.size(), Index(motions_.size() - 1));
}

void MovingWalls::prepare(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel,
                          Real spacing) {
  // Each wall's volumes from its own samples, as a static wall's; the order within a wall
  // becomes the cell order of its pose as built, which does not matter.
  wallOf_.clear();
  for (std::size_t w = 0; w < pending_.size(); ++w) {
    BoundaryParticles wall(std::move(pending_[w]));
    wall.prepare(policy, grid, kernel, spacing);
    const ConstVec3ArrayView x = wall.positions();
    const std::span<const PackedNormal> n = wall.normals();
    for (Index b = 0; b < wall.size(); ++b) {
      wallOf_.push_back(Index(w));
      x0_.push_back(Vec3d(x[b]));
      n0_.push_back(Vec3d(unpackNormal(n[b])));
      volume0_.push_back(wall.volumes()[b]);
      reference_.push_back(x[b]);
    }
  }
  pending_.clear();
  const Index n = size();
  states_.resize(motions_.size());
  placed_.resize(n);
  placedVelocity_.resize(n);
  placedAcceleration_.resize(n);
  placedNormal_.resize(n);
  x_.resize(n);
  normal_.resize(n);
  volume_.resize(n);
  velocity_.resize(n);
  acceleration_.resize(n);
  near_.assign(grid.cellCount(), 0);
}

void MovingWalls::place(const ExecutionPolicy& policy, const UniformGrid& grid, double t) {
  for (std::size_t w = 0; w < motions_.size(); ++w) states_[w] = motions_[w].state(t);
  const Index n = size();
  const Vec3ArrayView placed = placed_.view();
  forEachParticle(policy, n, [&](Index b) {
    const RigidState& s = states_[wallOf_[b]];
    placed.set(b, Vec3(s.position(x0_[b])));
    placedVelocity_[b] = Vec3(s.velocity(x0_[b]));
    placedAcceleration_[b] = Vec3(s.acceleration(x0_[b]));
    placedNormal_[b] = Vec3(s.direction(n0_[b]));
  });
  const Box everywhere{Vec3d(-1e300, -1e300, -1e300), Vec3d(1e300, 1e300, 1e300)};
  sort_.sort(policy, grid, everywhere, placed_.view());
  const auto order = sort_.order();
  const Vec3ArrayView x = x_.view();
  forEachParticle(policy, n, [&](Index i) {
    const Index b = order[i];
    x.set(i, placed[b]);
    normal_[i] = packNormal(placedNormal_[b]);
    volume_[i] = volume0_[b];
    velocity_[i] = placedVelocity_[b];
    acceleration_[i] = placedAcceleration_[b];
  });
  // Cells in reach of a sample: cleared where the last step marked them, marked anew.
  for (Index c : marked_) near_[c] = 0;
  marked_.clear();
  const auto& d = grid.dims();
  const auto cellStart = sort_.cellStart();
  Index lastCell = ~Index(0);
  for (Index i = 0; i < n; ++i) {
    const Index cell = grid.cellIndex(x[i]);
    if (cell == lastCell) continue;  // sorted: a cell's samples are consecutive
    lastCell = cell;
    if (cellStart[cell] == cellStart[cell + 1]) continue;
    const auto c = grid.cellCoords(x[i]);
    for (int z = std::max(c[2] - 1, 0); z <= std::min(c[2] + 1, d[2] - 1); ++z)
      for (int y = std::max(c[1] - 1, 0); y <= std::min(c[1] + 1, d[1] - 1); ++y)
        for (int xc = std::max(c[0] - 1, 0); xc <= std::min(c[0] + 1, d[0] - 1); ++xc) {
          const Index m = grid.cellIndex(xc, y, z);
          if (!near_[m]) marked_.push_back(m);
          near_[m] = 1;
        }
  }
}

std::size_t MovingWalls::allocatedBytes() const {
  // x0_ and n0_; reference_, placed_ and x_ (columns); volume0_ and volume_; the five Vec3 arrays.
  return x0_.capacity() * 2 * sizeof(Vec3d) + wallOf_.capacity() * sizeof(Index) +
         size() * (11 * sizeof(Real) + 5 * sizeof(Vec3) + sizeof(PackedNormal)) + sort_.allocatedBytes() +
         near_.capacity() + marked_.capacity() * sizeof(Index);
}

}  // namespace mixsph
