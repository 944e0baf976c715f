#include "scene/scene_builder.hpp"

#include "boundaries/particle_walls.hpp"
#include "boundaries/wall_sampling.hpp"
#include "core/error.hpp"
#include "neighbors/cell_sort.hpp"
#include "neighbors/neighbor_list.hpp"
#include "scene/initial_fluid.hpp"
#include "scene/schema.hpp"

namespace mixsph {

namespace {

std::vector<BoxFace> parseFaces(const std::vector<std::string>& names) {
  std::vector<BoxFace> faces;
  for (const std::string& n : names) {
    if (n == "-x") faces.push_back(BoxFace::MinusX);
    if (n == "+x") faces.push_back(BoxFace::PlusX);
    if (n == "-y") faces.push_back(BoxFace::MinusY);
    if (n == "+y") faces.push_back(BoxFace::PlusY);
    if (n == "-z") faces.push_back(BoxFace::MinusZ);
    if (n == "+z") faces.push_back(BoxFace::PlusZ);
  }
  return faces;
}

// Fluid particles closer than s/2 to a wall particle would start inside the wall.
void checkClearOfWalls(const SampledScene& s, const Scene& scene, const std::vector<Index>& blockOf,
                       const std::string& where) {
  if (s.walls.x.empty() || s.fluid.x.empty()) return;
  const double spacing = scene.solver.spacing;
  Vec3d lo = scene.domain.lo, hi = scene.domain.hi;
  for (const Vec3& p : s.walls.x) {
    lo = cwiseMin(lo, Vec3d(p));
    hi = cwiseMax(hi, Vec3d(p));
  }
  const ExecutionPolicy policy;
  const UniformGrid grid(lo - Vec3d(spacing, spacing, spacing), hi + Vec3d(spacing, spacing, spacing), spacing);
  CellSort sort;
  const Vec3Columns walls(s.walls.x);
  sort.sort(policy, grid, Box{lo - Vec3d(1, 1, 1), hi + Vec3d(1, 1, 1)}, walls.view());
  Vec3Columns sorted;
  std::vector<Index> wallOf;
  for (Index i : sort.order()) {
    sorted.push_back(s.walls.x[i]);
    wallOf.push_back(s.wallOf[i]);
  }
  const Vec3Columns fluid(s.fluid.x);
  NeighborList close;
  close.build(policy, grid, Real(0.5 * spacing), fluid.view(), sorted.view(), sort.cellStart(), false);
  for (Index i = 0; i < close.size(); ++i)
    if (!close[i].empty())
      throw InputError(where + ": " + schema::elementPath("fluid", blockOf[i]),
                       "fluid starts inside " + schema::elementPath("walls", wallOf[*close[i].begin()]) +
                           " (closer than half a particle spacing to its boundary particles)");
}

}  // namespace

SampledScene sampleScene(const Scene& scene, const std::string& where) {
  SampledScene s;
  const double spacing = scene.solver.spacing;
  const Index K = Index(scene.phases.size());
  std::vector<Index> blockOf;
  const CubicSplineKernel kernel(Real(scene.solver.supportRadius()));
  std::vector<LatticeResponse> lattices;  // per particle, of its block's lattice
  for (std::size_t b = 0; b < scene.fluid.size(); ++b) {
    const FluidBlockSpec& block = scene.fluid[b];
    const BoxContact contact =
        scene.initial.fitToWalls ? wallContacts(block.min, block.max, scene.walls, spacing) : BoxContact{};
    const FluidLattice lattice = sampleFluidBox(block.min, block.max, spacing, contact);
    const auto& points = lattice.points;
    if (points.empty())
      throw InputError(where + ": " + schema::elementPath("fluid", b),
                       "the box is thinner than the particle spacing and holds no particle");
    for (const Vec3& p : points) {
      s.fluid.x.push_back(p);
      s.fluid.u.push_back(Vec3(block.velocity));
      for (Index k = 0; k < K; ++k) s.fluid.alpha.push_back(Real(block.fractions[k]));
      blockOf.push_back(Index(b));
    }
    if (scene.initial.hydrostatic)
      lattices.insert(lattices.end(), points.size(),
                      latticeResponse(kernel, lattice.step, scene.solver.restVolume(), scene.solver.gravity));
  }
  for (std::size_t w = 0; w < scene.walls.size(); ++w) {
    const WallSpec& wall = scene.walls[w];
    const WallSamples samples = wall.type == "tank"
                                    ? sampleContainer(wall.min, wall.max, spacing, wall.layers, parseFaces(wall.open))
                                    : sampleSolidBox(wall.min, wall.max, spacing, wall.layers);
    s.walls.append(samples);
    s.wallOf.insert(s.wallOf.end(), samples.x.size(), Index(w));
  }
  if (scene.initial.hydrostatic)
    compressHydrostatically(s.fluid, PhaseTable(scene.phases), scene.solver.resolvedStiffness(), scene.solver.gravity,
                            spacing, lattices);
  checkClearOfWalls(s, scene, blockOf, where);
  return s;
}

std::unique_ptr<MixtureSolver> makeSolver(const Scene& scene, const std::string& where, ExecutionPolicy policy) {
  SampledScene s = sampleScene(scene, where);
  std::unique_ptr<BoundaryModel> walls;
  switch (scene.solver.boundary) {
    case BoundaryMethod::Extrapolated:
      walls = std::make_unique<ParticleWalls>(BoundaryParticles(std::move(s.walls)), WallPressure::Extrapolated);
      break;
    case BoundaryMethod::Mirrored:
      walls = std::make_unique<ParticleWalls>(BoundaryParticles(std::move(s.walls)), WallPressure::Mirrored);
      break;
  }
  return std::make_unique<MixtureSolver>(scene.solver, PhaseTable(scene.phases), std::move(s.fluid), std::move(walls),
                                         policy);
}

}  // namespace mixsph
