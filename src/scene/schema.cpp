#include "scene/schema.hpp"

#include <cmath>
#include <sstream>

namespace mixsph::schema {

std::string memberPath(const std::string& base, const std::string& key) {
  return base.empty() ? key : base + "." + key;
}

std::string elementPath(const std::string& base, std::size_t index) {
  return base + "[" + std::to_string(index) + "]";
}

std::string dump(const Json& j) {
  if (j.is_number_float()) {
    std::ostringstream s;
    s << j.get<double>();
    return s.str();
  }
  // Invalid UTF-8 in a string shown as U+FFFD: a message must not throw.
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

void requireType(const Json& j, Json::value_t type, const char* name, const std::string& path) {
  bool ok = j.type() == type;
  if (type == Json::value_t::number_float) ok = j.is_number();
  if (!ok) throw PathError(path, std::string("must be ") + name + ", got " + dump(j));
}

std::string rangeText(const NumberSpec& spec) {
  const bool lo = spec.min > -kInf, hi = spec.max < kInf;
  std::ostringstream s;
  if (lo && hi)
    s << (spec.minExclusive ? "(" : "[") << spec.min << ", " << spec.max << "]";
  else if (lo)
    s << (spec.minExclusive ? "> " : ">= ") << spec.min;
  else if (hi)
    s << "<= " << spec.max;
  return s.str();
}

double readNumber(const Json& j, const NumberSpec& spec, const std::string& path) {
  if (!j.is_number()) throw PathError(path, "must be a number, got " + dump(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw PathError(path, "must be finite");
  const bool belowMin = spec.minExclusive ? !(v > spec.min) : v < spec.min;
  if (belowMin || v > spec.max) throw PathError(path, "must be " + rangeText(spec) + ", got " + dump(j));
  return v;
}

Vec3d readVector3(const Json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) throw PathError(path, "must be an array of 3 numbers [x, y, z], got " + dump(j));
  Vec3d v;
  for (int d = 0; d < 3; ++d) v[d] = readNumber(j[d], {}, elementPath(path, d));
  return v;
}

std::string renderReference(const std::vector<SectionDoc>& sections, const std::string& preamble) {
  std::ostringstream out;
  out << preamble;
  for (const SectionDoc& s : sections) {
    out << "\n## `" << (s.path.empty() ? "(top level)" : s.path) << "`";
    if (!s.title.empty()) out << ": " << s.title;
    out << "\n\n";
    if (!s.description.empty()) out << s.description << "\n\n";
    out << "| field | type | unit | default | valid | meaning |\n|---|---|---|---|---|---|\n";
    for (const FieldDoc& f : s.fields) {
      auto cell = [](std::string v) {
        for (std::size_t p = v.find('|'); p != std::string::npos; p = v.find('|', p + 2)) v.replace(p, 1, "\\|");
        return v;
      };
      out << "| `" << f.path << "` | " << cell(f.type) << " | " << cell(f.unit) << " | " << cell(f.defaultValue)
          << " | " << cell(f.range) << " | " << cell(f.description) << " |\n";
    }
  }
  return out.str();
}

}  // namespace mixsph::schema
