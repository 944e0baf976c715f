// The experiments of docs/validation.md: each reruns one of the paper's comparisons or checks
// the model against an analytic result, and leaves CSV data, PNG plots and report.md.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>

#include "core/error.hpp"
#include "experiments/experiment.hpp"
#include "experiments/experiment_support.hpp"
#include "experiments/control.hpp"
#include "experiments/mixing.hpp"
#include "experiments/walls.hpp"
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

// ---- correction: the transport dam break with each correction mode (Fig. 10, 11), and a
// three-phase, diffusive one.

// One mode's run: the largest relative volume error of each phase, the smallest fraction
// before the clamp, the mean number of clamped particles per step, the stage times.
struct CorrectionRun {
  std::string mode;
  RunResult result;
  double minAlpha = 1, clampedPerStep = 0;
};

struct CorrectionRuns {
  std::vector<CorrectionRun> runs;
  bool drewVolume = false, drewAlpha = false;
};

// Runs `scene(mode)` for each mode into dir/mode, and plots the volume error and the smallest
// fraction of all of them (prefix + volume_error.png, prefix + min_alpha.png).
CorrectionRuns runCorrectionModes(const ExperimentOptions& o, const std::vector<std::string>& modes,
                                  const std::function<Scene(const std::string&)>& scene, const std::string& source,
                                  const std::string& dir, const std::string& prefix, const std::string& title) {
  CorrectionRuns out;
  std::vector<CorrectionRun>& runs = out.runs;
  for (const std::string& mode : modes) {
    const Scene sc = scene(mode);
    say(o, "correction: " + sc.name + " with `" + mode + "`");
    CorrectionRun run{mode, {}, 1, 0};
    std::uint64_t lastStep = 0;
    run.result = runInto(sc, source, path(o, dir + mode), o, [&](const MixtureSolver&, const FrameRecord& f) {
      for (double a : f.minAlpha) run.minAlpha = std::min(run.minAlpha, a);
      run.clampedPerStep += f.clampedParticles * double(f.step - lastStep);  // a frame's mean per step
      lastStep = f.step;
    });
    run.clampedPerStep /= double(std::max<std::uint64_t>(run.result.steps, 1));
    runs.push_back(run);
  }
  const std::size_t phases = runs[0].result.maxVolumeError.size();
  Plot volume{"Relative volume error per phase (" + title + ")", "time (s)", "|volume_k / volume_k(0) - 1|", true, {}};
  Plot alpha{"Smallest phase fraction before the clamp (" + title + ")", "time (s)", "min alpha_k", false, {}};
  for (const std::string& mode : modes) {
    const std::string csv = path(o, dir + mode + "/stats.csv");
    const StatsTable t = StatsTable::read(csv);
    for (std::size_t k = 0; k < phases; ++k) {
      volume.lines.push_back({csv, int(t.index("time")) + 1, int(t.index("volume_rel_error_" + std::to_string(k))) + 1,
                              mode + ", phase " + std::to_string(k)});
      alpha.lines.push_back({csv, int(t.index("time")) + 1, int(t.index("min_alpha_" + std::to_string(k))) + 1,
                             mode + ", phase " + std::to_string(k)});
    }
  }
  out.drewVolume = drawPlot(volume, path(o, prefix + "volume_error.png"));
  out.drewAlpha = drawPlot(alpha, path(o, prefix + "min_alpha.png"));
  return out;
}

// The runs as a table (one row a mode; `paper` the paper's figures, if any) and as CSV.
std::string correctionTable(const ExperimentOptions& o, const std::vector<CorrectionRun>& runs,
                            const std::vector<std::string>& paper, const std::string& csv) {
  const std::size_t phases = runs[0].result.maxVolumeError.size();
  Table summary;
  summary.columns = {"mode", "max_volume_error"};
  for (std::size_t k = 0; k < phases; ++k) summary.columns.push_back("volume_error_" + std::to_string(k));
  summary.columns.insert(summary.columns.end(), {"min_alpha", "clamped_per_step", "ms_transport", "ms_step"});
  std::vector<std::vector<std::string>> rows;
  for (std::size_t m = 0; m < runs.size(); ++m) {
    const CorrectionRun& run = runs[m];
    const RunResult& r = run.result;
    const double err = *std::max_element(r.maxVolumeError.begin(), r.maxVolumeError.end());
    std::vector<double> values{double(m), err};
    std::string perPhase;
    for (std::size_t k = 0; k < phases; ++k) {
      values.push_back(r.maxVolumeError[k]);
      perPhase += (k ? " / " : "") + formatNumber(r.maxVolumeError[k], 2);
    }
    values.insert(values.end(), {run.minAlpha, run.clampedPerStep, r.meanMs.transport, r.meanMs.step});
    summary.add(values);
    std::vector<std::string> row{"`" + run.mode + "`",
                                 perPhase,
                                 formatNumber(run.minAlpha, 3),
                                 formatNumber(run.clampedPerStep, 4),
                                 formatNumber(r.meanMs.transport, 3),
                                 formatNumber(r.meanMs.step, 3)};
    if (!paper.empty()) row.push_back(paper[m]);
    rows.push_back(row);
  }
  summary.write(path(o, csv));
  std::vector<std::string> header{
      "mode", "max volume error per phase", "min alpha", "clamped per step", "transport ms", "step ms"};
  if (!paper.empty()) header.push_back("paper (GTX 1080)");
  return markdownTable(header, rows);
}

