#include "experiments/mixing.hpp"

#include <sstream>

#include "experiments/experiment.hpp"
#include "experiments/experiment_support.hpp"
#include "scene/scene_loader.hpp"

namespace mixsph {

double fractionVariance(const MixtureSolver& s) {
  const Index K = s.phases().count(), n = s.particleCount();
  const auto alpha = s.store().get(s.fields().alpha);
  double sum = 0, sum2 = 0;
  for (Index i = 0; i < n; ++i) {
    const double a = alpha[std::size_t(i) * K];
    sum += a;
    sum2 += a * a;
  }
  if (n == 0) return 0;
  const double mean = sum / n;
  return sum2 / n - mean * mean;
}

MixingHistory measureMixing(const std::string& sceneFile, double end, const ExecutionPolicy& policy) {
  const Scene scene = loadScene(sceneFile, {"time.end=" + std::to_string(end), "output.formats=[]"});
  Simulation sim(scene, sceneFile, policy);
  MixingHistory h;
  const RunResult r = sim.run({}, nullptr, nullptr, [&](const FrameRecord& f) {
    h.time.push_back(f.time);
    h.variance.push_back(fractionVariance(sim.solver()));
  });
  if (!r.completed) throw BlowUpError(sceneFile + ": " + r.failure);
  h.msPerStep = r.meanMs.step;
  return h;
}

namespace {

// The first time the variance falls to `share` of its start (or -1 if it never does).
double timeToShare(const MixingHistory& h, double share) {
  for (std::size_t f = 0; f < h.time.size(); ++f)
    if (h.variance[f] <= share * h.variance.front()) return h.time[f];
  return -1;
}

}  // namespace

void mixingExperiment(const ExperimentOptions& o) {
  const std::vector<std::string> names{"fast_mixing", "fast_mixing_stirred"};
  std::vector<MixingHistory> runs;
  std::vector<std::string> files;
  for (const std::string& name : names) {
    files.push_back(scenePath(o, name));
    const Scene scene = loadScene(files.back(), {});
    const double end = o.endTime.value_or(scene.time.end);
    say(o, "mixing: " + scene.name + " to " + formatNumber(end, 3) + " s");
    // The runs write their stats and the last frame, for the picture.
    std::vector<std::string> set{"time.end=" + std::to_string(end), "output.formats=[\"ply\"]"};
    const Scene run = loadScene(files.back(), set);
    MixingHistory h;
    const RunResult r = runInto(run, files.back(), path(o, name), o, [&](const MixtureSolver& s, const FrameRecord& f) {
      h.time.push_back(f.time);
      h.variance.push_back(fractionVariance(s));
    });
    h.msPerStep = r.meanMs.step;
    runs.push_back(std::move(h));
  }
  Table history;
  history.columns = {"time", "variance_still", "variance_stirred", "unmixed_still", "unmixed_stirred"};
  for (std::size_t f = 0; f < runs[0].time.size() && f < runs[1].time.size(); ++f)
    history.add({runs[0].time[f], runs[0].variance[f], runs[1].variance[f],
                 runs[0].variance[f] / runs[0].variance.front(), runs[1].variance[f] / runs[1].variance.front()});
  const std::string csv = path(o, "mixing.csv");
  history.write(csv);
  Plot plot{"Mixing of two blocks (800 and 1000 kg/m^3)",
            "time (s)",
            "variance of the light fraction / its start",
            false,
            {{csv, 1, 4, "left alone"}, {csv, 1, 5, "stirred by a moving glass plate"}}};
  const bool drew = drawPlot(plot, path(o, "mixing.png"));
  std::vector<std::vector<std::string>> rows;
  for (std::size_t m = 0; m < 2; ++m) {
    const MixingHistory& h = runs[m];
    auto when = [&](double share) {
      const double t = timeToShare(h, share);
      return t < 0 ? std::string("not reached") : formatNumber(t, 3) + " s";
    };
    rows.push_back({"`" + files[m] + "`", formatNumber(h.variance.back() / h.variance.front(), 3), when(0.75),
                    when(0.5), formatNumber(h.msPerStep, 3)});
  }
  std::ostringstream md;
  md << "# mixing: two blocks left alone and stirred (Fig. 8)\n\n"
     << "The variance of the light phase's fraction over the particles, over its value at the start (1: unmixed "
        "blocks, 0: a uniform mixture), to "
     << formatNumber(runs[0].time.back(), 3) << " s:\n\n"
     << markdownTable({"scene", "variance at the end / start", "down to 3/4", "down to 1/2", "ms/step"}, rows) << "\n"
     << plotLink(drew, "mixing.png", "mixing") << "Run folders: `fast_mixing/`, `fast_mixing_stirred/`.\n";
  writeText(path(o, "report.md"), md.str());
}

}  // namespace mixsph
