#include "boundaries/wall_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mixsph {

namespace {

// The lattice of a box wall along one axis: each coordinate with the width of its cell and
// its depth, the layer it belongs to counted from the nearest face (the layers of the wall have
// depths 0 .. layers-1; inner coordinates, which only the other faces' samples use, have depth
// `layers`).
struct AxisPoint {
  double x, width;
  int depth;
  bool below, above;  // outside the box's extent, on the low or the high side (containers)
};

// A container's walls lie outside [lo, hi]: `layers` coordinates at spacing s beyond each face,
// so that a fluid lattice starting s/2 inside the face continues into the wall at spacing s,
// and between them the extent divided evenly, at a step as close to s as fits.
std::vector<AxisPoint> containerAxis(double lo, double hi, double s, int layers) {
  const int n = std::max(1, int(std::lround((hi - lo) / s)));
  const double step = (hi - lo) / n;
  std::vector<AxisPoint> axis;
  for (int l = layers - 1; l >= 0; --l) axis.push_back({lo - (l + 0.5) * s, s, l, true, false});
  for (int i = 0; i < n; ++i) axis.push_back({lo + (i + 0.5) * step, step, layers, false, false});
  for (int l = 0; l < layers; ++l) axis.push_back({hi + (l + 0.5) * s, s, l, false, true});
  return axis;
}

// A solid box's walls are its outer layers, inside [lo, hi]: `layers` coordinates at spacing s
// inside each face, and the rest of the extent divided evenly. A box too thin for that is
// divided evenly throughout.
std::vector<AxisPoint> solidAxis(double lo, double hi, double s, int layers) {
  std::vector<AxisPoint> axis;
  const double inner = (hi - lo) - 2 * layers * s;
  if (inner < 0.5 * s) {
    const int n = std::max(1, int(std::lround((hi - lo) / s)));
    const double step = (hi - lo) / n;
    for (int i = 0; i < n; ++i) axis.push_back({lo + (i + 0.5) * step, step, std::min(i, n - 1 - i), false, false});
    return axis;
  }
  const int m = std::max(1, int(std::lround(inner / s)));
  const double step = inner / m;
  for (int l = 0; l < layers; ++l) axis.push_back({lo + (l + 0.5) * s, s, l, false, false});
  for (int i = 0; i < m; ++i) axis.push_back({lo + layers * s + (i + 0.5) * step, step, layers, false, false});
  for (int l = layers - 1; l >= 0; --l) axis.push_back({hi - (l + 0.5) * s, s, l, false, false});
  return axis;
}

bool isOpen(const std::vector<BoxFace>& open, BoxFace f) {
  return std::find(open.begin(), open.end(), f) != open.end();
}

Vec3 normalized(const Vec3d& v) {
  return Vec3(v / std::sqrt(dot(v, v)));
}

// A container sample lies outside the inside [lo, hi]: its normal points to the nearest point
// of the inside (along a face normal beside a face, diagonally beside an edge or a corner).
Vec3 containerNormal(const Vec3d& lo, const Vec3d& hi, const Vec3d& p) {
  return normalized(cwiseMin(cwiseMax(p, lo), hi) - p);
}

// A solid box's sample lies inside it: its normal is the outward normal of the nearest face,
// or the mean of the nearest faces' normals where it is as near to several (edges, corners).
Vec3 solidBoxNormal(const Vec3d& lo, const Vec3d& hi, const Vec3d& p, double tolerance) {
  double nearest = std::numeric_limits<double>::max();
  for (int d = 0; d < 3; ++d) nearest = std::min({nearest, p[d] - lo[d], hi[d] - p[d]});
  Vec3d n;
  for (int d = 0; d < 3; ++d) {
    if (p[d] - lo[d] < nearest + tolerance) n[d] -= 1;
    if (hi[d] - p[d] < nearest + tolerance) n[d] += 1;
  }
  return normalized(n);
}

}  // namespace

WallSamples sampleContainer(const Vec3d& lo, const Vec3d& hi, double spacing, int layers,
                            const std::vector<BoxFace>& open) {
  const BoxFace minus[3] = {BoxFace::MinusX, BoxFace::MinusY, BoxFace::MinusZ};
  const BoxFace plus[3] = {BoxFace::PlusX, BoxFace::PlusY, BoxFace::PlusZ};
  std::array<std::vector<AxisPoint>, 3> axes;
  for (int d = 0; d < 3; ++d) axes[d] = containerAxis(lo[d], hi[d], spacing, layers);
  WallSamples points;
  for (const AxisPoint& cz : axes[2])
    for (const AxisPoint& cy : axes[1])
      for (const AxisPoint& cx : axes[0]) {
        const AxisPoint* c[3] = {&cx, &cy, &cz};
        bool inWall = false, inOpening = false;
        for (int d = 0; d < 3; ++d) {
          inWall |= c[d]->below || c[d]->above;
          inOpening |= (c[d]->below && isOpen(open, minus[d])) || (c[d]->above && isOpen(open, plus[d]));
        }
        if (!inWall || inOpening) continue;
        const Vec3d p(cx.x, cy.x, cz.x);
        points.x.push_back(Vec3(p));
        points.normal.push_back(containerNormal(lo, hi, p));
        points.volume.push_back(Real(cx.width * cy.width * cz.width));
      }
  return points;
}

WallSamples sampleSolidBox(const Vec3d& lo, const Vec3d& hi, double spacing, int layers) {
  std::array<std::vector<AxisPoint>, 3> axes;
  for (int d = 0; d < 3; ++d) axes[d] = solidAxis(lo[d], hi[d], spacing, layers);
  WallSamples points;
  for (const AxisPoint& cz : axes[2])
    for (const AxisPoint& cy : axes[1])
      for (const AxisPoint& cx : axes[0]) {
        if (std::min({cx.depth, cy.depth, cz.depth}) >= layers) continue;
        const Vec3d p(cx.x, cy.x, cz.x);
        points.x.push_back(Vec3(p));
        points.normal.push_back(solidBoxNormal(lo, hi, p, 0.25 * spacing));
        points.volume.push_back(Real(cx.width * cy.width * cz.width));
      }
  return points;
}

FluidLattice sampleFluidBox(const Vec3d& lo, const Vec3d& hi, double spacing, const BoxContact& contact) {
  std::array<int, 3> n;
  Vec3d start, step;
  for (int d = 0; d < 3; ++d) {
    const double extent = hi[d] - lo[d];
    if (contact.minus[d] && contact.plus[d]) {
      // Between two walls: the step that divides the extent, as the container's own lattice does.
      n[d] = std::max(1, int(std::lround(extent / spacing)));
      step[d] = extent / n[d];
      start[d] = lo[d] + 0.5 * step[d];
      continue;
    }
    n[d] = std::max(0, int(std::floor(extent / spacing + 1e-6)));
    step[d] = spacing;
    start[d] = contact.plus[d] ? hi[d] - (n[d] - 0.5) * spacing : lo[d] + 0.5 * spacing;
  }
  FluidLattice lattice;
  lattice.step = step;
  lattice.points.reserve(std::size_t(n[0]) * n[1] * n[2]);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        lattice.points.emplace_back(Real(start.x + i * step.x), Real(start.y + j * step.y), Real(start.z + k * step.z));
  return lattice;
}

}  // namespace mixsph
