// mixsph plot: PNG plots of the statistics (stats.csv, io/stats_writer.hpp) of one run or of
// several side by side, drawn by gnuplot: the per-phase relative volume error on a log scale
// (the paper's Fig. 11), the density error, the wall-clock time per step by stage and the
// kinetic, potential and total energy.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <set>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "io/gnuplot.hpp"
#include "io/stats_reader.hpp"
#include "scene/schema.hpp"

namespace fs = std::filesystem;

namespace mixsph {

namespace {

struct PlotArgs {
  std::vector<std::string> dirs;
  std::string out;
  std::string size = "960x600";
};

// A run folder as the plots need it: its table (validated), what to call it and its phases.
struct RunStats {
  std::string csv, folderName, sceneName;
  std::vector<std::string> phaseNames;  // from scene.json; "phase k" where it says nothing
  StatsTable table;
  std::string label;       // in the legend
  bool hasEnergy = false;  // stats.csv written before the energy columns has none
};

// The JSON of a file beside the statistics, or null: names are a nicety, not a requirement.
schema::Json optionalJson(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return nullptr;
  schema::Json j = schema::Json::parse(in, nullptr, /*allow_exceptions=*/false);
  return j.is_discarded() ? schema::Json() : j;
}

RunStats readRun(const std::string& dir) {
  RunStats run;
  run.csv = (fs::path(dir) / "stats.csv").string();
  run.table = StatsTable::read(run.csv);
  // Every column a plot draws, so that a malformed file fails here and not inside gnuplot.
  for (const char* name : {"time", "mean_density_error", "max_density_error", "ms_neighbors", "ms_density",
                           "ms_momentum", "ms_transport", "ms_step"})
    run.table.index(name);
  if (run.table.phaseCount() == 0) run.table.index("volume_rel_error_0");
  run.hasEnergy = run.table.has("kinetic_energy") && run.table.has("potential_energy");
  // Frame 0 has no steps (and no volume error) to draw: a plot needs a frame after it.
  if (run.table.rows() < 2)
    throw InputError(run.csv, std::to_string(run.table.rows()) + " frames; a plot needs at least two");

  const fs::path absolute = fs::absolute(dir).lexically_normal();
  run.folderName = (absolute.has_filename() ? absolute : absolute.parent_path()).filename().string();
  const schema::Json scene = optionalJson(fs::path(dir) / "scene.json");
  const schema::Json summary = optionalJson(fs::path(dir) / "summary.json");
  if (summary.is_object() && summary.value("scene", schema::Json()).is_string())
    run.sceneName = summary["scene"];
  else if (scene.is_object() && scene.value("name", schema::Json()).is_string())
    run.sceneName = scene["name"];
  for (std::size_t k = 0; k < run.table.phaseCount(); ++k) {
    const schema::Json name = scene.is_object() && scene.value("phases", schema::Json()).is_array() &&
                                      k < scene["phases"].size() && scene["phases"][k].is_object()
                                  ? scene["phases"][k].value("name", schema::Json())
                                  : schema::Json();
    run.phaseNames.push_back(name.is_string() ? name.get<std::string>() : "phase " + std::to_string(k));
  }
  return run;
}

// The shortest names that tell the runs apart: their folders (e.g. runs/lambda, runs/old),
// else their scenes, else the folders as given.
void nameRuns(std::vector<RunStats>& runs, const std::vector<std::string>& dirs) {
  auto distinct = [&](auto name) {
    std::set<std::string> seen;
    for (const RunStats& r : runs)
      if (name(r).empty() || !seen.insert(name(r)).second) return false;
    return true;
  };
  const bool byFolder = distinct([](const RunStats& r) { return r.folderName; });
  const bool byScene = distinct([](const RunStats& r) { return r.sceneName; });
  for (std::size_t r = 0; r < runs.size(); ++r)
    runs[r].label = byFolder ? runs[r].folderName : byScene ? runs[r].sceneName : dirs[r];
}

// "960x600" -> {960, 600}.
std::pair<int, int> parseSize(const std::string& text) {
  constexpr int kMinPixels = 64, kMaxPixels = 8192;
  std::smatch m;
  if (std::regex_match(text, m, std::regex(R"((\d{1,5})x(\d{1,5}))"))) {
    const int w = std::stoi(m[1]), h = std::stoi(m[2]);
    if (w >= kMinPixels && w <= kMaxPixels && h >= kMinPixels && h <= kMaxPixels) return {w, h};
  }
  throw InputError("--size " + text, "expected WIDTHxHEIGHT in pixels, each from 64 to 8192, e.g. 1280x800");
}

// A series of every run: with one run the series differ by colour; with several, each run has
// its colour and the series within it their dash type.
struct Series {
  std::string column, title;
  std::string plus;  // if given, the series is column + plus
};
void addSeries(Plot& plot, const std::vector<RunStats>& runs, const std::vector<std::vector<Series>>& perRun,
               std::size_t firstRow) {
  const bool several = runs.size() > 1;
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (std::size_t s = 0; s < perRun[r].size(); ++s) {
      const Series& series = perRun[r][s];
      plot.lines.push_back({.csv = runs[r].csv,
                            .xColumn = int(runs[r].table.index("time")) + 1,
                            .yColumn = int(runs[r].table.index(series.column)) + 1,
                            .title = several ? runs[r].label + ": " + series.title : series.title,
                            .color = int(several ? r : s) + 1,
                            .dash = several ? int(s) + 1 : 1,
                            .firstRow = firstRow,
                            .yPlusColumn = series.plus.empty() ? 0 : int(runs[r].table.index(series.plus)) + 1});
    }
}

int plotCommand(const PlotArgs& args) {
  // Every input is checked before anything is drawn or a folder made.
  const auto [width, height] = parseSize(args.size);
  std::vector<RunStats> runs;
  for (const std::string& dir : args.dirs) runs.push_back(readRun(dir));
  nameRuns(runs, args.dirs);
  if (runs.size() > 1 && args.out.empty())
    throw InputError("--out", "several runs are drawn into one set of plots: give the folder for them");
  if (!gnuplotAvailable()) {
    std::fprintf(stderr,
                 "mixsph: error: plots are drawn by gnuplot, which is not installed: "
                 "apt-get install gnuplot-nox\n");
    return 1;
  }
  const fs::path out = args.out.empty() ? fs::path(args.dirs[0]) / "plots" : fs::path(args.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create " + out.string() + ": " + ec.message());

  std::vector<std::vector<Series>> volume, density, stages, energy;
  for (const RunStats& run : runs) {
    auto& v = volume.emplace_back();
    for (std::size_t k = 0; k < run.phaseNames.size(); ++k)
      v.push_back({"volume_rel_error_" + std::to_string(k), run.phaseNames[k]});
    density.push_back({{"max_density_error", "max"}, {"mean_density_error", "mean"}});
    stages.push_back({{"ms_step", "step"},
                      {"ms_neighbors", "neighbours"},
                      {"ms_density", "density"},
                      {"ms_momentum", "momentum"},
                      {"ms_transport", "transport"}});
    if (run.hasEnergy)
      energy.push_back({{"kinetic_energy", "kinetic"},
                        {"potential_energy", "potential"},
                        {"kinetic_energy", "total", "potential_energy"}});
    else
      energy.emplace_back();
  }
  struct Figure {
    const char* file;
    Plot plot;
  };
  std::vector<Figure> figures{
      {"volume_error.png",
       {.title = "Relative volume error per phase",
        .xLabel = "time (s)",
        .yLabel = "|V_k - V_k^0| / V_k^0",
        .logY = true}},
      {"density_error.png",
       {.title = "Density error over the fluid particles", .xLabel = "time (s)", .yLabel = "ρ_i / ρ_{m,i} - 1"}},
      {"step_time.png", {.title = "Wall-clock time per step, by stage", .xLabel = "time (s)", .yLabel = "ms per step"}},
      {"energy.png",
       {.title = "Energy of the fluid (potential above the domain's lowest corner)",
        .xLabel = "time (s)",
        .yLabel = "J"}},
  };
  // Frame 0 has no volume error (it is the reference) and no steps to time.
  addSeries(figures[0].plot, runs, volume, 1);
  addSeries(figures[1].plot, runs, density, 0);
  addSeries(figures[2].plot, runs, stages, 1);
  addSeries(figures[3].plot, runs, energy, 0);

  for (const Figure& f : figures) {
    const std::string png = (out / f.file).string();
    // Only the energy plot can be empty: every run has the other plots' columns (readRun).
    if (f.plot.lines.empty()) {
      std::printf("%s not drawn: no run has the kinetic_energy and potential_energy columns\n", png.c_str());
      continue;
    }
    if (!drawPlot(f.plot, png, width, height)) return 1;
    std::string legend;
    for (const PlotLine& line : f.plot.lines) legend += (legend.empty() ? "" : ", ") + line.title;
    std::printf("%s (%s)\n", png.c_str(), legend.c_str());
  }
  return 0;
}

}  // namespace

Command addPlotCommand(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  auto* cmd = app.add_subcommand("plot", "Draw PNG plots of the statistics of runs (several: side by side)");
  cmd->add_option("dirs", args->dirs, "Run folders (each with its stats.csv)")->required();
  cmd->add_option("--out,-o", args->out, "Folder for the PNGs (default: DIR/plots; required for several runs)");
  cmd->add_option("--size", args->size, "Size of each PNG in pixels, WIDTHxHEIGHT")->capture_default_str();
  return {cmd, [args] { return plotCommand(*args); }};
}

}  // namespace mixsph
