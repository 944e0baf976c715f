#pragma once
// A declarative description of JSON objects bound to plain structs. Every parameter is
// described once (key, unit, default, range, meaning); from that description come the
// validation of a scene (each message names its JSON path), the resolved configuration
// written beside every run, and the scene reference page (docs/scene-reference.md).
//
// Defaults are the struct's own member initialisers: a missing optional key keeps them.

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/vec3.hpp"

namespace mixsph::schema {

using Json = nlohmann::ordered_json;

// "model" + "drag" -> "model.drag"; "phases" + 1 -> "phases[1]".
std::string memberPath(const std::string& base, const std::string& key);
std::string elementPath(const std::string& base, std::size_t index);

// A scene error at a JSON path; InputError's `where` is filled in by the loader (file name).
class PathError : public std::runtime_error {
 public:
  PathError(std::string path, const std::string& what) : std::runtime_error(what), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// One row of the reference page.
struct FieldDoc {
  std::string path, type, unit, defaultValue, range, description;
};
// A section of the reference page: an object (or one alternative of a tagged list).
struct SectionDoc {
  std::string path, title, description;
  std::vector<FieldDoc> fields;
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct NumberSpec {
  std::string unit;
  std::string doc;
  double min = -kInf, max = kInf;
  bool minExclusive = false;  // min < value instead of min <= value
  bool required = false;
};
struct IntSpec {
  std::string doc;
  int min = std::numeric_limits<int>::min(), max = std::numeric_limits<int>::max();
  bool required = false;
};
struct TextSpec {
  std::string doc;
  bool required = false;
};
struct ListSpec {
  std::string unit;
  std::string doc;
  std::size_t minItems = 0, maxItems = std::numeric_limits<std::size_t>::max();
  double min = -kInf, max = kInf;  // for lists of numbers, each item
  bool required = false;
};

// Checks shared by the member readers.
void requireType(const Json& j, Json::value_t type, const char* name, const std::string& path);
double readNumber(const Json& j, const NumberSpec& spec, const std::string& path);
Vec3d readVector3(const Json& j, const std::string& path);
std::string rangeText(const NumberSpec& spec);
std::string dump(const Json& j);

template <class T>
class Object {
 public:
  explicit Object(std::string title = {}, std::string description = {})
      : title_(std::move(title)), description_(std::move(description)) {}

