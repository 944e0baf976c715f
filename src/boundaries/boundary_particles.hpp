#pragma once
// Solid walls sampled with boundary particles (SPEC section 4). Each boundary particle b has
// a volume V_b by which it stands in for the fluid that is missing beyond the wall:
//
// - Walls sampled on the fluid's own lattice (tanks, boxes: shells of lattice cells beside the
//   fluid region) continue that lattice, so V_b is the volume of the particle's lattice cell.
//   Fluid resting on the lattice then has exactly the rest density, at faces, edges and
//   corners alike.
// - Walls sampled on a surface (meshes, curved primitives) get Akinci et al.'s (2012)
//   volume V_b = gamma / sum_b' W_bb' over all boundary neighbours (itself included), which
//   corrects for uneven sampling. Akinci's gamma = 1 makes a flat single layer 6% too dense
//   for fluid beside it (h = 2 s), which WCSPH turns into a burst of pressure; gamma =
//   s^3 sum_{flat lattice} W (about 0.7, the factor Band et al. 2018 report) makes a flat
//   layer of spacing s stand in exactly.
//
// Boundary particles carry no phases.

#include <cstdint>
#include <span>
#include <vector>

#include "core/packed_normal.hpp"
#include "core/parallel.hpp"
#include "core/vec3_array.hpp"
#include "kernels/cubic_spline.hpp"
#include "neighbors/uniform_grid.hpp"

namespace mixsph {

// Samples of walls: positions, unit normals pointing from the wall into the fluid (the
// free-slip condition keeps only the normal part of the relative velocity) and, for lattice
// samplings, their volumes (kAkinciVolume where the volume is to be computed from the
// sampling density).
struct WallSamples {
  static constexpr Real kAkinciVolume = Real(-1);
  std::vector<Vec3> x, normal;
  std::vector<Real> volume;
  void append(const WallSamples& o) {
    x.insert(x.end(), o.x.begin(), o.x.end());
    normal.insert(normal.end(), o.normal.begin(), o.normal.end());
    volume.insert(volume.end(), o.volume.begin(), o.volume.end());
  }
};

// What the walls' density and force loops read of a set of samples, sorted by cell: positions,
// normals, volumes and, for moving walls, velocities and accelerations (empty for static walls).
struct WallSampleView {
  ConstVec3ArrayView x;
  std::span<const PackedNormal> normal;
  std::span<const Real> volume;
  std::span<const Vec3> velocity, acceleration;
};

class BoundaryParticles {
 public:
  BoundaryParticles() = default;
  explicit BoundaryParticles(WallSamples samples) : x_(samples.x), volume_(std::move(samples.volume)) {
    normal_.reserve(samples.normal.size());
    for (const Vec3& n : samples.normal) normal_.push_back(packNormal(n));
  }

  Index size() const { return x_.size(); }
  ConstVec3ArrayView positions() const { return x_.view(); }
  std::span<const Real> volumes() const { return volume_; }
  std::span<const PackedNormal> normals() const { return normal_; }
  std::span<const Index> cellStart() const { return cellStart_; }
  // Per grid cell, whether a wall particle is in reach (targetsNearCells).
  std::span<const std::uint8_t> cellsNearWalls() const { return near_; }
  WallSampleView view() const { return {x_.view(), normal_, volume_, {}, {}}; }

  // Sorts the particles by cell of `grid` (the grid the fluid is searched with) and computes
  // the Akinci volumes for fluid spacing s. Called once for static walls.
  void prepare(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel, Real spacing);

  // gamma for spacing s: s^3 times the kernel summed over a flat square lattice of spacing s.
  static Real flatWallGamma(const CubicSplineKernel& kernel, Real spacing);

 private:
  Vec3Columns x_;  // columns: the force loop reads them lane by lane
  std::vector<PackedNormal> normal_;
  std::vector<Real> volume_;
  std::vector<Index> cellStart_;
  std::vector<std::uint8_t> near_;
};

}  // namespace mixsph