void correctionExperiment(const ExperimentOptions& o) {
  const std::vector<std::string> modes{"lambda", "limiter", "old", "none"};
  const std::optional<double> end = o.endTime ? o.endTime : o.quick ? std::optional<double>(0.5) : std::nullopt;

  // The paper's scene: two phases, no diffusion.
  const std::string file = scenePath(o, "transport");
  double endTime = 0;
  auto twoPhases = [&](const std::string& mode) {
    std::vector<std::string> set{"model.transport.correction=" + mode, "output.formats=[]"};
    if (end) set.push_back("time.end=" + std::to_string(*end));
    const Scene scene = loadScene(file, set);
    endTime = scene.time.end;
    return scene;
  };
  const CorrectionRuns two = runCorrectionModes(o, modes, twoPhases, file, "", "", "transport dam break");

  // Three phases with diffusion (scenes/transport_three_phases.json): 20,000 steps (under a minute a mode), or 5,000 with --quick;
  // --end-time sets the paper's scene alone.
  const std::string threeFile = (std::filesystem::path(o.scenes) / "transport_three_phases.json").string();
  double endThree = 0;
  auto threePhases = [&](const std::string& mode) {
    std::vector<std::string> set{"model.transport.correction=" + mode, "output.formats=[]"};
    if (o.quick) set.push_back("time.end=0.5");
    const Scene scene = loadScene(threeFile, set);
    endThree = scene.time.end;
    return scene;
  };
  const CorrectionRuns three = runCorrectionModes(o, modes, threePhases, threeFile, "three_phases/",
                                                  "three_phases_", "three-phase dam break, C_d = 0.0005");

  const std::vector<std::string> paper{"~1e-4 (Fig. 11); transport 10.26, step 19.02", "", "~1e-2; step 13.10",
                                       "larger; step 13.03"};
  const auto byMode = [](const CorrectionRuns& r, const std::string& mode) -> const RunResult& {
    return std::find_if(r.runs.begin(), r.runs.end(), [&](const CorrectionRun& c) { return c.mode == mode; })->result;
  };
  std::ostringstream md;
  md << "# correction: volume error of the transport dam breaks\n\n"
     << resolvedThreadCount(o.policy) << " threads. Per mode: the largest relative volume error of each phase over "
     << "the run, the smallest fraction before the clamp, the mean number of particles clamped per step, and the "
     << "mean stage times per step (ms).\n\n"
     << "## Two phases (the paper's Fig. 10, 11)\n\n"
     << "Scene `" << file << "` to " << endTime << " s, " << two.runs[0].result.steps << " steps:\n\n"
     << correctionTable(o, two.runs, paper, "summary.csv") << "\nlambda / none transport time: "
     << formatNumber(byMode(two, "lambda").meanMs.transport / byMode(two, "none").meanMs.transport, 3)
     << " (paper: 10.26 / (13.03 - 19.02 + 10.26) = 2.4 from its step times); limiter / lambda: "
     << formatNumber(byMode(two, "limiter").meanMs.transport / byMode(two, "lambda").meanMs.transport, 3) << "\n\n"
     << plotLink(two.drewVolume, "volume_error.png", "volume error")
     << plotLink(two.drewAlpha, "min_alpha.png", "min alpha") << "## Three phases with diffusion\n\n"
     << "Densities 600, 1000 and 1400 kg/m^3, a third each, k_d = 1, C_d = 0.0005, " << three.runs[0].result.steps
     << " steps to " << endThree << " s (scene `" << threeFile << "`):\n\n"
     << correctionTable(o, three.runs, {}, "three_phases/summary.csv") << "\nlimiter / lambda transport time: "
     << formatNumber(byMode(three, "limiter").meanMs.transport / byMode(three, "lambda").meanMs.transport, 3) << "\n\n"
     << plotLink(three.drewVolume, "three_phases_volume_error.png", "volume error, three phases")
     << plotLink(three.drewAlpha, "three_phases_min_alpha.png", "min alpha, three phases")
     << "Run folders: `lambda/`, `limiter/`, `old/`, `none/` and the same under `three_phases/` (stats.csv, "
        "summary.json); `mixsph plot lambda limiter old none --out cmp` draws them side by side too.\n";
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

struct Table1Case {
  std::string label, scene;
  std::vector<std::string> set;
  const char* paper;
};

// One row per case: `measure` gives the bench row, whose `columns` go to `csv` and, with the
// paper's figure (and the run's status, if the rows have one), to report.md after `intro`.
void writeTable1(const ExperimentOptions& o, const std::vector<Table1Case>& cases,
                 const std::vector<std::string>& columns, const std::string& csv, const std::string& intro,
                 const std::function<schema::Json(const Scene&, const std::string&)>& measure) {
  Table table;
  table.columns = columns;
  std::vector<std::vector<std::string>> rows;
  bool withStatus = false;
  for (const Table1Case& c : cases) {
    const std::string file = scenePath(o, c.scene);
    say(o, "table1: " + c.label);
    const schema::Json r = measure(loadScene(file, c.set), file);
    std::vector<double> values;
    std::vector<std::string> cells{c.label};
    for (const std::string& col : table.columns) {
      values.push_back(r[col].get<double>());
      cells.push_back(formatNumber(values.back(), col == "N" || col == "steps" ? 7 : 3));
    }
    cells.push_back(c.paper);
    withStatus = r.contains("status");
    if (withStatus) cells.push_back(r["status"].get<std::string>());
    table.add(values);
    rows.push_back(cells);
  }
  table.write(path(o, csv));
  std::vector<std::string> header{"case"};
  header.insert(header.end(), table.columns.begin(), table.columns.end());
  header.push_back("paper ms/step (momentum, transport)");
  if (withStatus) header.push_back("status");
  writeText(path(o, "report.md"), intro + markdownTable(header, rows));
}

void table1Experiment(const ExperimentOptions& o) {
  const std::vector<Table1Case> cases{
      {"transport", "transport", {}, "19.02 (5.50, 10.26)"},
      {"transport, no fix", "transport", {"model.transport.correction=none"}, "13.03"},
      {"transport, old fix", "transport", {"model.transport.correction=old"}, "13.10"},
      {"unmixing", "unmixing", {}, "23.27 (6.01, 14.11)"},
      {"unmixing, old model", "unmixing", {"model.type=equilibrium"}, "19.71"},
      {"fast mixing", "fast_mixing", {}, "27.82 (6.71, 17.57)"},
      {"fast mixing, stirred", "fast_mixing_stirred", {}, ""}};
  const std::string threads = std::to_string(resolvedThreadCount(o.policy));
  if (o.full) {
    // The same cases run to their ends, means over every step.
    const WholeRunSettings settings{o.endTime, o.policy};
    writeTable1(o, cases,
                {"N", "steps", "simulated_s", "wall_s", "neighbors_ms", "density_ms", "momentum_ms", "transport_ms",
                 "ms_per_step", "sec_per_frame", "wall_s_per_simulated_s", "corrected_per_step",
                 "max_volume_rel_error"},
                "table1_full.csv",
                "# table1 --full: the paper's Table 1 over whole runs on this machine\n\nEach scene run to " +
                    (o.endTime ? formatNumber(*o.endTime, 3) + " s" : std::string("its end")) +
                    " without output, means over all its steps, " + threads +
                    " threads; the paper's figures are CUDA on a GTX 1080.\n\n",
                [&](const Scene& scene, const std::string& file) { return benchWholeRun(scene, file, settings); });
    return;
  }
  const BenchSettings settings{o.quick ? 10 : 50, o.quick ? 2 : 10, 0, o.policy};
  writeTable1(o, cases,
              {"N", "dt_ms", "neighbors_ms", "density_ms", "momentum_ms", "transport_ms", "ms_per_step",
               "sec_per_frame"},
              "table1.csv",
              "# table1: the paper's Table 1 on this machine\n\n`mixsph bench` medians over " +
                  std::to_string(settings.steps) + " steps after " + std::to_string(settings.warmup) +
                  " warm-up steps, " + threads + " threads; the paper's figures are CUDA on a GTX 1080.\n\n",
              [&](const Scene& scene, const std::string& file) { return benchScene(scene, file, settings); });
}

}  // namespace

