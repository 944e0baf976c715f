#include "experiments/control.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "control/pattern_field.hpp"
#include "control/phase_controls.hpp"
#include "experiments/experiment.hpp"
#include "experiments/experiment_support.hpp"
#include "mixture/diagnostics.hpp"
#include "render/png_writer.hpp"
#include "scene/scene_loader.hpp"

namespace mixsph {

double shareNearSphere(const MixtureSolver& s, Index phase, const Vec3d& center, double radius, double reach) {
  const Index K = s.phases().count();
  const auto x = s.store().get(s.fields().x);
  const auto alpha = s.store().get(s.fields().alpha);
  double near = 0, all = 0;
  for (Index i = 0; i < s.particleCount(); ++i) {
    const double a = alpha[std::size_t(i) * K + phase];
    all += a;
    if (norm(Vec3d(x[i]) - center) <= radius + reach) near += a;
  }
  return all > 0 ? near / all : 0.0;
}

std::vector<double> shareAbove(const MixtureSolver& s, double level) {
  const Index K = s.phases().count();
  const auto x = s.store().get(s.fields().x);
  const auto alpha = s.store().get(s.fields().alpha);
  std::vector<double> above(K, 0.0), all(K, 0.0);
  for (Index i = 0; i < s.particleCount(); ++i)
    for (Index k = 0; k < K; ++k) {
      const double a = alpha[std::size_t(i) * K + k];
      all[k] += a;
      if (x[i].y > level) above[k] += a;
    }
  // What left the scene (sinks, the domain's faces) counts as neither above nor below.
  const double V0 = s.params().restVolume();
  for (Index k = 0; k < K; ++k) all[k] += s.removedVolume()[k] / V0;
  for (Index k = 0; k < K; ++k) above[k] = all[k] > 0 ? above[k] / all[k] : 0.0;
  return above;
}

PatternMatch matchPattern(const MixtureSolver& s, const Scene& scene, std::size_t control, int columns) {
  const ControlSpec& c = scene.controls.at(control);
  const Vec3d u = c.uAxis / norm(c.uAxis);
  const Vec3d v0 = c.vAxis - u * dot(c.vAxis, u), v = v0 / norm(v0);
  PatternMatch m;
  m.width = columns;
  m.height = std::max(1, int(std::lround(columns * c.height / c.width)));
  const std::size_t cells = std::size_t(m.width) * m.height;
  // The pattern's darkness per cell: the mean of 1 - grey over its pixels.
  const GreyImage image = readGreyPng(c.image);
  std::vector<double> dark(cells, 0.0), pixels(cells, 0.0);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const int cx = std::min(m.width - 1, x * m.width / image.width);
      const int cy = std::min(m.height - 1, y * m.height / image.height);
      dark[std::size_t(cy) * m.width + cx] += 1.0 - image.at(x, y);
      pixels[std::size_t(cy) * m.width + cx] += 1;
    }
  for (std::size_t i = 0; i < cells; ++i) dark[i] /= std::max(1.0, pixels[i]);
  // The phase's fraction per cell, seen from above (all depths).
  std::vector<double> sum(cells, 0.0), count(cells, 0.0);
  const Index K = s.phases().count();
  const auto x = s.store().get(s.fields().x);
  const auto alpha = s.store().get(s.fields().alpha);
  for (Index i = 0; i < s.particleCount(); ++i) {
    const Vec3d d = Vec3d(x[i]) - c.origin;
    const double pu = dot(d, u) / c.width, pv = dot(d, v) / c.height;
    if (pu < 0 || pu >= 1 || pv <= 0 || pv > 1) continue;
    const int cx = std::min(m.width - 1, int(pu * m.width)), cy = std::min(m.height - 1, int((1 - pv) * m.height));
    sum[std::size_t(cy) * m.width + cx] += alpha[std::size_t(i) * K + c.phaseIndex];
    count[std::size_t(cy) * m.width + cx] += 1;
  }
  m.alpha.assign(cells, -1.0);
  m.darkness = dark;
  double n = 0, ma = 0, md = 0;
  for (std::size_t i = 0; i < cells; ++i)
    if (count[i] > 0) {
      m.alpha[i] = sum[i] / count[i];
      n += 1;
      ma += m.alpha[i];
      md += dark[i];
    }
  if (n < 2) return m;
  ma /= n;
  md /= n;
  double cov = 0, va = 0, vd = 0;
  for (std::size_t i = 0; i < cells; ++i)
    if (m.alpha[i] >= 0) {
      cov += (m.alpha[i] - ma) * (dark[i] - md);
      va += (m.alpha[i] - ma) * (m.alpha[i] - ma);
      vd += (dark[i] - md) * (dark[i] - md);
    }
  m.correlation = va > 0 && vd > 0 ? cov / std::sqrt(va * vd) : 0.0;
  return m;
}

