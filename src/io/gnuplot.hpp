#pragma once
// Plots drawn by gnuplot (Debian's gnuplot-nox), called as a program: the data stay in CSV
// files and gnuplot draws the PNG. Used by `mixsph plot` and the experiments.

#include <cstddef>
#include <string>
#include <vector>

namespace mixsph {

// One line of a plot: the columns x and y of a CSV file whose first line is a header.
struct PlotLine {
  std::string csv;
  int xColumn = 1, yColumn = 2;  // 1-based, as gnuplot counts
  std::string title;             // shown as written (no gnuplot markup: a run's name may hold '_')
  int color = 0;                 // gnuplot line type whose colour is used, 1-based; 0: the next in order
  int dash = 0;                  // gnuplot dash type: 1 solid, 2 dashed, 3 short dashes, ...; 0: solid
  std::size_t firstRow = 0;      // data rows left out before this one (0-based, header not counted)
  int yPlusColumn = 0;           // > 0: the line draws column yColumn + column yPlusColumn (e.g. a total)
};
struct Plot {
  std::string title, xLabel, yLabel;  // gnuplot enhanced text: V_k, 10^{-3}
  bool logY = false;                  // log scale of |y|, zeros drawn at 1e-14
  std::vector<PlotLine> lines;
};
// Draws the plot into `png` with gnuplot; returns false (and says why on stderr) if gnuplot is
// not installed, so experiments still leave their data and report.
bool drawPlot(const Plot& plot, const std::string& png, int width = 960, int height = 600);

// True if gnuplot can be run.
bool gnuplotAvailable();

}  // namespace mixsph
