// The scene loader under fuzzing: thousands of deterministically mutated copies of every shipped
// scene (scenes/*.json), JSON-aware (keys deleted, values replaced by other types and extreme
// numbers, entries duplicated, values swapped, random --set assignments) and byte by byte
// (flips, insertions, deletions, truncation), go through applyOverride, readScene and
// loadScene. Each must end in a loaded scene or an InputError: no other exception, no crash, no
// hang. A scene that loads must survive the round trip: its resolved scene, written as text and
// read again, resolves to the same JSON. Below, the regression tests of what the fuzzing found.
//
// MIXSPH_FUZZ_ITERATIONS sets the number of inputs (default below), MIXSPH_FUZZ_SEED the seed,
// MIXSPH_FUZZ_ONLY=i runs input i alone and prints it, MIXSPH_FUZZ_BUDGET_S the seconds one
// input may take (default 2). docs/fuzzing.md describes it.

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <typeinfo>
#include <vector>

#include "core/error.hpp"
#include "scene/scene_loader.hpp"
#include "test_support.hpp"

using namespace mixsph;
using schema::Json;

namespace {

constexpr std::uint64_t kDefaultIterations = 100000;
constexpr std::uint64_t kDefaultSeed = 0x6d69787370682d66;  // "mixsph-f"

std::uint64_t envNumber(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  return std::strtoull(v, nullptr, 0);
}

std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct ShippedScene {
  std::string name, text;
  Json doc;
};

std::vector<ShippedScene> shippedScenes() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(test::sourceDir() + "/scenes"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<ShippedScene> out;
  for (const auto& f : files) {
    ShippedScene s{f.filename().string(), readFile(f), {}};
    s.doc = Json::parse(s.text);
    out.push_back(std::move(s));
  }
  return out;
}

// Text of a value for the log of an input, cut short.
std::string brief(std::string s, std::size_t max = 80) {
  if (s.size() > max) s = s.substr(0, max) + "...(" + std::to_string(s.size()) + " bytes)";
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) >= 127) c = '?';
  return s;
}
std::string brief(const Json& j) {
  if (j.is_string()) return "\"" + brief(j.get<std::string>()) + "\"";
  if (j.is_array() && j.size() > 8) return "[" + std::to_string(j.size()) + " items]";
  return brief(j.dump(-1, ' ', false, Json::error_handler_t::replace));
}

// "[[[...[0]...]]]", `depth` arrays deep.
std::string nestedText(std::size_t depth) {
  return std::string(depth, '[') + "0" + std::string(depth, ']');
}

// What one input is made of, and the mutations that made it.
class Mutator {
 public:
  Mutator(std::uint64_t seed, const std::vector<ShippedScene>& scenes, const std::vector<std::string>& vocabulary)
      : rng_(seed), scenes_(scenes), vocabulary_(vocabulary) {}

