#include "boundaries/wall_sampling.hpp"

#include <algorithm>
#include <cmath>

namespace mixsph {

namespace {

// Lattice cells per axis and the spacing that divides the extent evenly.
void lattice(const Vec3d& lo, const Vec3d& hi, double spacing, std::array<int, 3>& n, Vec3d& step) {
  for (int d = 0; d < 3; ++d) {
    n[d] = std::max(1, int(std::lround((hi[d] - lo[d]) / spacing)));
    step[d] = (hi[d] - lo[d]) / n[d];
  }
}

bool isOpen(const std::vector<BoxFace>& open, BoxFace f) {
  return std::find(open.begin(), open.end(), f) != open.end();
}

}  // namespace

WallSamples sampleContainer(const Vec3d& lo, const Vec3d& hi, double spacing, int layers,
                            const std::vector<BoxFace>& open) {
  std::array<int, 3> n;
  Vec3d step;
  lattice(lo, hi, spacing, n, step);
  const BoxFace minus[3] = {BoxFace::MinusX, BoxFace::MinusY, BoxFace::MinusZ};
  const BoxFace plus[3] = {BoxFace::PlusX, BoxFace::PlusY, BoxFace::PlusZ};
  WallSamples points;
  const Real cell = Real(step.x * step.y * step.z);
  for (int k = -layers; k < n[2] + layers; ++k)
    for (int j = -layers; j < n[1] + layers; ++j)
      for (int i = -layers; i < n[0] + layers; ++i) {
        const int idx[3] = {i, j, k};
        bool inWall = false, inOpening = false;
        for (int d = 0; d < 3; ++d) {
          const bool below = idx[d] < 0, above = idx[d] >= n[d];
          inWall |= below || above;
          inOpening |= (below && isOpen(open, minus[d])) || (above && isOpen(open, plus[d]));
        }
        if (!inWall || inOpening) continue;
        points.x.emplace_back(Real(lo.x + (i + 0.5) * step.x), Real(lo.y + (j + 0.5) * step.y),
                              Real(lo.z + (k + 0.5) * step.z));
        points.volume.push_back(cell);
      }
  return points;
}

WallSamples sampleSolidBox(const Vec3d& lo, const Vec3d& hi, double spacing, int layers) {
  std::array<int, 3> n;
  Vec3d step;
  lattice(lo, hi, spacing, n, step);
  WallSamples points;
  const Real cell = Real(step.x * step.y * step.z);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const int depth = std::min({i, n[0] - 1 - i, j, n[1] - 1 - j, k, n[2] - 1 - k});
        if (depth >= layers) continue;
        points.x.emplace_back(Real(lo.x + (i + 0.5) * step.x), Real(lo.y + (j + 0.5) * step.y),
                              Real(lo.z + (k + 0.5) * step.z));
        points.volume.push_back(cell);
      }
  return points;
}

std::vector<Vec3> sampleFluidBox(const Vec3d& lo, const Vec3d& hi, double spacing) {
  std::array<int, 3> n;
  for (int d = 0; d < 3; ++d) n[d] = std::max(0, int(std::floor((hi[d] - lo[d]) / spacing + 1e-6)));
  std::vector<Vec3> points;
  points.reserve(std::size_t(n[0]) * n[1] * n[2]);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        points.emplace_back(Real(lo.x + (i + 0.5) * spacing), Real(lo.y + (j + 0.5) * spacing),
                            Real(lo.z + (k + 0.5) * spacing));
  return points;
}

}  // namespace mixsph
