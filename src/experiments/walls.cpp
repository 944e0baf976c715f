#include "experiments/walls.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "experiments/experiment.hpp"
#include "experiments/experiment_support.hpp"
#include "io/simulation.hpp"
#include "mixture/diagnostics.hpp"
#include "scene/scene_loader.hpp"

namespace mixsph {

namespace {

const char* kRestTank = R"({
  "name": "rest_tank",
  "phases": [ {"name": "a", "density": 1000}, {"name": "b", "density": 1000} ],
  "particles": {"spacing": 0.01},
  "time": {"cfl": 0.9, "end": 1.0, "frame_rate": 20},
  "domain": {"min": [0, 0, 0], "max": [0.2, 0.3, 0.2]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.2, 0.15, 0.2], "fractions": [0.5, 0.5]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.2, 0.3, 0.2]} ]
})";

const char* kImpact = R"({
  "name": "impact",
  "phases": [ {"name": "a", "density": 1000}, {"name": "b", "density": 1000} ],
  "particles": {"spacing": 0.01},
  "time": {"cfl": 0.9, "end": 0.2, "frame_rate": 50},
  "model": {"gravity": [0, 0, 0]},
  "domain": {"min": [0, 0, 0], "max": [0.4, 0.4, 0.4]},
  "fluid": [ {"type": "box", "min": [0.1, 0.1, 0.1], "max": [0.2, 0.2, 0.2], "fractions": [1, 0],
              "velocity": [-1, 0, 0]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.4, 0.4, 0.4], "open": []} ]
})";

// The block's extent across the motion (y, z) in each case; it spans x in [0.1, 0.2].
std::pair<std::string, std::string> impactExtent(ImpactCase c) {
  switch (c) {
    case ImpactCase::Flat:
      return {"[0.1,0.15,0.15]", "[0.2,0.25,0.25]"};
    case ImpactCase::EdgeMirror:
      return {"[0.1,0.15,0.1]", "[0.2,0.25,0.3]"};
    case ImpactCase::Edge:
      return {"[0.1,0.15,0]", "[0.2,0.25,0.1]"};
    case ImpactCase::CornerMirror:
      return {"[0.1,0.1,0.1]", "[0.2,0.3,0.3]"};
    case ImpactCase::Corner:
      return {"[0.1,0,0]", "[0.2,0.1,0.1]"};
  }
  return {};
}

}  // namespace

RestTank measureRestTank(const std::vector<std::string>& overrides, double end, const ExecutionPolicy& policy) {
  std::vector<std::string> set{"time.end=" + std::to_string(end)};
  set.insert(set.end(), overrides.begin(), overrides.end());
  Simulation sim(experimentScene(kRestTank, set, "rest_tank"), "rest_tank", policy);
  const MixtureSolver& s = sim.solver();
  const double rhoGH = 1000 * 9.81 * 0.15, spacing = s.params().spacing;
  const MixtureDiagnostics d0 = diagnose(s);
  const double e0 = d0.kineticEnergy + d0.potentialEnergy;
  RestTank r;
  sim.run({}, nullptr, nullptr, [&](const FrameRecord& f) {
    r.energyGrowth = std::max(r.energyGrowth, (f.kineticEnergy + f.potentialEnergy - e0) / d0.mass);
    if (f.time < 0.5 * end - 1e-9) return;
    r.maxSpeed = std::max(r.maxSpeed, f.maxSpeed);
    const auto x = s.store().get(s.fields().x);
    const auto p = s.store().get(s.fields().p);
    for (Index i = 0; i < s.particleCount(); ++i) {
      r.maxPressure = std::max(r.maxPressure, p[i] / rhoGH);
      const int walls = (x.x[i] < 1.5 * spacing || x.x[i] > 0.2 - 1.5 * spacing) +
                        (x.z[i] < 1.5 * spacing || x.z[i] > 0.2 - 1.5 * spacing) + (x.y[i] < 1.5 * spacing);
      if (walls >= 2) r.maxEdgePressure = std::max(r.maxEdgePressure, p[i] / rhoGH);
    }
  });
  return r;
}