  std::mt19937_64& rng() { return rng_; }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }
  std::string log;  // what was done, for the report of a failing input

  // A key as a JSON pointer spells it ("~" is "~0", "/" is "~1").
  static std::string escaped(const std::string& key) {
    std::string out;
    for (char c : key) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    return out;
  }

  // A node of a document: where it is (JSON pointer) and how to reach it from its parent.
  struct Node {
    Json* self;
    Json* parent;  // null for the root
    std::string key;
    std::size_t index;
    std::string pointer;
  };
  // Every node, to a depth of 24 (iteratively: the documents may be nested deeper).
  static std::vector<Node> nodes(Json& doc) {
    std::vector<Node> out;
    std::vector<std::pair<Node, int>> stack{{{&doc, nullptr, "", 0, ""}, 0}};
    while (!stack.empty()) {
      auto [n, depth] = stack.back();
      stack.pop_back();
      out.push_back(n);
      if (depth >= 24) continue;
      if (n.self->is_object()) {
        for (auto it = n.self->begin(); it != n.self->end(); ++it)
          stack.push_back({{&it.value(), n.self, it.key(), 0, n.pointer + "/" + escaped(it.key())}, depth + 1});
      } else if (n.self->is_array()) {
        for (std::size_t i = 0; i < n.self->size(); ++i)
          stack.push_back({{&(*n.self)[i], n.self, "", i, n.pointer + "/" + std::to_string(i)}, depth + 1});
      }
    }
    return out;
  }

  std::string vocabularyWord() { return vocabulary_[below(vocabulary_.size())]; }

  double extremeNumber() {
    static const double values[] = {0.0,
                                    -0.0,
                                    -1.0,
                                    1.0,
                                    2.0,
                                    0.5,
                                    1e308,
                                    -1e308,
                                    1e-308,
                                    -1e-308,
                                    5e-324,
                                    std::numeric_limits<double>::max(),
                                    std::numeric_limits<double>::lowest(),
                                    1e19,
                                    9.3e18,
                                    -9.3e18,
                                    2147483648.0,
                                    1e-7,
                                    1e9,
                                    123456789.125};
    return values[below(std::size(values))];
  }

  // A value of any type: extreme numbers, huge integers, strings that look like numbers, empty
  // and long containers, words of the shipped scenes, a copy of some node of some scene.
  Json randomValue(const Json* current) {
    switch (below(16)) {
      case 0:
      case 1:
        return extremeNumber();
      case 2: {
        static const std::int64_t ints[] = {0,
                                            -1,
                                            1,
                                            4,
                                            5,
                                            16,
                                            17,
                                            100,
                                            101,
                                            2147483647,
                                            -2147483648LL,
                                            2147483648LL,
                                            -2147483649LL,
                                            std::numeric_limits<std::int64_t>::max(),
                                            std::numeric_limits<std::int64_t>::min()};
        if (chance(0.2)) return std::numeric_limits<std::uint64_t>::max();
        return ints[below(std::size(ints))];
      }
      case 3: {
        static const char* strings[] = {"NaN",      "nan", "Infinity", "-inf", "1e309", "",
                                        "abc",      "0",   "-1",       "true", "null",  "\xc3\xa9\xe2\x9c\x93",
                                        "a\u0001b", "[]",  "{}"};
        return strings[below(std::size(strings))];
      }
      case 4:
        return std::string(1 + below(chance(0.1) ? 200000 : 2000), 'x');
      case 5:
        return chance(0.5) ? Json::array() : Json::object();
      case 6: {
        static const char* arrays[] = {"[0,0,0]",
                                       "[1e308,-1e308,1e-308]",
                                       "[1,2]",
                                       "[0,0,0,0]",
                                       "[\"a\",\"b\"]",
                                       "[null,null,null]",
                                       "[[0],[0],[0]]",
                                       "[1,0,0]",
                                       "[-1,-1,-1]",
                                       "[0.5,0.5]",
                                       "[1]",
                                       "[0.25,0.25,0.25,0.25]",
                                       "[true,false,true]"};
        return Json::parse(arrays[below(std::size(arrays))]);
      }
      case 7:
        return Json::array_t(below(chance(0.1) ? 20000 : 40), Json(below(3) * 0.5));
      case 8:
        return Json::parse(nestedText(1 + below(chance(0.3) ? 60 : 8)));
      case 9:
        return true;
      case 10:
        return nullptr;
      case 11:
      case 12:
        return vocabularyWord();
      case 13: {  // an object of the shape of some list entry
        Json o = Json::object();
        o["type"] = vocabularyWord();
        if (chance(0.5)) o[vocabularyWord()] = extremeNumber();
        return o;
      }
      case 14:
        if (current && current->is_number()) {  // the number nudged
          const double x = current->get<double>();
          switch (below(6)) {
            case 0:
              return -x;
            case 1:
              return x * 1e6;
            case 2:
              return x * 1e-6;
            case 3:
              return std::nextafter(x, 1e300);
            case 4:
              return x + 1;
            default:
              return 0;
          }
        }
        [[fallthrough]];
      default: {  // a copy of a node of a shipped scene
        Json& other = const_cast<Json&>(scenes_[below(scenes_.size())].doc);
        const auto all = nodes(other);
        return *all[below(all.size())].self;
      }
    }
  }

  // One JSON-aware mutation of `doc`.
  void mutateJson(Json& doc) {
    auto all = nodes(doc);
    Node& n = all[below(all.size())];
    switch (below(9)) {
      case 0:  // delete
        if (!n.parent) break;
        log += "delete " + n.pointer + "; ";
        if (n.parent->is_object())
          n.parent->erase(n.key);
        else
          n.parent->erase(n.index);
        return;
      case 1:
      case 2:
      case 3: {  // replace by another value (often of another type)
        Json v = randomValue(n.self);
        log += "set " + n.pointer + " = " + brief(v) + "; ";
        *n.self = std::move(v);
        return;
      }
      case 4: {  // duplicate array entries
        std::vector<Node*> arrays;
        for (Node& a : all)
          if (a.self->is_array() && !a.self->empty()) arrays.push_back(&a);
        if (arrays.empty()) break;
        Node& a = *arrays[below(arrays.size())];
        const std::size_t from = below(a.self->size()), copies = chance(0.1) ? 1 + below(40) : 1;
        log += "duplicate " + a.pointer + "/" + std::to_string(from) + " x" + std::to_string(copies) + "; ";
        const Json entry = (*a.self)[from];
        for (std::size_t c = 0; c < copies; ++c) a.self->insert(a.self->begin() + below(a.self->size() + 1), entry);
        return;
      }
      case 5: {  // swap the values of two keys
        Node& m = all[below(all.size())];
        auto within = [](const std::string& outer, const std::string& inner) {
          return inner.compare(0, outer.size(), outer) == 0 &&
                 (inner.size() == outer.size() || inner[outer.size()] == '/');
        };
        if (within(n.pointer, m.pointer) || within(m.pointer, n.pointer)) break;
        log += "swap " + n.pointer + " <-> " + m.pointer + "; ";
        std::swap(*n.self, *m.self);
        return;
      }
      case 6: {  // a new key in an object: unknown, or a valid one out of place
        std::vector<Node*> objects;
        for (Node& a : all)
          if (a.self->is_object()) objects.push_back(&a);
        if (objects.empty()) break;
        Node& o = *objects[below(objects.size())];
        const std::string key = chance(0.8) ? vocabularyWord() : std::string("unknown_key");
        Json v = randomValue(nullptr);
        log += "add " + o.pointer + "/" + key + " = " + brief(v) + "; ";
        (*o.self)[key] = std::move(v);
        return;
      }
      case 7: {  // the value at the same place in another scene
        const ShippedScene& other = scenes_[below(scenes_.size())];
        const Json::json_pointer ptr(n.pointer);
        if (!other.doc.contains(ptr)) break;
        log += "take " + n.pointer + " from " + other.name + "; ";
        *n.self = other.doc.at(ptr);
        return;
      }
      default: {  // a string replaced by another word of the scenes (types, names, methods)
        std::vector<Node*> strings;
        for (Node& a : all)
          if (a.self->is_string()) strings.push_back(&a);
        if (strings.empty()) break;
        Node& s = *strings[below(strings.size())];
        const std::string w = vocabularyWord();
        log += "word " + s.pointer + " = " + w + "; ";
        *s.self = w;
        return;
      }
    }
    log += "(no-op); ";
  }

  // A mutation that keeps the types: a number nudged, a word swapped for another, an entry or a
  // key dropped or repeated. Scenes mutated so still load often, for the round trip.
  void mutateGently(Json& doc) {
    auto all = nodes(doc);
    Node& n = all[below(all.size())];
    if (n.self->is_number()) {
      static const double factors[] = {0.5, 0.9, 0.999, 1.001, 1.1, 2, 10, 0.1, -1, 0};
      const double f = factors[below(std::size(factors))];
      log += "scale " + n.pointer + " by " + brief(Json(f)) + "; ";
      *n.self = n.self->get<double>() * f;
    } else if (n.self->is_string()) {
      const std::string w = vocabularyWord();
      log += "word " + n.pointer + " = " + w + "; ";
      *n.self = w;
    } else if (n.self->is_array() && !n.self->empty()) {
      const std::size_t k = below(n.self->size());
      if (chance(0.5)) {
        log += "drop " + n.pointer + "/" + std::to_string(k) + "; ";
        n.self->erase(k);
      } else {
        log += "repeat " + n.pointer + "/" + std::to_string(k) + "; ";
        const Json entry = (*n.self)[k];
        n.self->push_back(entry);
      }
    } else if (n.parent && n.parent->is_object()) {
      log += "drop " + n.pointer + "; ";
      n.parent->erase(n.key);
    } else {
      log += "(no-op); ";
    }
  }

  // A path of the document as --set spells it, or a broken one.
  std::string randomPath(Json& doc) {
    if (chance(0.7)) {
      auto all = nodes(doc);
      const Node& n = all[below(all.size())];
      std::string p, ptr = n.pointer;
      // "/phases/0/density" -> "phases[0].density" or "phases.0.density".
      std::size_t start = 1;
      while (start <= ptr.size() && !ptr.empty()) {
        const std::size_t end = std::min(ptr.find('/', start), ptr.size());
        const std::string part = ptr.substr(start, end - start);
        const bool index =
            !part.empty() && std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; });
        if (index && chance(0.7))
          p += "[" + part + "]";
        else
          p += (p.empty() ? "" : ".") + part;
        start = end + 1;
      }
      if (chance(0.2)) {  // an index or key past what is there
        static const char* tails[] = {"[7]",
                                      "[0]",
                                      ".1",
                                      "[99999999999999999999]",
                                      "[18446744073709551616]",
                                      "[-1]",
                                      ".x",
                                      "[x]",
                                      "..",
                                      "[]",
                                      ".type",
                                      ".density",
                                      "]",
                                      "["};
        p += tails[below(std::size(tails))];
      }
      return p;
    }
    static const char* broken[] = {"a..b",
                                   "[x]",
                                   "",
                                   ".",
                                   "..",
                                   "[",
                                   "]",
                                   "[]",
                                   "[0]",
                                   "phases[7].density",
                                   "phases[2].name",
                                   "phases[16]",
                                   "phases.-1.name",
                                   "phases[0]]",
                                   "phases[[0]",
                                   "time.end.x",
                                   "name.first",
                                   "fluid[99999999999999999999999].type",
                                   "model..drag...coefficient",
                                   "walls[0].motion.keyframes[0].time",
                                   "\xff\xfe",
                                   "controls[0].region[0].type"};
    std::string p = broken[below(std::size(broken))];
    if (chance(0.3)) p += "." + vocabularyWord();
    return p;
  }

  std::string randomValueText() {
    switch (below(6)) {
      case 0: {
        static const char* texts[] = {"abc",
                                      "-1",
                                      "0",
                                      "1e308",
                                      "-1e308",
                                      "1e-308",
                                      "1e999",
                                      "-1e999",
                                      "NaN",
                                      "Infinity",
                                      "[",
                                      "{",
                                      "{\"a\":",
                                      "\"",
                                      "\"unterminated",
                                      "",
                                      "null",
                                      "[]",
                                      "{}",
                                      "true",
                                      "0x10",
                                      "-",
                                      "1.",
                                      ".5",
                                      "01",
                                      "1e",
                                      "\"\\ud800\"",
                                      "[1,2,3]",
                                      "\xff",
                                      "a\xc3",
                                      "\xed\xa0\x80",
                                      "18446744073709551616",
                                      "-9223372036854775809",
                                      "9223372036854775807"};
        return texts[below(std::size(texts))];
      }
      case 1:
        return vocabularyWord();
      case 2:
        return nestedText(1 + below(chance(0.2) ? 200000 : 50));
      case 3: {  // random bytes
        std::string s(below(12), '\0');
        for (char& c : s) c = char(below(256));
        return s;
      }
      default:
        return randomValue(nullptr).dump(-1, ' ', false, Json::error_handler_t::replace);
    }
  }

  std::string randomAssignment(Json& doc) {
    const std::string path = randomPath(doc), value = randomValueText();
    switch (below(20)) {
      case 0:
        return path;  // no '='
      case 1:
        return "=" + value;
      case 2:
        return path + "=" + value + "=" + value;
      default:
        return path + "=" + value;
    }
  }

  // Byte-level mutations of a text.
  void mutateBytes(std::string& text) {
    static const char* tokens[] = {"{",
                                   "}",
                                   "[",
                                   "]",
                                   ",",
                                   ":",
                                   "\"",
                                   "\\",
                                   "\\u",
                                   "\\ud800",
                                   "1e999",
                                   "-",
                                   "null",
                                   "true",
                                   "0",
                                   "\xff",
                                   "\xc3",
                                   "\xe2\x9c",
                                   "\n",
                                   "\x00",
                                   "/*",
                                   "//",
                                   "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[["};
    const std::size_t size = text.size();
    const std::size_t at = below(size + 1);
    switch (below(8)) {
      case 0:
        if (at < size) {
          const int bit = int(below(8));
          log += "flip bit " + std::to_string(bit) + " at " + std::to_string(at) + "; ";
          text[at] = char(text[at] ^ (1 << bit));
          return;
        }
        break;
      case 1:
        if (at < size) {
          const char c = char(below(256));
          log += "byte " + std::to_string(at) + " = " + std::to_string(static_cast<unsigned char>(c)) + "; ";
          text[at] = c;
          return;
        }
        break;
      case 2: {
        std::string t = tokens[below(std::size(tokens))];
        if (t.empty()) t.assign(1, '\0');
        log += "insert " + brief(t) + " at " + std::to_string(at) + "; ";
        text.insert(at, t);
        return;
      }
      case 3: {
        const std::size_t n = std::min(size - std::min(at, size), 1 + below(chance(0.2) ? 200 : 4));
        log += "erase " + std::to_string(n) + " at " + std::to_string(at) + "; ";
        text.erase(std::min(at, size), n);
        return;
      }
      case 4:
        log += "truncate at " + std::to_string(at) + "; ";
        text.resize(at);
        return;
      case 5: {  // a piece of the text copied elsewhere
        const std::size_t from = below(size + 1), n = std::min(size - from, 1 + below(100));
        log += "copy " + std::to_string(n) + " from " + std::to_string(from) + " to " + std::to_string(at) + "; ";
        text.insert(at, text.substr(from, n));
        return;
      }
      case 6: {  // a number's digits
        const std::size_t digit = text.find_first_of("0123456789", at);
        if (digit == std::string::npos) break;
        static const char* numbers[] = {"1e308", "0", "-1", "1e-308", "99999999999999999999", "1e999", "00", "-0"};
        const std::string n = numbers[below(std::size(numbers))];
        log += "number at " + std::to_string(digit) + " -> " + n + "; ";
        text.replace(digit, 1, n);
        return;
      }
      default: {
        log += "insert a word at " + std::to_string(at) + "; ";
        text.insert(at, "\"" + vocabularyWord() + "\"");
        return;
      }
    }
    log += "(no-op); ";
  }

 private:
  std::mt19937_64 rng_;
  const std::vector<ShippedScene>& scenes_;
  const std::vector<std::string>& vocabulary_;
};

