#include "scene/scene_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "scene/scene_schema.hpp"

namespace mixsph {

using schema::Json;
using schema::PathError;

namespace {

// Splits "a.b[2].c" or "a.b.2.c" into {"a", "b", "2", "c"}.
std::vector<std::string> splitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : path) {
    if (c == '.' || c == '[' || c == ']') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

bool isIndex(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string lineAndColumn(const std::string& text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < std::min(byte, text.size()); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

void check(bool ok, const std::string& path, const std::string& what) {
  if (!ok) throw PathError(path, what);
}

// Arrays and objects nested deeper than this are refused before they are parsed or copied: a
// scene needs 8 levels, and nlohmann::json copies and prints values recursively (ordered_json
// copies an object's members whenever the object grows, even while parsing), so a value a few
// hundred thousand levels deep would overflow the stack.
constexpr std::size_t kMaxNesting = 64;
const std::string kTooDeep = "arrays and objects nested deeper than " + std::to_string(kMaxNesting) + " levels";

// The byte at which JSON text opens its array or object of level kMaxNesting + 1 (brackets in
// strings not counted), or npos.
std::size_t nestedTooDeep(const std::string& text) {
  std::size_t depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxNesting) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::string::npos;
}

// The same for a document (without recursion): a PathError at the value too deep.
void checkNesting(const Json& doc) {
  std::vector<std::pair<const Json*, std::string>> stack{{&doc, ""}};
  std::vector<std::size_t> depths{0};
  while (!stack.empty()) {
    const auto [j, path] = stack.back();
    const std::size_t depth = depths.back();
    stack.pop_back();
    depths.pop_back();
    if (!j->is_structured()) continue;
    if (depth == kMaxNesting) throw PathError(path.empty() ? "(top level)" : path, kTooDeep);
    if (j->is_object()) {
      for (auto it = j->begin(); it != j->end(); ++it) {
        stack.emplace_back(&it.value(), schema::memberPath(path, it.key()));
        depths.push_back(depth + 1);
      }
    } else {
      for (std::size_t i = 0; i < j->size(); ++i) {
        stack.emplace_back(&(*j)[i], schema::elementPath(path, i));
        depths.push_back(depth + 1);
      }
    }
  }
}

bool inside(const Vec3d& lo, const Vec3d& hi, const Box& domain, double tol) {
  for (int d = 0; d < 3; ++d)
    if (lo[d] < domain.lo[d] - tol || hi[d] > domain.hi[d] + tol) return false;
  return true;
}

std::string boxText(const Vec3d& lo, const Vec3d& hi) {
  std::ostringstream s;
  s << "[" << lo.x << ", " << lo.y << ", " << lo.z << "] to [" << hi.x << ", " << hi.y << ", " << hi.z << "]";
  return s.str();
}

std::string timeOrder(double t, double before) {
  return "out of time order: " + schema::dump(Json(t)) + " s is not after the " + schema::dump(Json(before)) +
         " s of the one before";
}

void checkMotion(const MotionSpec& m, const std::string& p) {
  if (m.type == MotionType::Keyframes) {
    check(!m.keyframes.empty(), p + ".keyframes", "a keyframed motion needs at least one keyframe");
    for (std::size_t k = 0; k < m.keyframes.size(); ++k) {
      const std::string kp = schema::elementPath(p + ".keyframes", k);
      check(k == 0 || m.keyframes[k].time > m.keyframes[k - 1].time, kp + ".time",
            "keyframes " + timeOrder(m.keyframes[k].time, k > 0 ? m.keyframes[k - 1].time : 0));
      check(m.keyframes[k].rotate.degrees == 0 || dot(m.keyframes[k].rotate.axis, m.keyframes[k].rotate.axis) > 0,
            kp + ".rotate.axis", "must not be zero");
    }
  }
  if (m.type == MotionType::Periodic) {
    check(m.angularSpeed == 0 || dot(m.axis, m.axis) > 0, p + ".axis", "must not be zero");
    check(m.angularSpeed != 0 || (m.frequency > 0 && dot(m.amplitude, m.amplitude) > 0), p,
          "a periodic motion needs an `amplitude` and a `frequency`, or an `angular_speed`");
  }
}

// The controls (SPEC section 5): phase names, windows, and what each type needs.
void validateControls(Scene& s) {
  const Index K = Index(s.phases.size());
  std::string names;
  for (const Phase& ph : s.phases) names += (names.empty() ? "" : ", ") + ph.name;
  for (std::size_t c = 0; c < s.controls.size(); ++c) {
    ControlSpec& ctl = s.controls[c];
    const std::string p = schema::elementPath("controls", c);
    const auto phase = std::find_if(s.phases.begin(), s.phases.end(), [&](const Phase& ph) { return ph.name == ctl.phase; });
    check(phase != s.phases.end(), p + ".phase", "unknown phase \"" + ctl.phase + "\"; valid: " + names);
    ctl.phaseIndex = Index(phase - s.phases.begin());
    check(!ctl.end || *ctl.end > ctl.start, p + ".end", "must be after `start` (" + schema::dump(Json(ctl.start)) + " s)");
    check(!ctl.end || ctl.ramp + ctl.release.value_or(ctl.ramp) <= *ctl.end - ctl.start,
          p + (ctl.release ? ".release" : ".ramp"), "the fades in and out (ramp + release) must fit between `start` and `end`");
    for (std::size_t r = 0; r < ctl.region.size(); ++r) {
      const ControlShapeSpec& shape = ctl.region[r];
      if (shape.type != "box") continue;  // shapes: as they are built
      for (int d = 0; d < 3; ++d)
        check(shape.min[d] < shape.max[d], schema::elementPath(p + ".region", r),
              "the region has no volume: min must be below max on every axis");
    }
    if (ctl.type == "prescribed_velocity") {
      check(K == 2, p + ".type",
            "prescribed_velocity needs exactly two phases (u_1 and u_2 of SPEC section 5); the scene has " +
                std::to_string(K));
      for (std::size_t k = 1; k < ctl.keyframes.size(); ++k)
        check(ctl.keyframes[k].time > ctl.keyframes[k - 1].time, schema::elementPath(p + ".keyframes", k) + ".time",
              "keyframes " + timeOrder(ctl.keyframes[k].time, ctl.keyframes[k - 1].time));
      continue;
    }
    check(s.solver.model == MixtureModel::Dynamic, p,
          "forces on one phase need the dynamic model (model.type \"dynamic\"): the equilibrium model has no "
          "phase velocities to act on");
    checkMotion(ctl.motion, p + ".motion");
    if (ctl.type == "control_particles") {
      for (std::size_t t = 0; t < ctl.targets.size(); ++t) {
        const ControlShapeSpec& shape = ctl.targets[t];
        const std::string tp = schema::elementPath(p + ".targets", t);
        check(t == 0 || shape.time > ctl.targets[t - 1].time, tp + ".time",
              "targets " + timeOrder(shape.time, t > 0 ? ctl.targets[t - 1].time : 0));
        if (shape.type == "box")
          for (int d = 0; d < 3; ++d) check(shape.min[d] < shape.max[d], tp, "min must be below max on every axis");
      }
    }
    if (ctl.type == "pattern") {
      check(dot(ctl.uAxis, ctl.uAxis) > 0, p + ".u_axis", "must not be zero");
      const Vec3d u = ctl.uAxis / norm(ctl.uAxis);
      const Vec3d v = ctl.vAxis - u * dot(ctl.vAxis, u);
      check(dot(v, v) > 1e-12 * std::max(1.0, dot(ctl.vAxis, ctl.vAxis)), p + ".v_axis",
            "must not be zero or parallel to `u_axis`");
    }
  }
}

// What no single field can check: relations between values.
void validateRelations(Scene& s) {
  const Index K = Index(s.phases.size());
  std::set<std::string> names;
  for (std::size_t k = 0; k < K; ++k) {
    const std::string p = schema::elementPath("phases", k);
    check(!s.phases[k].name.empty(), p + ".name", "must not be empty");
    check(names.insert(s.phases[k].name).second, p + ".name", "duplicate phase name \"" + s.phases[k].name + "\"");
    for (int d = 0; d < 3; ++d)
      check(s.phases[k].color[d] >= 0 && s.phases[k].color[d] <= 1, p + ".color", "components must be in [0, 1]");
  }
  for (int d = 0; d < 3; ++d) check(s.domain.lo[d] < s.domain.hi[d], "domain", "min must be below max on every axis");
  const double tol = 1e-9;
  for (std::size_t b = 0; b < s.fluid.size(); ++b) {
    const FluidBlockSpec& f = s.fluid[b];
    const std::string p = schema::elementPath("fluid", b);
    const bool split = !f.fractionsBelow.empty() || !f.fractionsAbove.empty();
    check(split != !f.fractions.empty(), p,
          split ? "give `fractions` or `fractions_below` and `fractions_above`, not both"
                : "missing `fractions` (or `fractions_below` and `fractions_above`)");
    auto checkFractions = [&](const std::vector<double>& a, const std::string& key) {
      check(a.size() == K, p + "." + key,
            "must have one value per phase (" + std::to_string(K) + "), got " + std::to_string(a.size()));
      double sum = 0;
      for (double v : a) sum += v;
      check(std::abs(sum - 1.0) <= 1e-6, p + "." + key, "must sum to 1, got " + schema::dump(Json(sum)));
    };
    if (split) {
      checkFractions(f.fractionsBelow, "fractions_below");
      checkFractions(f.fractionsAbove, "fractions_above");
      check(dot(f.plane.normal, f.plane.normal) > 0, p + ".plane.normal", "must not be zero");
    } else {
      checkFractions(f.fractions, "fractions");
    }
    if (f.type != "box") continue;  // shapes: checked as they are built (scene_builder.cpp)
    for (int d = 0; d < 3; ++d) check(f.min[d] < f.max[d], p, "min must be below max on every axis");
    check(inside(f.min, f.max, s.domain, tol), p,
          "the region " + boxText(f.min, f.max) + " lies outside the domain " + boxText(s.domain.lo, s.domain.hi));
    for (std::size_t o = 0; o < b; ++o) {
      const FluidBlockSpec& g = s.fluid[o];
      if (g.type != "box") continue;
      bool overlap = true;
      for (int d = 0; d < 3; ++d) overlap = overlap && f.min[d] < g.max[d] - tol && g.min[d] < f.max[d] - tol;
      check(!overlap, p, "overlaps " + schema::elementPath("fluid", o));
    }
  }
  check(!s.fluid.empty() || !s.emitters.empty(), "fluid", "the scene has no fluid: give `fluid` regions or `emitters`");
  for (std::size_t e = 0; e < s.emitters.size(); ++e) {
    const EmitterSpec& em = s.emitters[e];
    const std::string p = schema::elementPath("emitters", e);
    check(dot(em.direction, em.direction) > 0, p + ".direction", "must not be zero");
    if (em.shape == EmitterShape::Disc) {
      check(em.radius > 0, p + ".radius", "a disc emitter needs a radius above 0");
    } else {
      check(em.width > 0, p + ".width", "a rectangle emitter needs a width above 0");
      check(em.height > 0, p + ".height", "a rectangle emitter needs a height above 0");
    }
    check(em.fractions.size() == K, p + ".fractions",
          "must have one value per phase (" + std::to_string(K) + "), got " + std::to_string(em.fractions.size()));
    double sum = 0;
    for (double v : em.fractions) sum += v;
    check(std::abs(sum - 1.0) <= 1e-6, p + ".fractions", "must sum to 1, got " + schema::dump(Json(sum)));
    check(!em.end || *em.end > em.start, p + ".end", "must be after `start`");
    check(inside(em.center, em.center, s.domain, tol), p + ".center", "lies outside the domain");
  }
  for (std::size_t k = 0; k < s.sinks.size(); ++k)
    for (int d = 0; d < 3; ++d)
      check(s.sinks[k].min[d] < s.sinks[k].max[d], schema::elementPath("sinks", k), "min must be below max on every axis");
  const std::set<std::string> faces{"-x", "+x", "-y", "+y", "-z", "+z"};
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const WallSpec& wall = s.walls[w];
    const std::string p = schema::elementPath("walls", w);
    checkMotion(wall.motion, p + ".motion");
    if (!wall.isBox()) continue;  // shapes: as they are built
    for (int d = 0; d < 3; ++d) check(wall.min[d] < wall.max[d], p, "min must be below max on every axis");
    for (std::size_t f = 0; f < wall.open.size(); ++f)
      check(faces.count(wall.open[f]) == 1, schema::elementPath(p + ".open", f),
            "unknown face \"" + wall.open[f] + "\"; valid: -x, +x, -y, +y, -z, +z");
    check(
        inside(wall.min, wall.max, s.domain, tol), p,
        "the region " + boxText(wall.min, wall.max) + " lies outside the domain " + boxText(s.domain.lo, s.domain.hi));
  }
  validateControls(s);
  for (std::size_t f = 0; f < s.output.formats.size(); ++f) {
    const std::string& format = s.output.formats[f];
    check(format == "ply" || format == "vtu", schema::elementPath("output.formats", f),
          "unknown format \"" + format + "\"; valid: ply, vtu");
    check(std::find(s.output.formats.begin(), s.output.formats.begin() + f, format) == s.output.formats.begin() + f,
          schema::elementPath("output.formats", f), "\"" + format + "\" is listed twice");
  }

  // Time step.
  check(!(s.time.step && s.time.cfl), "time", "give either `step` or `cfl`, not both");
  SolverParams& sp = s.solver;
  sp.domain = s.domain;
  const double h = sp.supportRadius();
  if (sp.pressure == PressureSolver::Dfsph) {
    // An incompressible fluid has no speed of sound: the step is the largest one, which the
    // solver divides as the velocities need (model.incompressible.cfl).
    check(!s.time.cfl, "time.cfl",
          "sets WCSPH's acoustic step; with model.pressure \"dfsph\" give time.step, the largest step (the "
          "velocities divide it, model.incompressible.cfl)");
    sp.timeStep = s.time.step.value_or(kDefaultIncompressibleStep);
  } else {
    sp.timeStep = s.time.step ? *s.time.step : s.time.cfl.value_or(kDefaultCfl) * h / sp.speedOfSound;
  }
  check(s.time.end >= sp.timeStep, "time.end", "must be at least one time step");
  // (The step count is an integer: totalSteps().)
  check(s.time.end / sp.timeStep <= 1e12, "time.end",
        "must be at most 1e12 time steps, got " + schema::dump(Json(s.time.end / sp.timeStep)) + " of " +
            schema::dump(Json(sp.timeStep)) + " s");

  // The grid of the neighbour search must stay of a sensible size.
  double cells = 1;
  for (int d = 0; d < 3; ++d) cells *= (s.domain.hi[d] - s.domain.lo[d]) / h + 3;
  // (The grid costs 5 bytes a cell, swept every step.)
  check(cells < 1e8, "domain",
        "too large for the particle spacing: " + schema::dump(Json(cells)) +
            " neighbour-grid cells of the support radius, at most 1e8");
}

}  // namespace

void applyOverride(Json& doc, const std::string& assignment) {
  // Strings of a scene are UTF-8 (the JSON parser checks a file's); others could not be written.
  try {
    (void)Json(assignment).dump();
  } catch (const Json::type_error&) {
    throw InputError("--set " + schema::dump(Json(assignment)), "not valid UTF-8");
  }
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment, "expected path=value, e.g. model.drag.coefficient=1");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  if (nestedTooDeep(text) != std::string::npos) throw InputError("--set " + path, "the value has " + kTooDeep);
  Json value = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) value = text;
  const auto parts = splitPath(path);
  if (parts.empty()) throw InputError("--set " + assignment, "empty path");
  Json* node = &doc;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    if (node->is_array()) {
      if (!isIndex(part)) throw InputError("--set " + assignment, "\"" + part + "\" is not an index of an array");
      // (An index of more than 18 digits is past the end of any array.)
      const std::size_t idx = part.size() > 18 ? std::numeric_limits<std::size_t>::max() : std::stoul(part);
      if (idx > node->size())
        throw InputError("--set " + assignment, "index " + part + " is past the end (" + std::to_string(node->size()) +
                                                    " items; " + std::to_string(node->size()) + " appends one)");
      if (idx == node->size()) node->push_back(nullptr);
      node = &(*node)[idx];
    } else {
      if (node->is_null()) *node = Json::object();
      if (!node->is_object())
        throw InputError("--set " + assignment, "\"" + part + "\" is inside a value, not an object");
      node = &(*node)[part];
    }
    if (last) *node = std::move(value);
  }
}