Impact measureImpact(ImpactCase c, const std::vector<std::string>& overrides, const ExecutionPolicy& policy) {
  const auto [lo, hi] = impactExtent(c);
  std::vector<std::string> set{"fluid[0].min=" + lo, "fluid[0].max=" + hi};
  set.insert(set.end(), overrides.begin(), overrides.end());
  Simulation sim(experimentScene(kImpact, set, "impact"), "impact", policy);
  MixtureSolver& s = sim.solver();
  Impact r;
  std::vector<Real> sorted;
  while (s.time() < 0.2 - 1e-9) {
    s.step();
    const auto p = s.store().get(s.fields().p);
    sorted.assign(p.begin(), p.end());
    const std::size_t k = sorted.size() * 99 / 100;
    std::nth_element(sorted.begin(), sorted.begin() + k, sorted.end());
    r.pressure = std::max(r.pressure, double(sorted[k]));
    const auto x = s.store().get(s.fields().x);
    for (Index i = 0; i < s.particleCount(); ++i)
      for (int d = 0; d < 3; ++d) r.outside = std::max({r.outside, -double(x[i][d]), double(x[i][d]) - 0.4});
  }
  r.lostParticles = s.particleCount() != s.initialParticleCount();
  return r;
}

double measureSlide(const std::vector<std::string>& overrides, const ExecutionPolicy& policy) {
  std::vector<std::string> set{"model.gravity=[0,-9.81,0]", "domain.max=[1.4,0.2,0.1]", "walls[0].max=[1.4,0.2,0.1]",
                               "fluid[0].min=[0.2,0,0]",    "fluid[0].max=[0.4,0.04,0.1]",
                               "fluid[0].velocity=[1,0,0]"};
  set.insert(set.end(), overrides.begin(), overrides.end());
  Simulation sim(experimentScene(kImpact, set, "slide"), "slide", policy);
  MixtureSolver& s = sim.solver();
  const double before = diagnose(s).momentum.x;
  while (s.time() < 0.3 - 1e-9) s.step();
  return diagnose(s).momentum.x / before;
}

double measureDamBreakFront(const std::string& scenes, double t, const std::vector<std::string>& overrides,
                            const ExecutionPolicy& policy) {
  std::vector<std::string> set{"output.formats=[]"};
  set.insert(set.end(), overrides.begin(), overrides.end());
  Simulation sim(loadScene(scenes + "/transport_small.json", set), "transport_small", policy);
  MixtureSolver& s = sim.solver();
  while (s.time() < t - 1e-9) s.step();
  const auto x = s.store().get(s.fields().x);
  std::vector<Real> xs(x.x, x.x + s.particleCount());
  const std::size_t k = xs.size() * 995 / 1000;
  std::nth_element(xs.begin(), xs.begin() + k, xs.end());
  return xs[k];
}