// Keys and string values of the shipped scenes, and the names the schema knows.
std::vector<std::string> vocabulary(const std::vector<ShippedScene>& scenes) {
  std::set<std::string> words{"box",
                              "sphere",
                              "cylinder",
                              "revolution",
                              "mesh",
                              "tank",
                              "solid_box",
                              "attract",
                              "control_particles",
                              "pattern",
                              "prescribed_velocity",
                              "filter",
                              "keyframes",
                              "periodic",
                              "none",
                              "inside",
                              "outside",
                              "disc",
                              "rectangle",
                              "volume",
                              "surface",
                              "dynamic",
                              "equilibrium",
                              "lambda",
                              "limiter",
                              "old",
                              "explicit",
                              "implicit",
                              "mirrored",
                              "extrapolated",
                              "smooth",
                              "linear",
                              "ply",
                              "vtu",
                              "-x",
                              "+y",
                              "step",
                              "cfl",
                              "settle",
                              "layers",
                              "motion",
                              "targets",
                              "region",
                              "fractions_below",
                              "fractions_above",
                              "plane",
                              "normal",
                              "time",
                              "translate",
                              "rotate",
                              "scale"};
  for (const ShippedScene& s : scenes) {
    Json doc = s.doc;
    for (const auto& n : Mutator::nodes(doc)) {
      if (!n.key.empty()) words.insert(n.key);
      if (n.self->is_string() && n.self->get_ref<const std::string&>().size() < 40)
        words.insert(n.self->get<std::string>());
    }
  }
  return {words.begin(), words.end()};
}

