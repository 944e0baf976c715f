#include "experiments/experiment_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "experiments/experiment.hpp"
#include "io/atomic_file.hpp"
#include "io/run_output.hpp"
#include "scene/scene_loader.hpp"

namespace mixsph {

Scene experimentScene(const std::string& json, const std::vector<std::string>& overrides, const std::string& name) {
  schema::Json doc = schema::Json::parse(json);
  for (const std::string& o : overrides) applyOverride(doc, o);
  return readScene(doc, name);
}

std::string scenePath(const ExperimentOptions& o, const std::string& name) {
  return (std::filesystem::path(o.scenes) / (name + (o.quick ? "_small.json" : ".json"))).string();
}

RunResult runInto(const Scene& scene, const std::string& source, const std::string& dir, const ExperimentOptions& o,
                  const std::function<void(const MixtureSolver&, const FrameRecord&)>& onFrame) {
  Simulation sim(scene, source, o.policy);
  RunOutput output(dir, sim.scene());
  const RunResult r = sim.run({}, &output, nullptr, [&](const FrameRecord& f) {
    if (onFrame) onFrame(sim.solver(), f);
  });
  output.writeSummary(sim.summary(r));
  if (!r.completed) throw BlowUpError(source + ": " + r.failure);
  return r;
}

void Table::write(const std::string& path) const {
  std::ostringstream out;
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << "\n" << std::setprecision(10);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << row[c];
    out << "\n";
  }
  writeText(path, out.str());
}

void writeText(const std::string& path, const std::string& text) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  writeFileAtomically(path, text);
}

std::string formatNumber(double v, int digits) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

std::string path(const ExperimentOptions& o, const std::string& file) {
  return (std::filesystem::path(o.out) / file).string();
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

}  // namespace mixsph