void wallsExperiment(const ExperimentOptions& o) {
  const double end = o.endTime.value_or(o.quick ? 0.6 : 1.0);
  // The walls of mixsph's first round: each particle's own pressure mirrored, friction 0.02,
  // fluid on a lattice from the box's corner at zero pressure, viscosity 0.02.
  const std::vector<std::string> firstWalls{"model.boundary=mirrored", "model.wall_viscosity=0.02",
                                            "initial.hydrostatic=false", "initial.fit_to_walls=false",
                                            "model.viscosity=0.02"};
  struct Variant {
    std::string name;
    std::vector<std::string> set;
  };
  std::vector<Variant> rest{{"extrapolated (default), c_CFL 0.9", {}},
                            {"extrapolated, viscosity 0.02, c_CFL 0.9", {"model.viscosity=0.02"}},
                            {"mirrored, friction, lattice start (first walls), c_CFL 0.9", firstWalls},
                            {"extrapolated, lattice start, c_CFL 0.9", {"initial.hydrostatic=false"}}};
  if (!o.quick) {
    rest.push_back({"extrapolated (default), c_CFL 0.5", {"time.cfl=0.5"}});
    std::vector<std::string> slow = firstWalls;
    slow.push_back("time.cfl=0.5");
    rest.push_back({"mirrored, friction, lattice start (first walls), c_CFL 0.5", slow});
  }
  std::vector<std::vector<std::string>> restRows;
  Table restTable{{"variant", "max_speed", "max_pressure_rhogh", "max_edge_pressure_rhogh", "energy_growth"}, {}};
  for (std::size_t v = 0; v < rest.size(); ++v) {
    say(o, "walls: tank at rest, " + rest[v].name);
    const RestTank r = measureRestTank(rest[v].set, end, o.policy);
    restTable.add({double(v), r.maxSpeed, r.maxPressure, r.maxEdgePressure, r.energyGrowth});
    restRows.push_back({rest[v].name, formatNumber(r.maxSpeed, 3), formatNumber(r.maxPressure, 3),
                        formatNumber(r.maxEdgePressure, 3), formatNumber(r.energyGrowth, 2)});
  }
  restTable.write(path(o, "rest_tank.csv"));

  // Impacts with frictionless side walls for both pressures: friction would slow the block
  // before it hits, which no mirror image does.
  std::vector<std::vector<std::string>> impactRows;
  Table impactTable{{"pressure", "flat", "edge_mirror", "edge", "corner_mirror", "corner", "max_outside"}, {}};
  for (const std::string pressure : {"extrapolated", "mirrored"}) {
    say(o, "walls: impacts, " + pressure + " pressure");
    std::vector<double> p;
    double outside = 0;
    for (ImpactCase c : {ImpactCase::Flat, ImpactCase::EdgeMirror, ImpactCase::Edge, ImpactCase::CornerMirror,
                         ImpactCase::Corner}) {
      const Impact i = measureImpact(c, {"model.boundary=" + pressure, "model.wall_viscosity=0"}, o.policy);
      p.push_back(i.pressure);
      outside = std::max(outside, i.outside);
    }
    impactTable.add({pressure == "mirrored" ? 1.0 : 0.0, p[0], p[1], p[2], p[3], p[4], outside});
    impactRows.push_back({pressure, formatNumber(p[0] / 1e3, 3), formatNumber(p[2] / 1e3, 3) + " / " +
                                                                   formatNumber(p[1] / 1e3, 3) + " = " +
                                                                   formatNumber(p[2] / p[1], 3),
                          formatNumber(p[4] / 1e3, 3) + " / " + formatNumber(p[3] / 1e3, 3) + " = " +
                              formatNumber(p[4] / p[3], 3),
                          formatNumber(outside * 1e3, 2)});
  }
  impactTable.write(path(o, "impacts.csv"));

  std::vector<std::vector<std::string>> slideRows;
  for (const std::string friction : {"0", "0.02", "0.4"}) {
    say(o, "walls: sliding block, wall_viscosity " + friction);
    slideRows.push_back({friction, formatNumber(measureSlide({"model.wall_viscosity=" + friction}, o.policy), 4)});
  }

  std::vector<std::vector<std::string>> frontRows;
  for (const Variant& v : std::vector<Variant>{{"default (frictionless)", {}},
                                               {"friction 0.02", {"model.wall_viscosity=0.02"}},
                                               {"first walls", firstWalls}}) {
    say(o, "walls: dam break front, " + v.name);
    std::vector<std::string> row{v.name};
    for (double t : {0.1, 0.2, 0.3}) row.push_back(formatNumber(measureDamBreakFront(o.scenes, t, v.set, o.policy), 4));
    frontRows.push_back(row);
  }

  std::ostringstream md;
  md << "# walls: at rest, impacts, dam break front\n\n"
     << "## A tank filled at rest\n\n"
     << "0.2 x 0.15 x 0.2 m of a 1:1 mixture of equal densities at s = 0.01 m, filled from wall to wall, run to "
     << formatNumber(end, 2)
     << " s. Maxima over the second half: the fastest particle, the highest pressure over rho g H (1.47 kPa), "
        "the same at the floor's edges and corners; and the largest rise of kinetic plus potential energy over the "
        "start, per kilogram (it can only fall in a closed tank).\n\n"
     << markdownTable({"walls", "max speed (m/s)", "max p / rho g H", "at edges and corners", "energy rise (J/kg)"},
                      restRows)
     << "\n## Impacts\n\n"
     << "A 0.1 m block at 1 m/s hits a wall without gravity: the 99th percentile of the particles' pressures, at "
        "its highest (kPa), against the block's mirror image in the middle of the wall, which a frictionless side "
        "wall makes the edge and the corner cases equal to. The water hammer rho c U is 88.5 kPa.\n\n"
     << markdownTable({"pressure", "flat", "edge / its mirror", "corner / its mirror", "deepest beyond a face (mm)"},
                      impactRows)
     << "\n## Friction\n\n"
     << "A block 0.2 x 0.04 x 0.1 m slides at 1 m/s along the floor of a long tank: its momentum along the floor "
        "after 0.3 s over the start's, for each wall friction (`model.wall_viscosity`).\n\n"
     << markdownTable({"wall_viscosity (m^2/s)", "momentum kept"}, slideRows) << "\n## Dam break front\n\n"
     << "scenes/transport_small.json: the front (99.5th percentile of x, m) at 0.1, 0.2 and 0.3 s.\n\n"
     << markdownTable({"walls", "0.1 s", "0.2 s", "0.3 s"}, frontRows);
  writeText(path(o, "report.md"), md.str());
}

}  // namespace mixsph