const std::vector<Experiment>& experiments() {
  static const std::vector<Experiment> all{
      {"correction",
       "transport dam breaks (two phases; three with diffusion) with the lambda, limiter, old and no correction: "
       "volume error (Fig. 10, 11)",
       correctionExperiment},
      {"unmixing", "unmixing cube with the dynamic and the equilibrium model: separation over time (Fig. 9)",
       unmixingExperiment},
      {"terminal-drift", "three phases in a column at rest: drift against g (rho_k - rho_m) / (k_d rho_m)",
       terminalDriftExperiment},
      {"drag-relaxation", "a slip decaying by drag against the analytic rate, momentum kept", dragRelaxationExperiment},
      {"hydrostatic", "columns at rest: pressure against rho g (H - y), fractions unchanged", hydrostaticExperiment},
      {"walls", "a tank at rest, impacts at a wall, an edge and a corner, a dam break front: default and first walls",
       wallsExperiment},
      {"mixing", "two blocks of 800 and 1000 kg/m^3 left alone and stirred by a moving wall: variance of alpha over "
                 "time (Fig. 8)",
       mixingExperiment},
      {"control", "the control scenes: bunny transport, shape control (red within h of the sphere), pattern "
                  "(correlation with the image), filtration (red above, green below the filter) (Fig. 6, 7, 12, 1)",
       controlExperiment},
      {"table1", "mixsph bench over the shipped scenes, as the paper's Table 1 (--full: whole runs)",
       table1Experiment},
  };
  return all;
}

}  // namespace mixsph