  Object& number(std::string key, double T::*m, NumberSpec spec) {
    return add(
        std::move(key), "number", spec.unit, rangeText(spec), spec.doc, spec.required,
        [m, spec](const Json& j, T& t, const std::string& p) { t.*m = readNumber(j, spec, p); },
        [m](const T& t) { return Json(t.*m); });
  }
  // A number that may be left out (or set to null): then the member stays empty.
  Object& number(std::string key, std::optional<double> T::*m, NumberSpec spec) {
    return add(
        std::move(key), "number or null", spec.unit, rangeText(spec), spec.doc, false,
        [m, spec](const Json& j, T& t, const std::string& p) {
          if (j.is_null())
            t.*m = std::nullopt;
          else
            t.*m = readNumber(j, spec, p);
        },
        [m](const T& t) { return (t.*m) ? Json(*(t.*m)) : Json(nullptr); });
  }
  Object& integer(std::string key, int T::*m, IntSpec spec) {
    std::string range = "[" + std::to_string(spec.min) + ", " + std::to_string(spec.max) + "]";
    if (spec.max == std::numeric_limits<int>::max()) range = ">= " + std::to_string(spec.min);
    return add(
        std::move(key), "integer", "", range, spec.doc, spec.required,
        [m, spec](const Json& j, T& t, const std::string& p) {
          // (Integral doubles checked without a cast: 1e308 does not fit an int64_t.)
          if (!j.is_number_integer() && !(j.is_number_float() && std::trunc(double(j)) == double(j)))
            throw PathError(p, "must be an integer, got " + dump(j));
          const double v = j.get<double>();
          if (v < spec.min || v > spec.max)
            throw PathError(
                p, "must be in [" + std::to_string(spec.min) + ", " + std::to_string(spec.max) + "], got " + dump(j));
          t.*m = int(v);
        },
        [m](const T& t) { return Json(t.*m); });
  }
  Object& boolean(std::string key, bool T::*m, TextSpec spec) {
    return add(
        std::move(key), "boolean", "", "", spec.doc, spec.required,
        [m](const Json& j, T& t, const std::string& p) {
          requireType(j, Json::value_t::boolean, "true or false", p);
          t.*m = j.get<bool>();
        },
        [m](const T& t) { return Json(t.*m); });
  }
  Object& text(std::string key, std::string T::*m, TextSpec spec) {
    return add(
        std::move(key), "string", "", "", spec.doc, spec.required,
        [m](const Json& j, T& t, const std::string& p) {
          requireType(j, Json::value_t::string, "a string", p);
          t.*m = j.get<std::string>();
        },
        [m](const T& t) { return Json(t.*m); });
  }
  // A method or mode chosen by name; an unknown name is answered with the valid ones.
  template <class E>
  Object& choice(std::string key, E T::*m, std::vector<std::pair<std::string, E>> options, TextSpec spec) {
    std::string names;
    for (const auto& o : options) names += (names.empty() ? "" : " | ") + ("`" + o.first + "`");
    return add(
        std::move(key), "string", "", names, spec.doc, spec.required,
        [m, options, names](const Json& j, T& t, const std::string& p) {
          requireType(j, Json::value_t::string, "a string", p);
          for (const auto& o : options)
            if (o.first == j.get<std::string>()) {
              t.*m = o.second;
              return;
            }
          throw PathError(p, "unknown value " + dump(j) + "; valid: " + names);
        },
        [m, options](const T& t) {
          for (const auto& o : options)
            if (o.second == t.*m) return Json(o.first);
          return Json(nullptr);
        });
  }
  Object& vector3(std::string key, Vec3d T::*m, NumberSpec spec) {
    return add(
        std::move(key), "[x, y, z]", spec.unit, "", spec.doc, spec.required,
        [m](const Json& j, T& t, const std::string& p) { t.*m = readVector3(j, p); },
        [m](const T& t) {
          return Json::array({(t.*m).x, (t.*m).y, (t.*m).z});
        });
  }
  Object& numbers(std::string key, std::vector<double> T::*m, ListSpec spec) {
    std::string range = itemsText(spec);
    if (spec.min > -kInf || spec.max < kInf)
      range += (range.empty() ? "" : ", ") + std::string("each ") + rangeText({.min = spec.min, .max = spec.max});
    return add(
        std::move(key), "array of numbers", spec.unit, range, spec.doc, spec.required,
        [m, spec](const Json& j, T& t, const std::string& p) {
          requireType(j, Json::value_t::array, "an array", p);
          checkCount(j, spec, p);
          std::vector<double> v;
          for (std::size_t i = 0; i < j.size(); ++i)
            v.push_back(readNumber(j[i], {.min = spec.min, .max = spec.max}, elementPath(p, i)));
          t.*m = std::move(v);
        },
        [m](const T& t) { return Json(t.*m); });
  }
  Object& strings(std::string key, std::vector<std::string> T::*m, ListSpec spec) {
    return add(
        std::move(key), "array of strings", "", itemsText(spec), spec.doc, spec.required,
        [m, spec](const Json& j, T& t, const std::string& p) {
          requireType(j, Json::value_t::array, "an array", p);
          checkCount(j, spec, p);
          std::vector<std::string> v;
          for (std::size_t i = 0; i < j.size(); ++i) {
            requireType(j[i], Json::value_t::string, "a string", elementPath(p, i));
            v.push_back(j[i].template get<std::string>());
          }
          t.*m = std::move(v);
        },
        [m](const T& t) { return Json(t.*m); });
  }
  template <class S>
  Object& object(std::string key, S T::*m, const Object<S>& sub, TextSpec spec) {
    const std::string k = key;
    add(
        std::move(key), "object", "", "", spec.doc, spec.required,
        [m, sub](const Json& j, T& t, const std::string& p) { sub.read(j, t.*m, p); },
        [m, sub](const T& t) { return sub.write(t.*m); });
    members_.back().document = [sub, k](std::vector<SectionDoc>& out, const std::string& base) {
      sub.document(out, memberPath(base, k));
    };
    return *this;
  }
  template <class S>
  Object& list(std::string key, std::vector<S> T::*m, const Object<S>& element, ListSpec spec) {
    const std::string k = key;
    add(
        std::move(key), "array of objects", "", itemsText(spec), spec.doc, spec.required,
        [m, element, spec](const Json& j, T& t, const std::string& p) {
          requireType(j, Json::value_t::array, "an array", p);
          checkCount(j, spec, p);
          std::vector<S> v(j.size());
          for (std::size_t i = 0; i < j.size(); ++i) element.read(j[i], v[i], elementPath(p, i));
          t.*m = std::move(v);
        },
        [m, element](const T& t) {
          Json a = Json::array();
          for (const S& s : t.*m) a.push_back(element.write(s));
          return a;
        });
    members_.back().document = [element, k](std::vector<SectionDoc>& out, const std::string& base) {
      element.document(out, memberPath(base, k) + "[]");
    };
    return *this;
  }
  // A list whose items pick their shape by a "type" member: each type has its own schema,
  // and the struct records the type's name in `typeMember`.
  template <class S>
  Object& taggedList(std::string key, std::vector<S> T::*m, std::string S::*typeMember,
                     std::vector<std::pair<std::string, Object<S>>> types, ListSpec spec) {
    std::string names;
    for (const auto& a : types) names += (names.empty() ? "" : " | ") + ("`" + a.first + "`");
    const std::string k = key;
    add(
        std::move(key), "array of objects with `type`", "", itemsText(spec), spec.doc + " Types: " + names + ".",
        spec.required,
        [m, typeMember, types, spec, names](const Json& j, T& t, const std::string& p) {
          requireType(j, Json::value_t::array, "an array", p);
          checkCount(j, spec, p);
          std::vector<S> v(j.size());
          for (std::size_t i = 0; i < j.size(); ++i) {
            const std::string ip = elementPath(p, i);
            requireType(j[i], Json::value_t::object, "an object", ip);
            if (!j[i].contains("type")) throw PathError(memberPath(ip, "type"), "missing; valid: " + names);
            const Json& type = j[i]["type"];
            requireType(type, Json::value_t::string, "a string", memberPath(ip, "type"));
            const Object<S>* schema = nullptr;
            for (const auto& a : types)
              if (a.first == type.get<std::string>()) schema = &a.second;
            if (!schema) throw PathError(memberPath(ip, "type"), "unknown type " + dump(type) + "; valid: " + names);
            Json rest = j[i];
            rest.erase("type");
            v[i].*typeMember = type.get<std::string>();
            schema->read(rest, v[i], ip);
          }
          t.*m = std::move(v);
        },
        [m, typeMember, types](const T& t) {
          Json a = Json::array();
          for (const S& s : t.*m)
            for (const auto& alt : types)
              if (alt.first == s.*typeMember) {
                Json o = Json::object();
                o["type"] = alt.first;
                const Json fields = alt.second.write(s);
                for (const auto& [kk, vv] : fields.items()) o[kk] = vv;
                a.push_back(o);
              }
          return a;
        });
    members_.back().document = [types, k](std::vector<SectionDoc>& out, const std::string& base) {
      for (const auto& alt : types) alt.second.document(out, memberPath(base, k) + "[] (type `" + alt.first + "`)");
    };
    return *this;
  }

