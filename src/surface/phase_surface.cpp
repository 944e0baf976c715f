#include "surface/phase_surface.hpp"

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetRebuild.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "kernels/cubic_spline.hpp"

namespace mixsph {

namespace {

// The particles of the phase binned into cells of size h by a counting sort (fixed order).
struct ParticleCells {
  Vec3d lo;
  double cell = 1;
  int nx = 0, ny = 0, nz = 0;
  std::vector<Index> start;     // nx*ny*nz + 1
  std::vector<Vec3T<float>> x;  // sorted by cell
  std::vector<float> a;         // alpha_k, sorted alike

  int clampCell(double v, double origin, int n) const {
    return std::clamp(int(std::floor((v - origin) / cell)), 0, n - 1);
  }
  std::size_t index(int i, int j, int k) const { return (std::size_t(k) * ny + j) * nx + i; }
};

ParticleCells binParticles(const FrameData& frame, Index phase, double h, double minAlpha) {
  ParticleCells c;
  c.cell = h;
  const Index K = frame.phases;
  std::vector<Index> keep;
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (Index i = 0; i < frame.size(); ++i) {
    if (frame.alpha[std::size_t(i) * K + phase] < minAlpha) continue;
    keep.push_back(i);
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], double(frame.x[i][d]));
      hi[d] = std::max(hi[d], double(frame.x[i][d]));
    }
  }
  if (keep.empty()) return c;
  c.lo = lo;
  c.nx = int((hi.x - lo.x) / h) + 1;
  c.ny = int((hi.y - lo.y) / h) + 1;
  c.nz = int((hi.z - lo.z) / h) + 1;
  const double cells = double(c.nx) * c.ny * c.nz;
  if (cells > 2e8)
    throw InputError("surface", "the phase's particles spread over too many cells (" + std::to_string(cells) +
                                    "): a frame with particles far apart");
  c.start.assign(std::size_t(cells) + 1, 0);
  std::vector<std::size_t> cellOf(keep.size());
  for (std::size_t r = 0; r < keep.size(); ++r) {
    const Vec3T<float>& p = frame.x[keep[r]];
    cellOf[r] = c.index(c.clampCell(p.x, lo.x, c.nx), c.clampCell(p.y, lo.y, c.ny), c.clampCell(p.z, lo.z, c.nz));
    ++c.start[cellOf[r] + 1];
  }
  for (std::size_t q = 1; q < c.start.size(); ++q) c.start[q] += c.start[q - 1];
  std::vector<Index> fill(c.start.begin(), c.start.end() - 1);
  c.x.resize(keep.size());
  c.a.resize(keep.size());
  for (std::size_t r = 0; r < keep.size(); ++r) {
    const Index at = fill[cellOf[r]]++;
    c.x[at] = frame.x[keep[r]];
    c.a[at] = frame.alpha[std::size_t(keep[r]) * K + phase];
  }
  return c;
}

void initializeOpenVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

}  // namespace

struct PhaseSurface::Grid {
  openvdb::FloatGrid::Ptr grid;
};

PhaseSurface::PhaseSurface(const FrameData& frame, Index phase, const SurfaceSettings& settings,
                           const ExecutionPolicy& policy)
    : grid_(std::make_unique<Grid>()) {
  if (phase >= frame.phases) throw std::invalid_argument("PhaseSurface: no such phase");
  initializeOpenVdb();
  const double s = settings.spacing;
  const double h = settings.supportFactor * s;
  const double voxel = settings.voxel > 0 ? settings.voxel : s / 2;
  const CubicSplineKernel kernel{Real(h)};
  const double V0 = s * s * s;
  const double r0 = latticeDensityRatio(kernel, {s, s, s}, V0);
  const float scale = float(V0 / r0);

  // Outside the sampled leaves the field is 0 (no phase): f = 1/2.
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(0.5f);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid_->grid = grid;
  const ParticleCells cells = binParticles(frame, phase, h, settings.minAlpha);
  if (cells.x.empty()) return;

  // The leaves within h of a particle (each particle's support box touches at most 2 leaves a
  // side at the default voxel), in one pass, then every voxel of them sampled.
  openvdb::FloatTree& tree = grid->tree();
  const openvdb::math::Transform& xf = grid->transform();
  for (const Vec3T<float>& p : cells.x) {
    const openvdb::Coord a = xf.worldToIndexCellCentered(openvdb::Vec3d(p.x - h, p.y - h, p.z - h));
    const openvdb::Coord b = xf.worldToIndexCellCentered(openvdb::Vec3d(p.x + h, p.y + h, p.z + h));
    constexpr int L = openvdb::FloatTree::LeafNodeType::DIM;
    for (int k = a.z() & ~(L - 1); k <= b.z(); k += L)
      for (int j = a.y() & ~(L - 1); j <= b.y(); j += L)
        for (int i = a.x() & ~(L - 1); i <= b.x(); i += L) tree.touchLeaf(openvdb::Coord(i, j, k));
  }
  std::vector<openvdb::FloatTree::LeafNodeType*> leaves;
  leaves.reserve(tree.leafCount());
  for (auto it = tree.beginLeaf(); it; ++it) leaves.push_back(it.getLeaf());

  const float h2 = float(h * h);
  forEachParticle(policy, Index(leaves.size()), [&](Index l) {
    openvdb::FloatTree::LeafNodeType& leaf = *leaves[l];
    for (auto v = leaf.beginValueAll(); v; ++v) {
      const openvdb::Vec3d w = xf.indexToWorld(v.getCoord());
      const int ci = cells.clampCell(w.x(), cells.lo.x, cells.nx), cj = cells.clampCell(w.y(), cells.lo.y, cells.ny),
                ck = cells.clampCell(w.z(), cells.lo.z, cells.nz);
      float c = 0;
      for (int k = std::max(ck - 1, 0); k <= std::min(ck + 1, cells.nz - 1); ++k)
        for (int j = std::max(cj - 1, 0); j <= std::min(cj + 1, cells.ny - 1); ++j) {
          const std::size_t row = cells.index(0, j, k);
          const Index from = cells.start[row + std::max(ci - 1, 0)];
          const Index to = cells.start[row + std::min(ci + 1, cells.nx - 1) + 1];
          for (Index q = from; q < to; ++q) {
            const float dx = float(w.x()) - cells.x[q].x, dy = float(w.y()) - cells.x[q].y,
                        dz = float(w.z()) - cells.x[q].z;
            const float r2 = dx * dx + dy * dy + dz * dz;
            if (r2 < h2) c += cells.a[q] * float(kernel.W(Real(std::sqrt(r2))));
          }
        }
      v.setValue(0.5f - scale * c);
      v.setValueOn();
    }
  });
}

