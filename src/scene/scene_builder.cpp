#include "scene/scene_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "boundaries/particle_walls.hpp"
#include "boundaries/wall_sampling.hpp"
#include "core/error.hpp"
#include "geometry/lattice_fill.hpp"
#include "geometry/primitives.hpp"
#include "geometry/revolution_shape.hpp"
#include "geometry/shell_sampling.hpp"
#include "geometry/transformed_shape.hpp"
#include "geometry/triangle_mesh.hpp"
#include "neighbors/cell_sort.hpp"
#include "neighbors/neighbor_list.hpp"
#include "scene/control_builder.hpp"
#include "scene/initial_fluid.hpp"
#include "scene/schema.hpp"

namespace mixsph {

namespace {

constexpr double kShapeClearance = 0.6;
constexpr int kPushSteps = 300;          // settling steps at a tenth of the time step
constexpr double kSettleDamping = 0.03;  // s, the time the settling velocities fall by e in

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

// For each point, the nearest wall particle closer than `radius` (its index in s.walls), or -1.
std::vector<long> nearestWallParticles(const std::vector<Vec3>& points, const SampledScene& s, const Scene& scene,
                                       double radius) {
  std::vector<long> nearest(points.size(), -1);
  if (s.walls.x.empty() || points.empty()) return nearest;
  const double spacing = scene.solver.spacing;
  Vec3d lo = scene.domain.lo, hi = scene.domain.hi;
  for (const Vec3& p : s.walls.x) {
    lo = cwiseMin(lo, Vec3d(p));
    hi = cwiseMax(hi, Vec3d(p));
  }
  const ExecutionPolicy policy;
  const double cell = std::max(spacing, radius);
  const UniformGrid grid(lo - Vec3d(cell, cell, cell), hi + Vec3d(cell, cell, cell), cell);
  CellSort sort;
  const Vec3Columns walls(s.walls.x);
  sort.sort(policy, grid, Box{lo - Vec3d(1, 1, 1), hi + Vec3d(1, 1, 1)}, walls.view());
  Vec3Columns sorted;
  for (Index i : sort.order()) sorted.push_back(s.walls.x[i]);
  const Vec3Columns query(points);
  NeighborList close;
  close.build(policy, grid, Real(radius), query.view(), sorted.view(), sort.cellStart(), false);
  for (Index i = 0; i < close.size(); ++i) {
    double best = std::numeric_limits<double>::max();
    for (Index j : close[i]) {
      const double d2 = squaredNorm(Vec3d(points[i]) - Vec3d(sorted[j]));
      if (d2 < best) {
        best = d2;
        nearest[i] = long(sort.order()[j]);
      }
    }
  }
  return nearest;
}

// A shape's lattice points but for those closer than kShapeClearance s to a wall particle. The
// wall's first layer lies s/2 beyond the shape's surface, so this keeps the points inside the
// surface but for a band of 0.1 s: the fill's volume is the shape's (tests/test_scene_shapes.cpp).
// Where a curved or tilted wall cuts the lattice, fluid particles start between 0.6 s and 1.5 s
// from the wall instead of a box's s; the settling phase (initial.settle) moves them into place.
std::vector<Vec3> clearOfWalls(const std::vector<Vec3>& points, const SampledScene& s, const Scene& scene) {
  const std::vector<long> nearest = nearestWallParticles(points, s, scene, kShapeClearance * scene.solver.spacing);
  std::vector<Vec3> kept;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (nearest[i] < 0) kept.push_back(points[i]);
  return kept;
}

// Fluid particles closer than s/2 to a wall particle would start inside the wall.
void checkClearOfWalls(const SampledScene& s, const Scene& scene, const std::vector<Index>& blockOf,
                       const std::string& where) {
  const std::vector<long> nearest = nearestWallParticles(s.fluid.x, s, scene, 0.5 * scene.solver.spacing);
  for (std::size_t i = 0; i < nearest.size(); ++i)
    if (nearest[i] >= 0)
      throw InputError(where + ": " + schema::elementPath("fluid", blockOf[i]),
                       "fluid starts inside " + schema::elementPath("walls", s.wallOf[nearest[i]]) +
                           " (closer than half a particle spacing to its boundary particles)");
}

}  // namespace

std::unique_ptr<Shape> makeShape(const ShapeSpec& spec, const std::string& type, const std::string& path) {
  try {
    const Transform place = Transform::fromParts(spec.scale, spec.rotate.axis, spec.rotate.degrees, spec.translate);
    if (type == "mesh") return std::make_unique<TriangleMesh>(TriangleMesh::loadObj(spec.file).transformed(place));
    std::unique_ptr<Shape> local;
    if (type == "sphere") local = std::make_unique<SphereShape>(spec.center, spec.radius);
    if (type == "cylinder") local = std::make_unique<CylinderShape>(spec.base, spec.axis, spec.radius, spec.height);
    if (type == "revolution") {
      std::vector<ProfilePoint> profile;
      for (const ProfileSpec& q : spec.profile) profile.push_back({q.r, q.h});
      local = std::make_unique<RevolutionShape>(std::move(profile), spec.thickness, spec.origin, spec.axis);
    }
    return std::make_unique<TransformedShape>(std::move(local), place);
  } catch (const InputError& e) {
    throw InputError(path, e.what());
  }
}

SampledScene sampleScene(const Scene& scene, const std::string& where) {
  SampledScene s;
  const double spacing = scene.solver.spacing;
  const Index K = Index(scene.phases.size());
  // The lattice shapes are filled on and shaped walls are seeded from: half a spacing in from
  // the domain's lower corner.
  const Lattice lattice{scene.domain.lo + Vec3d(0.5, 0.5, 0.5) * spacing, spacing};
  for (std::size_t w = 0; w < scene.walls.size(); ++w) {
    const WallSpec& wall = scene.walls[w];
    WallSamples samples;
    if (wall.type == "tank") {
      samples = sampleContainer(wall.min, wall.max, spacing, wall.layers, parseFaces(wall.open));
    } else if (wall.type == "solid_box") {
      samples = sampleSolidBox(wall.min, wall.max, spacing, wall.layers);
    } else {
      const std::string path = where + ": " + schema::elementPath("walls", w);
      const std::unique_ptr<Shape> shape = makeShape(wall, wall.type, path);
      ShellOptions options;
      options.layers = wall.layers;
      ShellSamples shell = sampleShell(*shape, lattice,
                                       wall.side == WallSide::Inside ? FluidSide::Inside : FluidSide::Outside, options);
      if (shell.x.empty()) throw InputError(path, "the wall holds no boundary particle");
      samples.x = std::move(shell.x);
      samples.normal = std::move(shell.normal);
      samples.volume = std::move(shell.volume);
    }
    if (wall.motion.type != MotionType::None) {
      // A moving wall starts where its motion has it at t = 0.
      const RigidState start = wallMotion(wall.motion).state(0);
      for (std::size_t b = 0; b < samples.x.size(); ++b) {
        samples.x[b] = Vec3(start.position(Vec3d(samples.x[b])));
        samples.normal[b] = Vec3(start.direction(Vec3d(samples.normal[b])));
      }
    }
    s.walls.append(samples);
    s.wallOf.insert(s.wallOf.end(), samples.x.size(), Index(w));
  }
  std::vector<Index>& blockOf = s.blockOf;
  const CubicSplineKernel kernel(Real(scene.solver.supportRadius()));
  std::vector<LatticeResponse> lattices;  // per particle, of its block's lattice
  // An incompressible fluid at rest has its rest density at every depth: DFSPH starts uncompressed.
  const bool compress = scene.initial.hydrostatic && scene.solver.pressure == PressureSolver::Wcsph;
  for (std::size_t b = 0; b < scene.fluid.size(); ++b) {
    const FluidBlockSpec& block = scene.fluid[b];
    const std::string path = where + ": " + schema::elementPath("fluid", b);
    std::vector<Vec3> points;
    Vec3d step(spacing, spacing, spacing);
    if (block.type == "box") {
      const BoxContact contact =
          scene.initial.fitToWalls ? wallContacts(block.min, block.max, scene.walls, spacing) : BoxContact{};
      FluidLattice boxLattice = sampleFluidBox(block.min, block.max, spacing, contact);
      points = std::move(boxLattice.points);
      step = boxLattice.step;
      if (points.empty()) throw InputError(path, "the box is thinner than the particle spacing and holds no particle");
    } else {
      // The lattice points inside the shape and the domain, clear of the walls.
      const std::unique_ptr<Shape> shape = makeShape(block, block.type, path);
      points = clearOfWalls(fillLattice(*shape, lattice, Aabb{scene.domain.lo, scene.domain.hi}), s, scene);
      if (points.empty())
        throw InputError(path, "the shape holds no particle inside the domain and clear of the walls");
    }
    for (const Vec3& p : points) {
      s.fluid.x.push_back(p);
      s.fluid.u.push_back(Vec3(block.velocity));
      const std::vector<double>& fractions = block.fractionsAt(Vec3d(p));
      for (Index k = 0; k < K; ++k) s.fluid.alpha.push_back(Real(fractions[k]));
      blockOf.push_back(Index(b));
    }
    if (compress)
      lattices.insert(lattices.end(), points.size(),
                      latticeResponse(kernel, step, scene.solver.restVolume(), scene.solver.gravity));
  }
  if (compress)
    compressHydrostatically(s.fluid, PhaseTable(scene.phases), scene.solver.resolvedStiffness(), scene.solver.gravity,
                            spacing, lattices);
  checkClearOfWalls(s, scene, blockOf, where);
  return s;
}

RigidMotion wallMotion(const MotionSpec& spec) {
  constexpr double degree = std::numbers::pi / 180;
  auto unit = [](const Vec3d& v) { return dot(v, v) > 0 ? v / norm(v) : Vec3d(0, 1, 0); };
  switch (spec.type) {
    case MotionType::None:
      break;
    case MotionType::Keyframes: {
      std::vector<MotionKeyframe> keys;
      for (const KeyframeSpec& k : spec.keyframes)
        keys.push_back({k.time, k.translate, unit(k.rotate.axis) * (k.rotate.degrees * degree)});
      return RigidMotion::keyframed(std::move(keys), spec.interpolation == Interpolation::Smooth, spec.pivot);
    }
    case MotionType::Periodic:
      return RigidMotion::periodic(spec.amplitude, spec.frequency, unit(spec.axis), spec.angularSpeed * degree,
                                   spec.pivot);
  }
  return {};
}

void settle(MixtureSolver& solver, double duration) {
  // The phases held: no drift (the equilibrium model with C_m = 0) and no diffusion.
  const SolverParams run = solver.params();
  SolverParams held = run;
  held.model = MixtureModel::Equilibrium;
  held.separation = 0;
  held.diffusion = 0;
  const FluidFields& f = solver.fields();
  const Index K = solver.phases().count();
  auto scale = [&](Real by) {
    FieldStore& store = solver.mutableStore();
    const auto u = store.get(f.u);
    const auto uk = store.get(f.uk);
    forEachParticle(solver.policy(), store.size(), [&](Index i) {
      u[i] *= by;
      for (Index k = 0; k < K; ++k) uk[std::size_t(i) * K + k] *= by;
    });
  };
  // 1. At a tenth of the time step, strongly damped: particles that start too close to a wall
  //    are pushed apart without flying off.
  held.timeStep = run.timeStep / 10;
  solver.changeParams(held);
  for (int n = 0; n < kPushSteps; ++n) {
    solver.step();
    scale(Real(0.9));
  }
  // 2. At the time step, damped by e every kSettleDamping s (about critical for the sloshing of
  //    a vessel a decimetre across): the fluid flows into the places a cut lattice leaves empty.
  held.timeStep = run.timeStep;
  solver.changeParams(held);
  const Real keep = Real(std::exp(-run.timeStep / kSettleDamping));
  for (std::uint64_t n = 0; n < std::uint64_t(std::ceil(duration / run.timeStep)); ++n) {
    solver.step();
    scale(keep);
  }
  scale(0);
  solver.changeParams(run);
  solver.restartClock();
}

std::unique_ptr<MixtureSolver> makeSolver(const Scene& scene, const std::string& where, ExecutionPolicy policy,
                                          bool settle) {
  SampledScene s = sampleScene(scene, where);
  // Static walls in one set, sorted once; each moving wall's samples with its motion.
  WallSamples fixed;
  MovingWalls moving;
  for (std::size_t w = 0, b = 0; w < scene.walls.size(); ++w) {
    WallSamples own;
    for (; b < s.wallOf.size() && s.wallOf[b] == w; ++b) {
      own.x.push_back(s.walls.x[b]);
      own.normal.push_back(s.walls.normal[b]);
      own.volume.push_back(s.walls.volume[b]);
    }
    if (scene.walls[w].motion.type == MotionType::None)
      fixed.append(own);
    else
      moving.add(std::move(own), wallMotion(scene.walls[w].motion));
  }
  s.walls = WallSamples{};
  const WallPressure pressure =
      scene.solver.boundary == BoundaryMethod::Mirrored ? WallPressure::Mirrored : WallPressure::Extrapolated;
  std::unique_ptr<BoundaryModel> walls =
      std::make_unique<ParticleWalls>(BoundaryParticles(std::move(fixed)), pressure, std::move(moving));
  auto solver = std::make_unique<MixtureSolver>(scene.solver, PhaseTable(scene.phases), std::move(s.fluid),
                                                std::move(walls), policy);
  bool shapes = false;
  for (const FluidBlockSpec& b : scene.fluid) shapes = shapes || b.type != "box";
  if (const double t = scene.initial.resolvedSettle(shapes); t > 0 && settle) {
    mixsph::settle(*solver, t);
    // Two-coloured fills split by their plane where the particles have settled to.
    FieldStore& store = solver->mutableStore();
    const FluidFields& f = solver->fields();
    const auto x = store.get(f.x);
    const auto id = store.get(f.id);
    const auto alpha = store.get(f.alpha);
    const Index K = solver->phases().count();
    for (Index i = 0; i < store.size(); ++i) {
      const FluidBlockSpec& block = scene.fluid[s.blockOf[id[i]]];
      if (block.fractionsBelow.empty()) continue;
      const std::vector<double>& a = block.fractionsAt(Vec3d(x[i]));
      for (Index k = 0; k < K; ++k) alpha[std::size_t(i) * K + k] = Real(a[k]);
    }
    solver->refreshFromFractions();
  }
  FluidSources sources;
  for (const EmitterSpec& e : scene.emitters) {
    EmitterParams p;
    p.center = e.center;
    p.direction = e.direction / norm(e.direction);
    p.disc = e.shape == EmitterShape::Disc;
    p.radius = e.radius;
    p.width = e.width;
    p.height = e.height;
    p.up = e.up;
    p.speed = e.speed;
    for (double a : e.fractions) p.fractions.push_back(Real(a));
    p.start = e.start;
    p.end = e.end.value_or(std::numeric_limits<double>::infinity());
    sources.emitters.push_back(std::move(p));
  }
  for (const SinkSpec& k : scene.sinks) sources.sinks.push_back(Box{k.min, k.max});
  if (!sources.empty()) solver->setSources(sources);
  addControls(*solver, scene, where);
  return solver;
}

}  // namespace mixsph
