#include "boundaries/boundary_particles.hpp"

#include <cmath>

#include "neighbors/cell_sort.hpp"
#include "neighbors/neighbor_list.hpp"

namespace mixsph {

Real BoundaryParticles::flatWallGamma(const CubicSplineKernel& kernel, Real spacing) {
  const int reach = int(std::ceil(kernel.supportRadius() / spacing));
  double sum = 0;
  for (int a = -reach; a <= reach; ++a)
    for (int b = -reach; b <= reach; ++b) sum += kernel.W(spacing * std::sqrt(Real(a * a + b * b)));
  return Real(sum * double(spacing) * spacing * spacing);
}

void BoundaryParticles::prepare(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel,
                                Real spacing) {
  CellSort sort;
  const Box everywhere{Vec3d(-1e300, -1e300, -1e300), Vec3d(1e300, 1e300, 1e300)};
  sort.sort(policy, grid, everywhere, x_.view());
  {
    Vec3Columns x;
    std::vector<PackedNormal> normal(normal_.size());
    std::vector<Real> volume(volume_.size());
    const auto order = sort.order();
    for (Index i = 0; i < order.size(); ++i) {
      x.push_back(x_[order[i]]);
      normal[i] = normal_[order[i]];
      volume[i] = volume_[order[i]];
    }
    x_ = std::move(x);
    normal_.swap(normal);
    volume_.swap(volume);
  }
  cellStart_.assign(sort.cellStart().begin(), sort.cellStart().end());
  near_ = targetsNearCells(grid, cellStart_);

  bool akinci = false;
  for (Real V : volume_) akinci |= V == WallSamples::kAkinciVolume;
  if (!akinci) return;
  NeighborList neighbors;
  neighbors.build(policy, grid, kernel.supportRadius(), x_.view(), x_.view(), cellStart_, /*excludeSelf=*/false);
  const Real gamma = flatWallGamma(kernel, spacing);
  std::vector<Real> computed(volume_.size());
  forEachParticle(policy, size(), [&](Index b) {
    Real sum = 0;
    for (Index c : neighbors[b]) sum += kernel.W(norm(x_[b] - x_[c]));
    computed[b] = gamma / sum;
  });
  for (Index b = 0; b < size(); ++b)
    if (volume_[b] == WallSamples::kAkinciVolume) volume_[b] = computed[b];
}

}  // namespace mixsph