// Fails the test if one input runs longer than the budget: a hang would otherwise never end.
class Watchdog {
 public:
  explicit Watchdog(double budgetSeconds) : budget_(budgetSeconds), thread_([this] { watch(); }) {}
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  void begin(const std::string& what) {
    std::lock_guard<std::mutex> lock(mutex_);
    what_ = what;
    start_ = Clock::now();
    busy_ = true;
  }
  void end() {
    std::lock_guard<std::mutex> lock(mutex_);
    busy_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  void watch() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      wake_.wait_for(lock, std::chrono::milliseconds(100));
      if (busy_ && std::chrono::duration<double>(Clock::now() - start_).count() > budget_) {
        std::fprintf(stderr, "scene fuzz: an input ran past its budget of %g s (a hang): %s\n", budget_, what_.c_str());
        std::fflush(stderr);
        std::abort();
      }
    }
  }
  double budget_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false, busy_ = false;
  std::string what_;
  Clock::time_point start_;
  std::thread thread_;
};

// The resolved scene, written as text and read again, resolves to the same JSON.
void expectRoundTrip(const Scene& scene, const std::string& what) {
  const Json resolved = resolvedScene(scene);
  const std::string text = resolved.dump(2);
  Scene again;
  try {
    again = readScene(Json::parse(text), "resolved");
  } catch (const InputError& e) {
    ADD_FAILURE() << what << ": the resolved scene does not load: " << e.what();
    return;
  }
  EXPECT_EQ(resolvedScene(again), resolved) << what << ": the resolved scene reads back differently";
  (void)derivedValues(scene);
}

