#include "experiments/experiment_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "io/atomic_file.hpp"
#include "scene/scene_loader.hpp"

namespace mixsph {

Scene experimentScene(const std::string& json, const std::vector<std::string>& overrides, const std::string& name) {
  schema::Json doc = schema::Json::parse(json);
  for (const std::string& o : overrides) applyOverride(doc, o);
  return readScene(doc, name);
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

}  // namespace mixsph
