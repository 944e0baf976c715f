// The experiments of docs/validation.md: each reruns one of the paper's comparisons or checks
// the model against an analytic result, and leaves CSV data, PNG plots and report.md.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "experiments/experiment.hpp"
#include "experiments/validation.hpp"
#include "io/gnuplot.hpp"
#include "io/ply_writer.hpp"
#include "io/scene_bench.hpp"
#include "io/simulation.hpp"
#include "io/stats_reader.hpp"
#include "mixture/diagnostics.hpp"
#include "render/render_run.hpp"
#include "scene/scene_loader.hpp"

namespace mixsph {

namespace {

namespace fs = std::filesystem;

std::string path(const ExperimentOptions& o, const std::string& file) {
  return (fs::path(o.out) / file).string();
}

std::string scenePath(const ExperimentOptions& o, const std::string& name) {
  return (fs::path(o.scenes) / (name + (o.quick ? "_small.json" : ".json"))).string();
}

void say(const ExperimentOptions& o, const std::string& text) {
  if (o.verbose) std::fprintf(stderr, "mixsph experiment: %s\n", text.c_str());
}

// Markdown: a table from a header and rows of cells.
std::string markdownTable(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  std::ostringstream md;
  auto line = [&](const std::vector<std::string>& cells) {
    md << "|";
    for (const auto& c : cells) md << " " << c << " |";
    md << "\n";
  };
  line(header);
  md << "|";
  for (std::size_t c = 0; c < header.size(); ++c) md << "---|";
  md << "\n";
  for (const auto& r : rows) line(r);
  return md.str();
}

std::string plotLink(bool drawn, const std::string& png, const std::string& caption) {
  return drawn ? "![" + caption + "](" + png + ")\n\n" : "(" + png + " not drawn: gnuplot missing)\n\n";
}

// Runs a scene into `dir` (stats.csv, summary.json; frames only as the scene asks), calling
// onFrame with the solver after each frame's record. Throws BlowUpError if it blows up.
RunResult runInto(const Scene& scene, const std::string& source, const std::string& dir, const ExperimentOptions& o,
                  const std::function<void(const MixtureSolver&, const FrameRecord&)>& onFrame = {}) {
  Simulation sim(scene, source, o.policy);
  RunOutput output(dir, sim.scene());
  const RunResult r = sim.run({}, &output, nullptr, [&](const FrameRecord& f) {
    if (onFrame) onFrame(sim.solver(), f);
  });
  output.writeSummary(sim.summary(r));
  if (!r.completed) throw BlowUpError(source + ": " + r.failure);
  return r;
}

// ---- correction: the transport dam break with each correction mode (Fig. 10, 11).

void correctionExperiment(const ExperimentOptions& o) {
  const std::vector<std::string> modes{"lambda", "old", "none"};
  const std::string file = scenePath(o, "transport");
  std::vector<std::vector<std::string>> rows;
  std::vector<RunResult> results;
  std::vector<double> minAlpha;
  double endTime = 0;
  for (const std::string& mode : modes) {
    std::vector<std::string> set{"model.transport.correction=" + mode, "output.formats=[]"};
    if (o.endTime || o.quick) set.push_back("time.end=" + std::to_string(o.endTime.value_or(0.5)));
    const Scene scene = loadScene(file, set);
    endTime = scene.time.end;
    say(o, "correction: " + scene.name + " with `" + mode + "`");
    double lowest = 1;
    results.push_back(runInto(scene, file, path(o, mode), o, [&](const MixtureSolver&, const FrameRecord& f) {
      for (double a : f.minAlpha) lowest = std::min(lowest, a);
    }));
    minAlpha.push_back(lowest);
  }
  // One plot of |volume error| of every phase and mode; one of min alpha (before the clamp).
  const std::size_t phases = results[0].maxVolumeError.size();
  Plot volume{
      "Relative volume error per phase (transport dam break)", "time (s)", "|volume_k / volume_k(0) - 1|", true, {}};
  Plot alpha{"Smallest phase fraction before the clamp", "time (s)", "min alpha_k", false, {}};
  for (const std::string& mode : modes) {
    const std::string csv = path(o, mode + "/stats.csv");
    const StatsTable t = StatsTable::read(csv);
    for (std::size_t k = 0; k < phases; ++k) {
      volume.lines.push_back({csv, int(t.index("time")) + 1, int(t.index("volume_rel_error_" + std::to_string(k))) + 1,
                              mode + ", phase " + std::to_string(k)});
      alpha.lines.push_back({csv, int(t.index("time")) + 1, int(t.index("min_alpha_" + std::to_string(k))) + 1,
                             mode + ", phase " + std::to_string(k)});
    }
  }
  const bool drewVolume = drawPlot(volume, path(o, "volume_error.png"));
  const bool drewAlpha = drawPlot(alpha, path(o, "min_alpha.png"));

  Table summary;
  summary.columns = {"mode", "max_volume_error", "min_alpha", "ms_transport", "ms_step"};
  const char* paper[] = {"~1e-4 (Fig. 11); transport 10.26, step 19.02", "~1e-2; step 13.10", "larger; step 13.03"};
  for (std::size_t m = 0; m < modes.size(); ++m) {
    const RunResult& r = results[m];
    const double err = *std::max_element(r.maxVolumeError.begin(), r.maxVolumeError.end());
    summary.add({double(m), err, minAlpha[m], r.meanMs.transport, r.meanMs.step});
    rows.push_back({"`" + modes[m] + "`", formatNumber(err, 3), formatNumber(minAlpha[m], 3),
                    formatNumber(r.meanMs.transport, 3), formatNumber(r.meanMs.step, 3), paper[m]});
  }
  summary.write(path(o, "summary.csv"));
  std::ostringstream md;
  md << "# correction: volume error of the transport dam break\n\n"
     << "Scene `" << file << "` to " << endTime << " s, " << results[0].steps << " steps, "
     << resolvedThreadCount(o.policy) << " threads. Largest relative volume error of any phase over the run, the "
     << "smallest fraction before the clamp, and the mean stage times per step (ms):\n\n"
     << markdownTable({"mode", "max volume error", "min alpha", "transport ms", "step ms", "paper (GTX 1080)"}, rows)
     << "\nlambda / none transport time: " << formatNumber(results[0].meanMs.transport / results[2].meanMs.transport, 3)
     << " (paper: 10.26 / (13.03 - 19.02 + 10.26) = 2.4 from its step times)\n\n"
     << plotLink(drewVolume, "volume_error.png", "volume error") << plotLink(drewAlpha, "min_alpha.png", "min alpha")
     << "Run folders: `lambda/`, `old/`, `none/` (stats.csv, summary.json); `mixsph plot lambda old none --out cmp` "
        "draws them side by side too.\n";
  writeText(path(o, "report.md"), md.str());
}

// ---- unmixing: the dynamic model against the equilibrium one (Fig. 9).

void unmixingExperiment(const ExperimentOptions& o) {
  const std::string file = scenePath(o, "unmixing");
  const std::vector<std::string> models{"dynamic", "equilibrium"};
  Table history;
  history.columns = {"time", "light_above_dynamic", "gap_dynamic", "light_above_equilibrium", "gap_equilibrium"};
  std::vector<std::vector<Separation>> series(2);
  std::vector<double> times;
  std::vector<RunResult> results;
  std::uint64_t lastFrame[2] = {0, 0};
  for (std::size_t m = 0; m < 2; ++m) {
    std::vector<std::string> set{"model.type=" + models[m], "model.separation=0.05", "output.formats=[]"};
    if (o.endTime || o.quick) set.push_back("time.end=" + std::to_string(o.endTime.value_or(1.0)));
    const Scene scene = loadScene(file, set);
    say(o, "unmixing: " + scene.name + ", " + models[m] + " model");
    const std::string dir = path(o, models[m]);
    // Only the last frame is kept, for the picture.
    results.push_back(runInto(scene, file, dir, o, [&](const MixtureSolver& s, const FrameRecord& f) {
      series[m].push_back(measureSeparation(s));
      if (m == 0) times.push_back(f.time);
      if (f.time + 0.5 * f.dt >= scene.time.end) {
        writePly(s, (fs::path(dir) / "frames" / frameFileName(f.frame, "ply")).string());
        lastFrame[m] = f.frame;
      }
    }));
  }
  for (std::size_t f = 0; f < times.size() && f < series[1].size(); ++f)
    history.add({times[f], series[0][f].lightAboveHeavy, series[0][f].centroidGap, series[1][f].lightAboveHeavy,
                 series[1][f].centroidGap});
  const std::string csv = path(o, "separation.csv");
  history.write(csv);
  Plot plot{"Separation of the unmixing cube",
            "time (s)",
            "share of light volume above the heavy centroid",
            false,
            {{csv, 1, 2, "dynamic (k_d = 10)"}, {csv, 1, 4, "equilibrium (C_m = 0.05)"}}};
  const bool drew = drawPlot(plot, path(o, "separation.png"));
  Plot gap{"Vertical distance of the phases' centroids",
           "time (s)",
           "y_light - y_heavy (m)",
           false,
           {{csv, 1, 3, "dynamic"}, {csv, 1, 5, "equilibrium"}}};
  const bool drewGap = drawPlot(gap, path(o, "centroid_gap.png"));

  // The final states side by side, rendered from the last frames written.
  std::string pictures;
  try {
    RenderSettings settings;
    std::vector<Image> images;
    for (std::size_t m = 0; m < 2; ++m) images.push_back(renderRunFrame(path(o, models[m]), lastFrame[m], settings));
    writePng(sideBySide(images[0], images[1], {1, 1, 1}), path(o, "final_frames.png"));
    pictures = "Final frames, dynamic (left) and equilibrium (right):\n\n![final frames](final_frames.png)\n\n";
  } catch (const std::exception& e) {
    pictures = std::string("(final frames not rendered: ") + e.what() + ")\n\n";
  }

  const Separation d = series[0].back(), e = series[1].back();
  std::ostringstream md;
  md << "# unmixing: dynamic against equilibrium mixture model\n\n"
     << "Scene `" << file << "` to " << times.back() << " s; dynamic: k_d = 10, C_d = 0.001; equilibrium: "
     << "C_m = 0.05 (the paper's comparison, Fig. 9).\n\n"
     << markdownTable({"model", "light volume above heavy centroid", "centroid gap (m)", "ms/step"},
                      {{"dynamic", formatNumber(d.lightAboveHeavy, 3), formatNumber(d.centroidGap, 3),
                        formatNumber(results[0].meanMs.step, 3)},
                       {"equilibrium", formatNumber(e.lightAboveHeavy, 3), formatNumber(e.centroidGap, 3),
                        formatNumber(results[1].meanMs.step, 3)}})
     << "\nA fully mixed state has about half the light volume above the heavy centroid and no gap; complete "
        "separation puts all of it above.\n\n"
     << plotLink(drew, "separation.png", "separation") << plotLink(drewGap, "centroid_gap.png", "centroid gap")
     << pictures;
  writeText(path(o, "report.md"), md.str());
}

// ---- terminal-drift, drag-relaxation, hydrostatic: the analytic checks.

void terminalDriftExperiment(const ExperimentOptions& o) {
  std::vector<std::vector<std::string>> rows;
  Plot plot{"Mean drift in the middle of the column", "time after release (s)", "u_{mk}, vertical (m/s)", false, {}};
  for (DragIntegration integration : {DragIntegration::Explicit, DragIntegration::Implicit}) {
    const std::string name = integrationName(integration);
    say(o, "terminal drift, " + name + " drag");
    const TerminalDrift r = measureTerminalDrift(integration, o.quick, o.policy);
    const std::string csv = path(o, "drift_" + name + ".csv");
    r.history.write(csv);
    for (std::size_t k = 0; k < r.measured.size(); ++k) {
      plot.lines.push_back({csv, 1, int(k) + 2, name + ", rho = " + formatNumber(r.density[k])});
      rows.push_back({name, formatNumber(r.density[k]), formatNumber(r.expected[k], 4), formatNumber(r.measured[k], 4),
                      formatNumber(100 * (r.measured[k] / r.expected[k] - 1), 2) + " %"});
    }
    if (integration == DragIntegration::Implicit)
      rows.push_back({"", "", "k_d = " + formatNumber(r.kd),
                      "relaxation " + formatNumber(r.relaxationTime * 1e3, 3) + " ms",
                      "window " + formatNumber(r.window, 2) + " s"});
  }
  const bool drew = drawPlot(plot, path(o, "terminal_drift.png"));
  std::ostringstream md;
  md << "# terminal-drift: three phases in a column at rest\n\n"
     << "A well-mixed column (densities 500, 700, 1200, a third each) settles with the phases locked, then the drag "
        "k_d = 200 is switched on. After five relaxation times, the drift of each phase in the middle third of the "
        "column, averaged over a time window, against g (rho_k - rho_m) / (k_d rho_m):\n\n"
     << markdownTable({"drag", "rho_k", "analytic (m/s)", "measured (m/s)", "difference"}, rows) << "\n"
     << plotLink(drew, "terminal_drift.png", "drift over time")
     << "Explicit drag reaches the terminal drift reduced by about k_d dt rho_m / rho_k (its first-order error); "
        "implicit drag reaches it exactly.\n";
  writeText(path(o, "report.md"), md.str());
}

void dragRelaxationExperiment(const ExperimentOptions& o) {
  std::vector<std::vector<std::string>> rows;
  Plot slip{"Slip u_1 - u_2 of a free cube without gravity", "time (s)", "slip (m/s)", true, {}};
  for (DragIntegration integration : {DragIntegration::Explicit, DragIntegration::Implicit}) {
    const std::string name = integrationName(integration);
    say(o, "drag relaxation, " + name + " drag");
    const DragRelaxation r = measureDragRelaxation(integration, o.quick, o.policy);
    const std::string csv = path(o, "slip_" + name + ".csv");
    r.history.write(csv);
    slip.lines.push_back({csv, 1, 2, name + ", measured"});
    if (integration == DragIntegration::Explicit) slip.lines.push_back({csv, 1, 3, "exp(-rate t)"});
    rows.push_back({name, formatNumber(r.analyticRate, 5), formatNumber(r.fittedRate, 5), formatNumber(r.stepFactor, 8),
                    formatNumber(r.measuredStepFactor, 8), formatNumber(r.maxMomentumError, 2),
                    formatNumber(r.maxStepMomentumError, 2)});
  }
  const bool drew = drawPlot(slip, path(o, "slip.png"));
  std::ostringstream md;
  md << "# drag-relaxation: a slip decays at the analytic rate\n\n"
     << "A free cube (densities 500 and 1000, half each, k_d = 200, no gravity, no walls) starts with a slip of "
        "0.1 m/s and no momentum. Rate k_d rho_m (alpha_2/rho_1 + alpha_1/rho_2) against the rate fitted to the "
        "mean slip; per-step factor (explicit 1 - rate dt, implicit 1 / (1 + rate dt)) against the measured mean "
        "ratio of successive slips; change of sum_k alpha_k rho_k u_k relative to sum_k |alpha_k rho_k u_k|:\n\n"
     << markdownTable({"drag", "analytic rate (1/s)", "fitted rate", "step factor", "measured", "momentum, run",
                       "momentum, one step"},
                      rows)
     << "\nThe fitted rate of explicit drag is -ln(1 - rate dt) / dt, 1.1 % above the continuous rate at "
        "rate dt = 0.0225; implicit drag's is ln(1 + rate dt) / dt, 1.1 % below. The momentum change is the round-off "
        "of "
        "single-precision velocities.\n\n"
     << plotLink(drew, "slip.png", "slip over time");
  writeText(path(o, "report.md"), md.str());
}

void hydrostaticExperiment(const ExperimentOptions& o) {
  std::vector<std::vector<std::string>> rows;
  Plot plot{"Hydrostatic pressure", "height (m)", "pressure (Pa)", false, {}};
  for (bool two : {false, true}) {
    const std::string name = two ? "two_layers" : "one_layer";
    say(o, "hydrostatic column, " + name);
    const Hydrostatic r = measureHydrostatic(two, o.quick, o.policy);
    const std::string csv = path(o, name + ".csv");
    r.profile.write(csv);
    plot.lines.push_back({csv, 1, 2, name + ", measured"});
    plot.lines.push_back({csv, 1, 3, name + ", rho g (H - y)"});
    rows.push_back({two ? "heavy under light" : "one layer (1:1, equal densities)",
                    formatNumber(100 * r.maxRelativeError, 2) + " %", formatNumber(r.meanDensityError, 3),
                    formatNumber(r.maxAlphaChange, 2), formatNumber(r.maxSpeed, 3)});
  }
  const bool drew = drawPlot(plot, path(o, "pressure.png"));
  std::ostringstream md;
  md << "# hydrostatic: a column at rest\n\n"
     << "Columns 0.3 m high at rest, pressure averaged over layers one support radius thick and over the second half "
        "of the run, against the weight of the fluid above; below two support radii from the surface:\n\n"
     << markdownTable({"column", "max pressure error", "mean density error", "max fraction change", "max speed (m/s)"},
                      rows)
     << "\n"
     << plotLink(drew, "pressure.png", "pressure profile");
  writeText(path(o, "report.md"), md.str());
}

// ---- table1: the paper's Table 1 for the shipped scenes.

void table1Experiment(const ExperimentOptions& o) {
  struct Case {
    std::string label, scene;
    std::vector<std::string> set;
    const char* paper;
  };
  const std::vector<Case> cases{{"transport", "transport", {}, "19.02 (5.50, 10.26)"},
                                {"transport, no fix", "transport", {"model.transport.correction=none"}, "13.03"},
                                {"transport, old fix", "transport", {"model.transport.correction=old"}, "13.10"},
                                {"unmixing", "unmixing", {}, "23.27 (6.01, 14.11)"},
                                {"unmixing, old model", "unmixing", {"model.type=equilibrium"}, "19.71"}};
  const BenchSettings settings{o.quick ? 10 : 50, o.quick ? 2 : 10, 0, o.policy};
  Table table;
  table.columns = {"N",           "dt_ms",        "neighbors_ms", "density_ms",
                   "momentum_ms", "transport_ms", "ms_per_step",  "sec_per_frame"};
  std::vector<std::vector<std::string>> rows;
  for (const Case& c : cases) {
    const std::string file = scenePath(o, c.scene);
    say(o, "table1: " + c.label);
    const schema::Json r = benchScene(loadScene(file, c.set), file, settings);
    std::vector<double> values;
    std::vector<std::string> cells{c.label};
    for (const std::string& col : table.columns) {
      values.push_back(r[col].get<double>());
      cells.push_back(formatNumber(values.back(), col == "N" ? 6 : 3));
    }
    cells.push_back(c.paper);
    table.add(values);
    rows.push_back(cells);
  }
  table.write(path(o, "table1.csv"));
  std::vector<std::string> header{"case"};
  header.insert(header.end(), table.columns.begin(), table.columns.end());
  header.push_back("paper ms/step (momentum, transport)");
  std::ostringstream md;
  md << "# table1: the paper's Table 1 on this machine\n\n"
     << "`mixsph bench` medians over " << settings.steps << " steps after " << settings.warmup << " warm-up steps, "
     << resolvedThreadCount(o.policy) << " threads; the paper's figures are CUDA on a GTX 1080.\n\n"
     << markdownTable(header, rows);
  writeText(path(o, "report.md"), md.str());
}

}  // namespace

const std::vector<Experiment>& experiments() {
  static const std::vector<Experiment> all{
      {"correction", "transport dam break with the lambda, old and no correction: volume error (Fig. 10, 11)",
       correctionExperiment},
      {"unmixing", "unmixing cube with the dynamic and the equilibrium model: separation over time (Fig. 9)",
       unmixingExperiment},
      {"terminal-drift", "three phases in a column at rest: drift against g (rho_k - rho_m) / (k_d rho_m)",
       terminalDriftExperiment},
      {"drag-relaxation", "a slip decaying by drag against the analytic rate, momentum kept", dragRelaxationExperiment},
      {"hydrostatic", "columns at rest: pressure against rho g (H - y), fractions unchanged", hydrostaticExperiment},
      {"table1", "mixsph bench over the shipped scenes, as the paper's Table 1", table1Experiment},
  };
  return all;
}

}  // namespace mixsph