struct Tally {
  std::uint64_t executions = 0, loaded = 0, inputErrors = 0, failures = 0;
  double slowest = 0;
  std::string slowestWhat;
};

// Builds input `i` and runs it: a loaded scene (round-tripped) or an InputError; anything else fails.
void runInput(std::uint64_t seed, std::uint64_t i, const std::vector<ShippedScene>& scenes,
              const std::vector<std::string>& words, const std::string& file, Watchdog& watchdog, Tally& tally,
              bool print) {
  Mutator m(seed ^ (i * 0x9e3779b97f4a7c15ULL), scenes, words);
  const ShippedScene& base = scenes[i % scenes.size()];
  const std::size_t kind = m.below(100);
  std::string what = "input " + std::to_string(i) + " (" + base.name + ")";
  std::vector<std::string> overrides;
  Json doc;
  std::string text;
  bool viaFile = false;
  if (kind < 45) {  // JSON-aware mutations, read from the document or from its text
    doc = base.doc;
    if (kind < 15) {
      const std::size_t n = 1 + m.below(2);
      for (std::size_t k = 0; k < n; ++k) m.mutateGently(doc);
    } else {
      const std::size_t n = 1 + m.below(m.chance(0.2) ? 8 : 3);
      for (std::size_t k = 0; k < n; ++k) m.mutateJson(doc);
    }
    if (m.chance(0.3)) {
      text = doc.dump(m.chance(0.5) ? 2 : -1);
      if (m.chance(0.1)) {  // a deeply nested value somewhere: a number of the text replaced by it
        const std::size_t at = text.find_first_of("0123456789", m.below(text.size()));
        const std::size_t depth = m.chance(0.5) ? 1 + m.below(2000) : 100000 + m.below(400000);
        if (at != std::string::npos) {
          const std::size_t end = std::min(text.find_first_not_of("0123456789.eE+-", at), text.size());
          text.replace(at, end - at, nestedText(depth));
          m.log += "nested " + std::to_string(depth) + " deep at " + std::to_string(at) + "; ";
        }
      }
      viaFile = true;
    }
  } else if (kind < 72) {  // --set assignments
    doc = base.doc;
    const std::size_t n = 1 + m.below(4);
    for (std::size_t k = 0; k < n; ++k) overrides.push_back(m.randomAssignment(doc));
    if (m.chance(0.3)) {
      text = base.text;
      viaFile = true;
    }
  } else {  // bytes of the file
    text = base.text;
    const std::size_t n = 1 + m.below(m.chance(0.2) ? 16 : 4);
    for (std::size_t k = 0; k < n; ++k) m.mutateBytes(text);
    if (m.chance(0.1)) {
      Json copy = base.doc;
      overrides.push_back(m.randomAssignment(copy));
    }
    viaFile = true;
  }
  for (const std::string& o : overrides) m.log += "--set " + brief(o) + "; ";
  what += ": " + m.log;
  if (print) {  // the input itself, to look at or to add to a corpus
    const std::string saved =
        (std::filesystem::temp_directory_path() / ("mixsph-fuzz-input-" + std::to_string(i) + ".json")).string();
    std::ofstream(saved, std::ios::binary)
        << (viaFile ? text : doc.dump(2, ' ', false, Json::error_handler_t::replace));
    std::printf("%s\n(the scene text is in %s)\n", what.c_str(), saved.c_str());
    std::fflush(stdout);
  }

  if (viaFile) {
    // A new file each time: ext4 writes a file truncated and rewritten back to disk as it closes.
    std::filesystem::remove(file);
    std::ofstream(file, std::ios::binary) << text;
  }
  watchdog.begin(what);
  const auto start = std::chrono::steady_clock::now();
  ++tally.executions;
  try {
    Scene scene;
    if (viaFile) {
      scene = loadScene(file, overrides);
    } else {
      for (const std::string& o : overrides) applyOverride(doc, o);
      scene = readScene(doc, base.name);
    }
    ++tally.loaded;
    expectRoundTrip(scene, what);
  } catch (const InputError& e) {
    ++tally.inputErrors;
    if (print) std::printf("InputError: %s\n", brief(e.what(), 400).c_str());
  } catch (const std::exception& e) {
    ++tally.failures;
    ADD_FAILURE() << what << ": not an InputError but " << typeid(e).name() << ": " << e.what();
  } catch (...) {
    ++tally.failures;
    ADD_FAILURE() << what << ": threw something not derived from std::exception";
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  watchdog.end();
  if (seconds > tally.slowest) {
    tally.slowest = seconds;
    tally.slowestWhat = what;
  }
}

}  // namespace