Image patternImage(const PatternMatch& m, const Vec3d& phaseColor, const Vec3d& otherColor) {
  constexpr int scale = 8, gap = 2;
  Image img((2 * m.width + gap) * scale, m.height * scale);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) img.set(x, y, {1, 1, 1});
  for (int cy = 0; cy < m.height; ++cy)
    for (int cx = 0; cx < m.width; ++cx) {
      const std::size_t i = std::size_t(cy) * m.width + cx;
      const double g = 1 - m.darkness[i];
      const Vec3d fluid = m.alpha[i] < 0 ? Vec3d(1, 1, 1) : phaseColor * m.alpha[i] + otherColor * (1 - m.alpha[i]);
      for (int y = 0; y < scale; ++y)
        for (int x = 0; x < scale; ++x) {
          img.set(cx * scale + x, cy * scale + y, {g, g, g});
          img.set((m.width + gap + cx) * scale + x, cy * scale + y, fluid);
        }
    }
  return img;
}

namespace {

std::string percent(double share) {
  return formatNumber(100 * share, 3) + " %";
}

double maxOf(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

}  // namespace

void controlExperiment(const ExperimentOptions& o) {
  std::ostringstream md;
  md << "# control: steering one phase at a time (section 6.2)\n\n";
  auto load = [&](const std::string& name, std::string& file) {
    file = scenePath(o, name);
    std::vector<std::string> set;
    if (o.endTime) set.push_back("time.end=" + std::to_string(*o.endTime));
    return loadScene(file, set);
  };
  std::vector<std::vector<std::string>> timing;
  auto timed = [&](const Scene& scene, const RunResult& r, const char* paper) {
    timing.push_back({scene.name, std::to_string(r.steps), formatNumber(r.meanMs.neighbors, 3),
                      formatNumber(r.meanMs.density, 3), formatNumber(r.meanMs.momentum, 3),
                      formatNumber(r.meanMs.control, 3), formatNumber(r.meanMs.transport, 3),
                      formatNumber(r.meanMs.step, 3), paper});
    say(o, "control: " + scene.name + " done, " + formatNumber(r.meanMs.step, 3) + " ms/step");
  };

  {  // Static geometry transport (Fig. 6).
    std::string file;
    const Scene scene = load("bunny_transport", file);
    say(o, "control: " + scene.name);
    std::vector<std::vector<std::string>> rows;
    const RunResult r = runInto(scene, file, path(o, scene.name), o, [&](const MixtureSolver& s, const FrameRecord& f) {
      if (f.frame % 25 != 0) return;
      const MixtureDiagnostics d = diagnose(s);
      const Vec3d c = d.centroid[0];
      rows.push_back({formatNumber(f.time, 3), formatNumber(1e3 * c.x, 4), formatNumber(1e3 * c.y, 4),
                      formatNumber(1e3 * c.z, 4)});
    });
    timed(scene, r, "14.78 (transport only)");
    md << "## " << scene.name << "\n\nThe particles held in the bunny, the red phase's centre of volume (mm) as u "
       << "turns (+x, then +y from 1 to 1.5 s, then -x from 2.5 to 3 s); largest volume error of a phase over the "
          "frames "
       << formatNumber(maxOf(r.maxVolumeError), 3) << ":\n\n"
       << markdownTable({"t (s)", "x", "y", "z"}, rows) << "\n";
  }
  {  // Shape control (Fig. 7).
    std::string file;
    const Scene scene = load("shape_control", file);
    say(o, "control: " + scene.name);
    std::size_t near = 0;
    while (scene.controls.at(near).type != "control_particles") ++near;
    const ControlSpec& cp = scene.controls[near];
    const ControlShapeSpec& sphere = cp.targets.at(0);
    const double sphereEnd = cp.targets.size() > 1 ? cp.targets[1].time : cp.end.value_or(scene.time.end);
    const double h = scene.solver.supportRadius();
    double atSphereEnd = -1, lifted = -1, fellBack = -1;
    // "Out of the tank": above the fluid's surface at the start by a support radius.
    const double surface = scene.fluid.at(0).max.y + h;
    const RunResult r = runInto(scene, file, path(o, scene.name), o, [&](const MixtureSolver& s, const FrameRecord& f) {
      if (atSphereEnd < 0 && f.time >= sphereEnd - 1e-9) {
        atSphereEnd = shareNearSphere(s, 0, sphere.center, sphere.radius, h);
        lifted = shareAbove(s, surface)[0];
      }
      fellBack = 1 - shareAbove(s, surface)[0];
    });
    timed(scene, r, "43.90 (13.04, 26.18)");
    md << "## " << scene.name << "\n\nAt the end of the sphere stage (t = " << formatNumber(sphereEnd, 3) << " s) "
       << percent(atSphereEnd) << " of the red volume lies within h of the sphere and " << percent(lifted)
       << " a support radius above the fluid's first surface; at the end, " << percent(fellBack)
       << " is below it again.\n\n";
  }
  {  // Pattern control (Fig. 12).
    std::string file;
    const Scene scene = load("pattern_control", file);
    say(o, "control: " + scene.name);
    std::size_t control = 0;
    while (scene.controls.at(control).type != "pattern") ++control;
    PatternMatch m;
    const RunResult r = runInto(scene, file, path(o, scene.name), o, [&](const MixtureSolver& s, const FrameRecord&) {
      m = matchPattern(s, scene, control, 64);
    });
    timed(scene, r, "23.46 (5.95, 14.46)");
    const Index k = scene.controls[control].phaseIndex;
    writePng(patternImage(m, scene.phases[k].color, scene.phases[1 - k].color), path(o, "pattern.png"));
    md << "## " << scene.name << "\n\nSeen from above at the end, the red fraction per cell of a " << m.width << " x "
       << m.height << " grid over the image correlates with the image's darkness by " << formatNumber(m.correlation, 3)
       << " (Pearson):\n\n![the pattern and the red phase from above](pattern.png)\n\n";
  }
  {  // Filtration (Fig. 1).
    std::string file;
    const Scene scene = load("filtration", file);
    say(o, "control: " + scene.name);
    double level = 0;
    std::vector<double> above;
    const RunResult r = runInto(scene, file, path(o, scene.name), o, [&](const MixtureSolver& s, const FrameRecord&) {
      for (const auto& c : s.controls())
        if (const auto* f = dynamic_cast<const FilterControl*>(c.get())) level = f->region().bounds().lo.y;
      above = shareAbove(s, level);
    });
    timed(scene, r, "33.23 (8.03, 19.87)");
    md << "## " << scene.name << "\n\nAt the end, " << percent(above.at(0)) << " of the red volume is above the "
       << "filter's lower face (y = " << formatNumber(level, 3) << " m) and " << percent(1 - above.at(1))
       << " of the green volume below it.\n\n";
  }
  md << "## Cost\n\nMean over each whole run, " << resolvedThreadCount(o.policy) << " threads:\n\n"
     << markdownTable({"scene", "steps", "neighbours", "density", "momentum", "of it controls", "transport", "ms/step",
                       "paper ms/step (momentum, transport)"},
                      timing);
  writeText(path(o, "report.md"), md.str());
}

}  // namespace mixsph