  // Reads j into t: unknown keys, missing required keys, wrong types and values out of
  // range are PathErrors at the offending path.
  void read(const Json& j, T& t, const std::string& path) const {
    requireType(j, Json::value_t::object, "an object", path.empty() ? "(top level)" : path);
    for (const auto& [key, value] : j.items()) {
      const Member* mem = find(key);
      if (!mem) throw PathError(memberPath(path, key), "unknown field; valid here: " + keyList());
      mem->read(value, t, memberPath(path, key));
    }
    for (const Member& mem : members_)
      if (mem.required && !j.contains(mem.key)) throw PathError(memberPath(path, mem.key), "missing required field");
  }

  Json write(const T& t) const {
    Json o = Json::object();
    for (const Member& mem : members_) {
      Json v = mem.write(t);
      if (!v.is_null()) o[mem.key] = std::move(v);
    }
    return o;
  }

  void document(std::vector<SectionDoc>& out, const std::string& path) const {
    SectionDoc section{path, title_, description_, {}};
    const T defaults{};
    std::vector<std::function<void()>> nested;
    for (const Member& mem : members_) {
      std::string def = mem.required ? "required" : dump(mem.write(defaults));
      if (def == "null") def = "unset";
      if (mem.document && !mem.required) def = "see below";
      section.fields.push_back({mem.key, mem.type, mem.unit, def, mem.range, mem.doc});
    }
    out.push_back(std::move(section));
    for (const Member& mem : members_)
      if (mem.document) mem.document(out, path);
  }

 private:
  struct Member {
    std::string key, type, unit, range, doc;
    bool required = false;
    std::function<void(const Json&, T&, const std::string&)> read;
    std::function<Json(const T&)> write;
    std::function<void(std::vector<SectionDoc>&, const std::string&)> document;
  };

  template <class R, class W>
  Object& add(std::string key, std::string type, std::string unit, std::string range, std::string doc, bool required,
              R read, W write) {
    members_.push_back({std::move(key),
                        std::move(type),
                        std::move(unit),
                        std::move(range),
                        std::move(doc),
                        required,
                        std::move(read),
                        std::move(write),
                        {}});
    return *this;
  }
  const Member* find(const std::string& key) const {
    for (const Member& m : members_)
      if (m.key == key) return &m;
    return nullptr;
  }
  std::string keyList() const {
    std::string s;
    for (const Member& m : members_) s += (s.empty() ? "" : ", ") + m.key;
    return s;
  }
  static std::string itemsText(const ListSpec& spec) {
    if (spec.minItems == 0 && spec.maxItems == std::numeric_limits<std::size_t>::max()) return "";
    if (spec.minItems == spec.maxItems) return std::to_string(spec.minItems) + " items";
    if (spec.maxItems == std::numeric_limits<std::size_t>::max())
      return ">= " + std::to_string(spec.minItems) + " items";
    return std::to_string(spec.minItems) + " to " + std::to_string(spec.maxItems) + " items";
  }
  static void checkCount(const Json& j, const ListSpec& spec, const std::string& p) {
    if (j.size() < spec.minItems || j.size() > spec.maxItems)
      throw PathError(p, "must have " + itemsText(spec) + ", got " + std::to_string(j.size()));
  }

  std::string title_, description_;
  std::vector<Member> members_;
};

// Renders the sections as the Markdown reference page.
std::string renderReference(const std::vector<SectionDoc>& sections, const std::string& preamble);

}  // namespace mixsph::schema