PhaseSurface::~PhaseSurface() = default;
PhaseSurface::PhaseSurface(PhaseSurface&&) noexcept = default;
PhaseSurface& PhaseSurface::operator=(PhaseSurface&&) noexcept = default;

std::size_t PhaseSurface::activeVoxels() const {
  return std::size_t(grid_->grid->activeVoxelCount());
}

SurfaceMesh PhaseSurface::mesh() const {
  SurfaceMesh m;
  if (grid_->grid->tree().leafCount() == 0) return m;
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid_->grid, points, triangles, quads, /*isovalue=*/0.0, /*adaptivity=*/0.0);
  m.points.reserve(points.size());
  for (const openvdb::Vec3s& p : points) m.points.push_back({p.x(), p.y(), p.z()});
  // OpenVDB winds its polygons clockwise seen from outside (Houdini's convention): reversed here,
  // as OBJ readers and enclosedVolume() expect.
  for (const openvdb::Vec3I& t : triangles) m.triangles.push_back({Index(t[0]), Index(t[2]), Index(t[1])});
  for (const openvdb::Vec4I& q : quads) m.quads.push_back({Index(q[0]), Index(q[3]), Index(q[2]), Index(q[1])});
  return m;
}

void PhaseSurface::writeVdb(const std::string& path, const std::string& gridName) const {
  openvdb::FloatGrid::Ptr ls = grid_->grid->tree().leafCount() == 0
                                   ? openvdb::FloatGrid::create(float(3 * grid_->grid->voxelSize().x()))
                                   : openvdb::tools::levelSetRebuild(*grid_->grid, 0.0f, 3.0f);
  ls->setTransform(grid_->grid->transform().copy());
  ls->setGridClass(openvdb::GRID_LEVEL_SET);
  ls->setName(gridName);
  const std::string part = path + ".part";
  try {
    openvdb::io::File file(part);
    file.write({ls});
    file.close();
  } catch (const openvdb::Exception& e) {
    std::remove(part.c_str());
    throw WriteError(path, e.what());
  }
  std::error_code ec;
  std::filesystem::rename(part, path, ec);
  if (ec) {
    std::remove(part.c_str());
    throw WriteError(path, ec.message());
  }
}

double SurfaceMesh::enclosedVolume() const {
  double v = 0;
  auto tri = [&](Index a, Index b, Index c) {
    const Vec3d p(points[a]), q(points[b]), r(points[c]);
    v += dot(p, cross(q, r)) / 6;
  };
  for (const auto& t : triangles) tri(t[0], t[1], t[2]);
  for (const auto& q : quads) {
    tri(q[0], q[1], q[2]);
    tri(q[0], q[2], q[3]);
  }
  return v;
}

double SurfaceMesh::area() const {
  double a = 0;
  auto tri = [&](Index i, Index j, Index k) {
    const Vec3d p(points[i]), q(points[j]), r(points[k]);
    a += 0.5 * norm(cross(q - p, r - p));
  };
  for (const auto& t : triangles) tri(t[0], t[1], t[2]);
  for (const auto& q : quads) {
    tri(q[0], q[1], q[2]);
    tri(q[0], q[2], q[3]);
  }
  return a;
}

std::string encodeObj(const SurfaceMesh& mesh, const std::string& comment) {
  std::string out = "# " + comment + "\n";
  out.reserve(out.size() + mesh.points.size() * 36 + (mesh.triangles.size() + mesh.quads.size()) * 30);
  char line[96];
  for (const auto& p : mesh.points) {
    const int n = std::snprintf(line, sizeof line, "v %.7g %.7g %.7g\n", double(p.x), double(p.y), double(p.z));
    out.append(line, std::size_t(n));
  }
  for (const auto& t : mesh.triangles) {
    const int n = std::snprintf(line, sizeof line, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
    out.append(line, std::size_t(n));
  }
  for (const auto& q : mesh.quads) {
    const int n = std::snprintf(line, sizeof line, "f %u %u %u %u\n", q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1);
    out.append(line, std::size_t(n));
  }
  return out;
}

}  // namespace mixsph
