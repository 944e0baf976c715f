#include "io/stats_reader.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace mixsph {

namespace {

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

double parseNumber(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' ? v : std::nan("");
}

}  // namespace

StatsTable StatsTable::read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "no such file (is the folder a mixsph run output?)");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

StatsTable StatsTable::parse(const std::string& text, const std::string& source) {
  StatsTable t;
  t.source_ = source;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw InputError(source, "empty file, expected a header line");
  // A file written on Windows or edited by hand may end its lines with CR.
  auto trimmed = [](std::string& s) {
    if (!s.empty() && s.back() == '\r') s.pop_back();
  };
  trimmed(line);
  t.names_ = splitFields(line);
  t.columns_.resize(t.names_.size());
  for (std::size_t row = 2; std::getline(in, line); ++row) {
    trimmed(line);
    if (line.empty()) continue;
    const std::vector<std::string> fields = splitFields(line);
    // A run killed while writing leaves its last row cut short; the rows before it stand.
    if (fields.size() != t.names_.size() && in.peek() == EOF) break;
    if (fields.size() != t.names_.size())
      throw InputError(source + ":" + std::to_string(row),
                       std::to_string(fields.size()) + " values, expected " + std::to_string(t.names_.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) t.columns_[c].push_back(parseNumber(fields[c]));
    ++t.rows_;
  }
  return t;
}

bool StatsTable::has(const std::string& name) const {
  for (const std::string& n : names_)
    if (n == name) return true;
  return false;
}

std::span<const double> StatsTable::column(const std::string& name) const {
  return columns_[index(name)];
}

std::size_t StatsTable::index(const std::string& name) const {
  for (std::size_t c = 0; c < names_.size(); ++c)
    if (names_[c] == name) return c;
  throw InputError(source_, "no column \"" + name + "\"");
}

std::size_t StatsTable::phaseCount() const {
  std::size_t k = 0;
  while (has("volume_rel_error_" + std::to_string(k))) ++k;
  return k;
}

}  // namespace mixsph
