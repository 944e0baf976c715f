#pragma once
// Helpers shared by the tests: scenes from JSON text, solvers of a few hand-placed particles,
// whole-run measures, the program run as a user runs it.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "boundaries/particle_walls.hpp"
#include "core/error.hpp"
#include "io/simulation.hpp"
#include "mixture/diagnostics.hpp"
#include "mixture/mixture_solver.hpp"
#include "scene/scene_builder.hpp"
#include "scene/scene_loader.hpp"

namespace mixsph::test {

inline std::string sourceDir() {
  return MIXSPH_SOURCE_DIR;
}
inline std::string binary() {
  return MIXSPH_BINARY;
}

// A scene from JSON text with overrides ("path=value", as --set), validated.
inline Scene sceneFromJson(const std::string& text, const std::vector<std::string>& overrides = {},
                           const std::string& name = "test scene") {
  schema::Json doc = schema::Json::parse(text);
  for (const std::string& o : overrides) applyOverride(doc, o);
  return readScene(doc, name);
}

// The message of the InputError that loading and building the scene throws ("s.json: PATH:
// ..."), or "" if it builds.
inline std::string inputErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    Simulation sim(sceneFromJson(text, overrides, "s.json"), "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

inline Scene sceneFile(const std::string& relative, const std::vector<std::string>& overrides = {}) {
  return loadScene(sourceDir() + "/" + relative, overrides);
}

// A solver of the given particles with no walls, in a domain reaching 0.5 m around them.
inline std::unique_ptr<MixtureSolver> freeParticles(SolverParams p, const std::vector<Phase>& phases,
                                                    const InitialFluid& fluid, ExecutionPolicy policy = {}) {
  Vec3d lo(1e30, 1e30, 1e30), hi(-1e30, -1e30, -1e30);
  for (const Vec3& x : fluid.x) {
    lo = cwiseMin(lo, Vec3d(x));
    hi = cwiseMax(hi, Vec3d(x));
  }
  p.domain = Box{lo - Vec3d(0.5, 0.5, 0.5), hi + Vec3d(0.5, 0.5, 0.5)};
  return std::make_unique<MixtureSolver>(p, PhaseTable(phases), fluid,
                                         std::make_unique<ParticleWalls>(BoundaryParticles()), policy);
}

// sum_k alpha_k rho_k u_k over all particles, per unit rest volume.
inline Vec3d phaseMomentum(const MixtureSolver& s) {
  return diagnose(s).momentum;
}

// A binary PLY frame (io/ply_writer.hpp) decoded: its property names and, per vertex, their
// values as double (float and uint properties, 4 bytes each; uchar, 1 byte).
struct Ply {
  std::vector<std::string> properties;
  std::size_t count = 0;
  std::vector<std::vector<double>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t c = 0; c < properties.size(); ++c)
      if (properties[c] == name) return c;
    ADD_FAILURE() << "no property " << name;
    return 0;
  }
};

inline Ply decodePly(const std::string& bytes) {
  Ply ply;
  std::istringstream in(bytes);
  std::string line;
  std::vector<std::string> types;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string first, a, b;
    words >> first >> a >> b;
    if (first == "element") ply.count = std::stoul(b);
    if (first == "property") {
      types.push_back(a);
      ply.properties.push_back(b);
    }
  }
  std::size_t offset = std::size_t(in.tellg());
  for (std::size_t v = 0; v < ply.count; ++v) {
    std::vector<double> row;
    for (const std::string& t : types) {
      if (t == "uchar") {
        row.push_back(double(std::uint8_t(bytes[offset])));
        offset += 1;
        continue;
      }
      if (t == "float") {
        float f;
        std::memcpy(&f, bytes.data() + offset, 4);
        row.push_back(f);
      } else {
        std::uint32_t u;
        std::memcpy(&u, bytes.data() + offset, 4);
        row.push_back(u);
      }
      offset += 4;
    }
    ply.rows.push_back(row);
  }
  EXPECT_EQ(offset, bytes.size());
  return ply;
}

// A path `name` in the running test's own temporary folder (made if missing): ctest runs the
// tests side by side, so no two tests share a file.
inline std::string testPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string folder = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : folder)
    if (c == '/') c = '_';  // parameterised tests are named Suite/Test/0
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "mixsph-tests" / folder;
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// The bytes of a file; empty when it cannot be read.
inline std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Outcome {
  int status;          // exit status, -1 if it did not exit
  std::string output;  // stdout and stderr
};

// Runs the program with `args` (a shell command line's arguments), after `prefix` (e.g.
// "env PATH=/nowhere"), capturing its output in the test's own log.
inline Outcome runProgram(const std::string& args, const std::string& prefix = "") {
  const std::string log = testPath("program.log");
  const int raw = std::system((prefix + " " + binary() + " " + args + " > '" + log + "' 2>&1").c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, fileBytes(log)};
}

}  // namespace mixsph::test
