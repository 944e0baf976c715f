#include "io/gnuplot.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "io/atomic_file.hpp"

namespace mixsph {

bool gnuplotAvailable() {
  return std::system("command -v gnuplot > /dev/null 2>&1") == 0;
}

namespace {

// `text` as a gnuplot single-quoted string, in which only a quote needs escaping (doubled).
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace

bool drawPlot(const Plot& plot, const std::string& png, int width, int height) {
  if (!gnuplotAvailable()) {
    std::fprintf(stderr, "mixsph: gnuplot is not installed, %s not drawn (apt-get install gnuplot-nox)\n", png.c_str());
    return false;
  }
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << width << "," << height << " enhanced font 'Sans,11'\n"
     << "set output " << quoted(png) << "\n"
     << "set datafile separator ','\n"
     << "set key outside right top\nset grid\n"
     // The x axis ends where the data end, not at gnuplot's next round tick.
     << "set autoscale xfix\n"
     << "set title " << quoted(plot.title) << "\nset xlabel " << quoted(plot.xLabel) << "\nset ylabel "
     << quoted(plot.yLabel) << "\n";
  if (plot.logY) gp << "set logscale y\nset format y '10^{%L}'\n";
  gp << "plot ";
  for (std::size_t l = 0; l < plot.lines.size(); ++l) {
    const PlotLine& line = plot.lines[l];
    // y as a gnuplot expression: a column, or the sum of two.
    std::ostringstream y;
    if (line.yPlusColumn > 0)
      y << "($" << line.yColumn << " + $" << line.yPlusColumn << ")";
    else
      y << "$" << line.yColumn;
    gp << (l ? ", " : "") << quoted(line.csv) << " using " << line.xColumn << ":";
    if (plot.logY)
      gp << "(abs(" << y.str() << ") > 1e-14 ? abs(" << y.str() << ") : 1e-14)";
    else if (line.yPlusColumn > 0)
      gp << y.str();
    else
      gp << line.yColumn;
    // `every ::1` skips the header line, which gnuplot counts as an (invalid) point.
    gp << " every ::" << line.firstRow + 1 << " with lines lw 2";
    if (line.color > 0) gp << " lc " << line.color;
    if (line.dash > 0) gp << " dt " << line.dash;
    gp << " title " << quoted(line.title) << " noenhanced";
  }
  gp << "\n";
  const std::string script = png + ".gp";
  writeFileAtomically(script, gp.str());
  const int status = std::system(("gnuplot '" + script + "' 2> '" + png + ".log'").c_str());
  std::filesystem::remove(script);
  if (status != 0) {
    std::fprintf(stderr, "mixsph: gnuplot failed on %s (see %s.log)\n", png.c_str(), png.c_str());
    return false;
  }
  std::filesystem::remove(png + ".log");
  return true;
}

}  // namespace mixsph
