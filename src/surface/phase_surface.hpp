#pragma once
// The surface of one phase of a frame (mixsph surface): the colour field of phase k,
//
//   c_k(x) = sum_j V0 alpha_k,j W(|x - x_j|, h) / r0,
//
// with r0 the same sum over a cubic lattice of spacing s (latticeDensityRatio), so that c_k = 1
// inside pure phase k at rest. Its level c_k = 1/2 lies about s/2 beyond the outer particles of a
// block, where the cells the particles stand for end: the phase's surface. The field is sampled
// on an OpenVDB grid (voxels of s/2 by default) over the leaves within h of the phase's
// particles, each voxel a gather over the particles around it (independent of the thread
// count), stored as the level set f = 1/2 - c_k (negative inside), and meshed with
// openvdb::tools::volumeToMesh. OpenVDB stays inside the .cpp.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "core/vec3.hpp"
#include "render/frame_reader.hpp"

namespace mixsph {

struct SurfaceSettings {
  double spacing = 0.01;     // s (m): the particles' rest volume is s^3
  double supportFactor = 2;  // h = supportFactor * s, as the solver's kernel
  double voxel = 0;          // voxel size (m); 0: s / 2
  double minAlpha = 1e-3;    // particles holding less of the phase are left out
};

// Triangles and quads over shared points, outward-facing (counter-clockwise seen from outside).
struct SurfaceMesh {
  std::vector<Vec3T<float>> points;
  std::vector<std::array<Index, 3>> triangles;
  std::vector<std::array<Index, 4>> quads;

  bool empty() const { return triangles.empty() && quads.empty(); }
  // The volume enclosed (divergence theorem over the faces; > 0 for outward faces), m^3.
  double enclosedVolume() const;
  double area() const;  // m^2
};

class PhaseSurface {
 public:
  // Samples c_k of `frame`'s phase `phase` (< frame.phases).
  PhaseSurface(const FrameData& frame, Index phase, const SurfaceSettings& settings,
               const ExecutionPolicy& policy = {});
  ~PhaseSurface();
  PhaseSurface(PhaseSurface&&) noexcept;
  PhaseSurface& operator=(PhaseSurface&&) noexcept;

  // The level c_k = 1/2 as polygons (empty when the phase is nowhere).
  SurfaceMesh mesh() const;
  // The surface as an OpenVDB narrow-band level set (signed distance in m, 3 voxels on each
  // side) named `gridName`, written to `path` atomically (a part file renamed).
  void writeVdb(const std::string& path, const std::string& gridName) const;
  // Voxels sampled (active), for reports and tests.
  std::size_t activeVoxels() const;

 private:
  struct Grid;
  std::unique_ptr<Grid> grid_;
};

// Wavefront OBJ text of a mesh (v lines, then f lines with 1-based indices), `comment` first.
std::string encodeObj(const SurfaceMesh& mesh, const std::string& comment);

}  // namespace mixsph