TEST(SceneFuzz, MutatedShippedScenesLoadOrFailWithAnInputError) {
  std::vector<ShippedScene> scenes = shippedScenes();
  ASSERT_GE(scenes.size(), 10u);
  const std::vector<std::string> words = vocabulary(scenes);
  const std::uint64_t seed = envNumber("MIXSPH_FUZZ_SEED", kDefaultSeed);
  const std::uint64_t iterations = envNumber("MIXSPH_FUZZ_ITERATIONS", kDefaultIterations);
  const char* only = std::getenv("MIXSPH_FUZZ_ONLY");
  const double budget = double(envNumber("MIXSPH_FUZZ_BUDGET_S", 2));
  const std::string file =
      (std::filesystem::temp_directory_path() / ("mixsph-scene-fuzz-" + std::to_string(::getpid()) + ".json")).string();

  Tally tally;
  const auto start = std::chrono::steady_clock::now();
  {
    Watchdog watchdog(budget);
    if (only && *only) {
      runInput(seed, std::strtoull(only, nullptr, 0), scenes, words, file, watchdog, tally, true);
    } else {
      for (std::uint64_t i = 0; i < iterations && tally.failures < 20; ++i)
        runInput(seed, i, scenes, words, file, watchdog, tally, false);
    }
  }
  std::filesystem::remove(file);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Each input should take well under the budget; the slowest is reported.
  EXPECT_LT(tally.slowest, budget) << tally.slowestWhat;
  RecordProperty("executions", std::to_string(tally.executions));
  RecordProperty("loaded", std::to_string(tally.loaded));
  RecordProperty("input_errors", std::to_string(tally.inputErrors));
  RecordProperty("seconds", std::to_string(seconds));
  std::printf(
      "scene fuzz: %llu executions of %zu scenes (seed %#llx): %llu loaded and round-tripped, %llu "
      "InputErrors, %llu other failures; %.1f s, the slowest input %.1f ms\n",
      static_cast<unsigned long long>(tally.executions), scenes.size(), static_cast<unsigned long long>(seed),
      static_cast<unsigned long long>(tally.loaded), static_cast<unsigned long long>(tally.inputErrors),
      static_cast<unsigned long long>(tally.failures), seconds, tally.slowest * 1e3);
  EXPECT_EQ(tally.failures, 0u);
  // The mutations must leave a fair share loadable, or the round trip tests little.
  if (!only) {
    EXPECT_GT(tally.loaded, tally.executions / 50);
  }
}

