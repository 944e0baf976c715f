#include "scene/control_builder.hpp"

#include <limits>
#include <memory>

#include "control/phase_controls.hpp"
#include "core/error.hpp"
#include "geometry/lattice_fill.hpp"
#include "geometry/primitives.hpp"
#include "geometry/shell_sampling.hpp"
#include "scene/scene_builder.hpp"
#include "scene/schema.hpp"

namespace mixsph {

namespace {

std::unique_ptr<Shape> controlShape(const ControlShapeSpec& spec, const std::string& path) {
  if (spec.type == "box") return std::make_unique<BoxShape>(spec.min, spec.max);
  std::unique_ptr<Shape> shape = makeShape(spec, spec.type, path);
  if (!(shape->volume() > 0)) throw InputError(path, "the shape has no volume");
  return shape;
}

Region makeRegion(const std::vector<ControlShapeSpec>& shapes, const std::string& path) {
  std::vector<std::unique_ptr<Shape>> parts;
  for (std::size_t r = 0; r < shapes.size(); ++r) parts.push_back(controlShape(shapes[r], schema::elementPath(path, r)));
  return Region(std::move(parts));
}

// The lattice of the control particles, half a spacing in from the domain's corner, at their own
// spacing: by default twice the particles', so that a fluid particle has about four within h
// (as many as the fluid, 33, would cost as much again as the fluid's own neighbour search).
Lattice controlLattice(const Scene& scene, const ControlSpec& c) {
  const double s = c.spacing.value_or(2 * scene.solver.spacing);
  return Lattice{scene.domain.lo + Vec3d(0.5, 0.5, 0.5) * s, s};
}

std::vector<Vec3d> toDouble(const std::vector<Vec3>& points) {
  return std::vector<Vec3d>(points.begin(), points.end());
}

// The lattice points inside the region (the union of its shapes: each point once).
std::vector<Vec3d> fillRegion(const Region& region, const Lattice& lattice) {
  std::vector<Vec3d> points;
  long first[3], last[3];
  lattice.indexRange(region.bounds(), first, last);
  for (long k = first[2]; k <= last[2]; ++k)
    for (long j = first[1]; j <= last[1]; ++j)
      for (long i = first[0]; i <= last[0]; ++i)
        if (const Vec3d p = lattice.point(i, j, k); region.contains(p)) points.push_back(p);
  return points;
}

std::unique_ptr<PhaseControl> makeControl(const Scene& scene, const ControlSpec& c, const std::string& path) {
  const ControlWindow window{c.start, c.end.value_or(std::numeric_limits<double>::infinity()), c.ramp,
                             c.release.value_or(c.ramp)};
  const Index phase = c.phaseIndex;
  if (c.type == "attract")
    return std::make_unique<AttractControl>(phase, window, makeRegion(c.region, path + ".region"), c.strength,
                                            c.center, wallMotion(c.motion));
  if (c.type == "control_particles") {
    std::vector<ControlTarget> targets;
    const Lattice lattice = controlLattice(scene, c);
    for (std::size_t t = 0; t < c.targets.size(); ++t) {
      const std::string tp = schema::elementPath(path + ".targets", t);
      const std::unique_ptr<Shape> shape = controlShape(c.targets[t], tp);
      ControlTarget target{c.targets[t].time, {}};
      if (c.sample == ControlSampling::Volume) {
        target.points = toDouble(fillLattice(*shape, lattice));
      } else {
        ShellOptions one;
        one.layers = 1;
        target.points = toDouble(sampleShell(*shape, lattice, FluidSide::Outside, one).x);
      }
      if (target.points.empty()) throw InputError(tp, "the target holds no control particle at this spacing");
      targets.push_back(std::move(target));
    }
    return std::make_unique<NearFieldControl>(
        phase, window, ControlParticles(std::move(targets), wallMotion(c.motion), c.blend, Real(c.strength), Real(c.k3)));
  }
  if (c.type == "pattern") {
    GreyImage image;
    try {
      image = readGreyPng(c.image);
    } catch (const InputError& e) {
      throw InputError(path + ".image", e.what());
    }
    PatternPlane plane;
    plane.origin = c.origin;
    plane.uAxis = c.uAxis / norm(c.uAxis);
    const Vec3d v = c.vAxis - plane.uAxis * dot(c.vAxis, plane.uAxis);
    plane.vAxis = v / norm(v);
    plane.width = c.width;
    plane.height = c.height;
    return std::make_unique<PatternControl>(phase, window, makeRegion(c.region, path + ".region"),
                                            PatternField(std::move(image), plane, c.blur), c.strength);
  }
  if (c.type == "prescribed_velocity") {
    std::vector<VelocityKeyframe> keys;
    for (const VelocityKeyframeSpec& k : c.keyframes) keys.push_back({k.time, k.velocity});
    if (keys.empty()) keys.push_back({0, c.velocity});
    return std::make_unique<PrescribedVelocityControl>(phase, window, std::move(keys));
  }
  // filter
  Region region = makeRegion(c.region, path + ".region");
  std::optional<ControlParticles> nearField;
  if (c.strength > 0) {
    std::vector<ControlTarget> fill{{0, fillRegion(region, controlLattice(scene, c))}};
    if (fill[0].points.empty()) throw InputError(path + ".region", "the filter holds no control particle");
    nearField.emplace(std::move(fill), RigidMotion{}, 0.0, Real(c.strength), Real(c.k3));
  }
  return std::make_unique<FilterControl>(phase, window, std::move(region), c.drag, std::move(nearField));
}

}  // namespace

void addControls(MixtureSolver& solver, const Scene& scene, const std::string& where) {
  for (std::size_t c = 0; c < scene.controls.size(); ++c)
    solver.addControl(makeControl(scene, scene.controls[c], where + ": " + schema::elementPath("controls", c)));
}

}  // namespace mixsph