Scene readScene(const Json& doc, const std::string& where) {
  Scene scene;
  try {
    checkNesting(doc);
    sceneSchema().read(doc, scene, "");
    validateRelations(scene);
  } catch (const PathError& e) {
    throw InputError(where + ": " + e.path(), e.what());
  }
  return scene;
}

Scene loadScene(const std::string& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "cannot open the scene file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseScene(buffer.str(), file, std::filesystem::absolute(std::filesystem::path(file)).parent_path().string(),
                    overrides);
}

Scene parseScene(const std::string& text, const std::string& where, const std::string& base,
                 const std::vector<std::string>& overrides) {
  if (const std::size_t at = nestedTooDeep(text); at != std::string::npos)
    throw InputError(where, kTooDeep + " at " + lineAndColumn(text, at));
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const Json::parse_error& e) {
    std::string what = e.what();
    const auto colon = what.find("syntax error");
    throw InputError(where, "not valid JSON at " + lineAndColumn(text, e.byte == 0 ? 0 : e.byte - 1) + ": " +
                                (colon == std::string::npos ? what : what.substr(colon)));
  } catch (const Json::out_of_range& e) {  // a number beyond the doubles ("1e999")
    const std::string what = e.what();
    throw InputError(where, "not valid JSON: " + what.substr(what.find(']') + 2));
  }
  for (const std::string& o : overrides) applyOverride(doc, o);
  Scene scene = readScene(doc, where);
  // Mesh and image files are named relative to `base` (the scene file's folder); the resolved
  // scene names them by absolute path, so that a run's scene.json loads (and --resume finds
  // them) from anywhere.
  const std::filesystem::path folder = std::filesystem::absolute(std::filesystem::path(base));
  auto resolve = [&](ShapeSpec& shape) {
    if (!shape.file.empty() && std::filesystem::path(shape.file).is_relative())
      shape.file = (folder / shape.file).lexically_normal().string();
  };
  for (FluidBlockSpec& f : scene.fluid) resolve(f);
  for (WallSpec& w : scene.walls) resolve(w);
  for (ControlSpec& c : scene.controls) {
    for (ControlShapeSpec& shape : c.region) resolve(shape);
    for (ControlShapeSpec& shape : c.targets) resolve(shape);
    if (!c.image.empty() && std::filesystem::path(c.image).is_relative())
      c.image = (folder / c.image).lexically_normal().string();
  }
  return scene;
}

Json resolvedScene(const Scene& scene) {
  return sceneSchema().write(scene);
}

Json derivedValues(const Scene& scene) {
  return {{"time_step", scene.solver.timeStep},
          {"support_radius", scene.solver.supportRadius()},
          {"stiffness", scene.solver.resolvedStiffness()},
          {"steps_per_frame", stepsPerFrame(scene)},
          {"total_steps", totalSteps(scene)}};
}

std::uint64_t stepsPerFrame(const Scene& scene) {
  const double n = 1.0 / (scene.time.frameRate * scene.solver.timeStep);
  return std::max<std::uint64_t>(1, std::uint64_t(std::llround(std::min(n, 1e18))));
}

std::uint64_t totalSteps(const Scene& scene) {
  const double n = scene.time.end / scene.solver.timeStep;
  const double r = std::round(n);
  return std::uint64_t(std::abs(n - r) < 1e-9 * std::max(1.0, n) ? r : std::ceil(n));
}

}  // namespace mixsph