// What the fuzzing found, each input as small as it could be made.
namespace {

// The message of the InputError that loading `text` as a scene file throws, or "" if it loads
// (any other exception fails the test).
std::string fileError(const std::string& text, const std::vector<std::string>& overrides = {}) {
  const std::string file = ::testing::TempDir() + "scene_fuzz_regression.json";
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
  try {
    loadScene(file, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string setError(const std::string& assignment) {
  Json doc = Json::parse(readFile(test::sourceDir() + "/scenes/transport_small.json"));
  try {
    applyOverride(doc, assignment);
    readScene(doc, "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// nlohmann::json copies (ordered_json: whenever an object grows, even while parsing) and
// prints values recursively: a value 300,000 arrays deep, before another key, overflowed the
// stack while the file was parsed (a segmentation fault).
TEST(SceneFuzzRegressions, ADeeplyNestedValueInAFileIsAnInputError) {
  const std::string error = fileError("{\"a\": " + nestedText(300000) + ", \"b\": 0}");
  EXPECT_NE(error.find("arrays and objects nested deeper than 64 levels at line 1, column 70"), std::string::npos)
      << error;
  // 64 levels are read (and refused by the schema, like any value out of place).
  EXPECT_NE(fileError("{\"a\": " + nestedText(63) + ", \"b\": 0}").find("a: unknown field"), std::string::npos);
}

// The same through --set: the value was copied into the document recursively.
TEST(SceneFuzzRegressions, ADeeplyNestedSetValueIsAnInputError) {
  EXPECT_EQ(setError("name=" + nestedText(300000)),
            "--set name: the value has arrays and objects nested deeper than 64 levels");
}

// A document built in memory is checked too, without recursion, before the schema copies or
// prints any of it.
TEST(SceneFuzzRegressions, ADeeplyNestedDocumentIsAnInputError) {
  Json doc = Json::parse(readFile(test::sourceDir() + "/scenes/transport_small.json"));
  doc["description"] = Json::parse(nestedText(100));
  try {
    readScene(doc, "s.json");
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).substr(0, 40), "s.json: description[0][0][0][0][0][0][0]");
    EXPECT_NE(std::string(e.what()).find(": arrays and objects nested deeper than 64 levels"), std::string::npos);
  }
}

// A --set value that is not UTF-8 became a string the error message (or the resolved scene
// written beside a run) could not print: nlohmann::json's type_error 316 escaped.
TEST(SceneFuzzRegressions, ASetValueThatIsNotUtf8IsAnInputError) {
  EXPECT_EQ(setError("particles.spacing=\x82"), "--set \"particles.spacing=\xef\xbf\xbd\": not valid UTF-8");
  EXPECT_EQ(setError("name=\xc3"), "--set \"name=\xef\xbf\xbd\": not valid UTF-8");
  // A document holding such a string (not from a file or --set) gets a message with U+FFFD.
  Json doc = Json::parse(readFile(test::sourceDir() + "/scenes/transport_small.json"));
  doc["particles"]["spacing"] = "\x82";
  try {
    readScene(doc, "s.json");
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "s.json: particles.spacing: must be a number, got \"\xef\xbf\xbd\"");
  }
}

// An index of more digits than std::stoul reads threw std::out_of_range.
TEST(SceneFuzzRegressions, ASetIndexBeyondAnyArrayIsAnInputError) {
  EXPECT_EQ(setError("fluid[99999999999999999999999].type=box"),
            "--set fluid[99999999999999999999999].type=box: index 99999999999999999999999 is past the end (1 items; 1 "
            "appends one)");
}

// A number beyond the doubles in a file threw nlohmann::json's out_of_range 406, which the
// loader did not catch (it caught parse errors only).
TEST(SceneFuzzRegressions, ANumberBeyondTheDoublesInAFileIsAnInputError) {
  const std::string error = fileError("{\"name\": 1e999}");
  EXPECT_NE(error.find(": not valid JSON: number overflow parsing '1e999'"), std::string::npos) << error;
}

// An integer given as a double too large for an int64_t was cast to one to see whether it is
// integral: undefined behaviour (UBSan: "1e+308 is outside the range of representable values").
TEST(SceneFuzzRegressions, AHugeDoubleForAnIntegerIsAnInputError) {
  EXPECT_EQ(setError("walls[0].layers=1e308"), "s.json: walls[0].layers: must be in [1, 4], got 1e+308");
  EXPECT_EQ(setError("model.transport.max_iterations=-1e300"),
            "s.json: model.transport.max_iterations: must be in [0, 100], got -1e+300");
  EXPECT_EQ(setError("walls[0].layers=2.5"), "s.json: walls[0].layers: must be an integer, got 2.5");
  EXPECT_EQ(setError("walls[0].layers=3.0"), "");
}

// A run of more steps than a std::uint64_t holds: totalSteps() cast end / dt = inf to one
// (undefined behaviour). A scene's steps are now at most 1e12.
TEST(SceneFuzzRegressions, MoreThan1e12StepsIsAnInputError) {
  EXPECT_EQ(setError("time={\"step\":1e-300,\"end\":1e300}"),
            "s.json: time.end: must be at most 1e12 time steps, got inf of 1e-300 s");
  EXPECT_EQ(setError("time={\"step\":1e-3,\"end\":1e9}"), "");
  // Frames rarer than 1e18 steps are one frame.
  const Scene scene = test::sceneFile("scenes/transport_small.json", {"time.frame_rate=1e-300"});
  EXPECT_EQ(stepsPerFrame(scene), std::uint64_t(1e18));
}
