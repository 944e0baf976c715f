#pragma once
// What the experiments share: scenes from JSON text, tables written as CSV, and the text of
// their reports.

#include <functional>
#include <string>
#include <vector>

#include "io/gnuplot.hpp"
#include "io/simulation.hpp"
#include "mixture/mixture_solver.hpp"
#include "scene/scene.hpp"
#include "scene/schema.hpp"

namespace mixsph {

// A scene from JSON text with overrides ("path=value"), validated.
Scene experimentScene(const std::string& json, const std::vector<std::string>& overrides, const std::string& name);

// A table of numbers with named columns, written as CSV.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  void add(std::vector<double> row) { rows.push_back(std::move(row)); }
  void write(const std::string& path) const;
};

// Measures over particles: mean over those selected of f(i).
template <class Select, class F>
double meanOver(Index n, Select&& select, F&& f) {
  double sum = 0;
  Index count = 0;
  for (Index i = 0; i < n; ++i)
    if (select(i)) {
      sum += f(i);
      ++count;
    }
  return count ? sum / count : 0.0;
}

// Writes text to a file (atomically), creating its folder.
void writeText(const std::string& path, const std::string& text);

std::string formatNumber(double v, int digits = 4);

struct ExperimentOptions;

// A file of the experiment's output folder.
std::string path(const ExperimentOptions& o, const std::string& file);

// A shipped scene of o.scenes by name: name.json, or name_small.json with o.quick.
std::string scenePath(const ExperimentOptions& o, const std::string& name);

// Runs a scene into `dir` (stats.csv, summary.json; frames only as the scene asks), calling
// onFrame with the solver after each frame's record. Throws BlowUpError if it blows up.
RunResult runInto(const Scene& scene, const std::string& source, const std::string& dir, const ExperimentOptions& o,
                  const std::function<void(const MixtureSolver&, const FrameRecord&)>& onFrame = {});

// A progress line on stderr (unless o.verbose is false).
void say(const ExperimentOptions& o, const std::string& text);

// Markdown: a table from a header and rows of cells.
std::string markdownTable(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);

// Markdown: an image link to a plot, or a note that it was not drawn.
std::string plotLink(bool drawn, const std::string& png, const std::string& caption);

}  // namespace mixsph
