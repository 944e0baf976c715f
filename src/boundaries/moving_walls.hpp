#pragma once
// Walls that move as prescribed rigid bodies (wall_motion.hpp). Their samples keep the pose
// the scene built them in (with their Akinci volumes, which a rigid motion does not change);
// each step they are placed at the step's time, given their velocities and accelerations, and
// sorted into the fluid's grid again. Only these samples are re-binned: static walls are sorted
// once (boundary_particles.hpp). Cost per step: the moving samples, plus one pass over the grid's
// cell table of the counting sort.

#include <cstdint>
#include <span>
#include <vector>

#include "boundaries/boundary_particles.hpp"
#include "boundaries/wall_motion.hpp"
#include "neighbors/cell_sort.hpp"

namespace mixsph {

class MovingWalls {
 public:
  // A wall's samples where the motion has them at t = 0, and its motion.
  void add(WallSamples samples, RigidMotion motion);
  bool empty() const { return wallOf_.empty(); }
  Index size() const { return Index(wallOf_.size()); }

  // Once: the Akinci volumes of each wall's own samples (as for a static wall).
  void prepare(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel, Real spacing);
  // Every step: every sample placed at time t, with its velocity and acceleration, sorted by cell.
  void place(const ExecutionPolicy& policy, const UniformGrid& grid, double t);

  // The placed samples, sorted by cell of the grid (valid after place()).
  WallSampleView view() const { return {x_.view(), normal_, volume_, velocity_, acceleration_}; }
  std::span<const Index> cellStart() const { return sort_.cellStart(); }
  std::span<const std::uint8_t> cellsNearWalls() const { return near_; }
  // Reference positions (the poses the scene built), for the grid's extent.
  ConstVec3ArrayView referencePositions() const { return reference_.view(); }
  std::size_t allocatedBytes() const;

 private:
  std::vector<WallSamples> pending_;  // until prepare()
  std::vector<RigidMotion> motions_;
  std::vector<RigidState> states_;  // per wall, at the last place()
  // Per sample, in reference order: the wall, the pose as built (double: the motion's
  // arithmetic is done in double), the normal and the volume.
  std::vector<Index> wallOf_;
  std::vector<Vec3d> x0_, n0_;
  std::vector<Real> volume0_;
  Vec3Columns reference_;
  // Placed, in reference order, then sorted.
  Vec3Columns placed_;
  std::vector<Vec3> placedVelocity_, placedAcceleration_, placedNormal_;
  CellSort sort_;
  Vec3Columns x_;
  std::vector<PackedNormal> normal_;
  std::vector<Real> volume_;
  std::vector<Vec3> velocity_, acceleration_;
  std::vector<std::uint8_t> near_;
  std::vector<Index> marked_;  // the cells near_ marks, to clear them at the next place()
};

}  // namespace mixsph
