// Scene files: validation with JSON paths, overrides, the resolved scene, the reference page.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "scene/scene_loader.hpp"
#include "scene/scene_schema.hpp"
#include "test_support.hpp"

using namespace mixsph;
using schema::Json;

namespace {

const char* kMinimal = R"({
  "name": "minimal",
  "phases": [ {"name": "a", "density": 500}, {"name": "b", "density": 1000} ],
  "particles": {"spacing": 0.01},
  "domain": {"min": [0, 0, 0], "max": [0.1, 0.1, 0.1]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.05, 0.05, 0.05], "fractions": [0.5, 0.5]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.1, 0.1, 0.1]} ]
})";

// The message of the InputError that reading the minimal scene with `assignment` applied
// throws, or "" if it loads.
std::string errorWith(const std::string& assignment) {
  Json doc = Json::parse(kMinimal);
  try {
    if (!assignment.empty()) applyOverride(doc, assignment);
    readScene(doc, "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string errorWithout(const std::string& key) {
  Json doc = Json::parse(kMinimal);
  doc.erase(key);
  try {
    readScene(doc, "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Scene, MinimalSceneLoadsWithDefaults) {
  EXPECT_EQ(errorWith(""), "");
  const Scene s = readScene(Json::parse(kMinimal), "s.json");
  EXPECT_EQ(s.phases.size(), 2u);
  EXPECT_EQ(s.solver.model, MixtureModel::Dynamic);
  EXPECT_EQ(s.solver.transport.correction, TransportCorrection::Limiter);
  EXPECT_FALSE(s.solver.transport.carryMomentum);
  EXPECT_EQ(s.solver.transport.maxIterations, 2);
  EXPECT_EQ(s.solver.boundary, BoundaryMethod::Extrapolated);
  EXPECT_DOUBLE_EQ(s.solver.viscosity, 0.05);
  EXPECT_DOUBLE_EQ(s.solver.wallViscosity, 0.0);  // frictionless walls
  EXPECT_TRUE(s.initial.fitToWalls);
  EXPECT_TRUE(s.initial.hydrostatic);
  EXPECT_DOUBLE_EQ(s.solver.speedOfSound, 88.5);
  // dt = c_CFL h / c_s with the default c_CFL = 0.9.
  EXPECT_DOUBLE_EQ(s.solver.timeStep, 0.9 * 0.02 / 88.5);
}

TEST(Scene, ErrorsNameTheJsonPath) {
  EXPECT_EQ(errorWith("phases[1].density=-1"), "s.json: phases[1].density: must be > 0, got -1");
  EXPECT_EQ(errorWith("particles.spacing=0"), "s.json: particles.spacing: must be > 0, got 0");
  EXPECT_EQ(
      errorWith("model.dragg=1"),
      "s.json: model.dragg: unknown field; valid here: type, pressure, incompressible, boundary, speed_of_sound, "
      "stiffness, viscosity, wall_viscosity, gravity, drag, diffusion, transport, separation, equilibrium_response, "
      "phase_threshold, epsilon");
  EXPECT_EQ(errorWith("model.drag.integration=\"fast\""),
            "s.json: model.drag.integration: unknown value \"fast\"; valid: `explicit` | `implicit`");
  EXPECT_EQ(errorWith("model.transport.correction=3"), "s.json: model.transport.correction: must be a string, got 3");
  EXPECT_EQ(errorWith("fluid[0].fractions=[0.5,0.6]"), "s.json: fluid[0].fractions: must sum to 1, got 1.1");
  EXPECT_EQ(errorWith("fluid[0].fractions=[1]"),
            "s.json: fluid[0].fractions: must have one value per phase (2), got 1");
  EXPECT_EQ(errorWith("fluid[0].max=[0.05,0.05,0.5]"),
            "s.json: fluid[0]: the region [0, 0, 0] to [0.05, 0.05, 0.5] lies outside the domain [0, 0, 0] to "
            "[0.1, 0.1, 0.1]");
  EXPECT_EQ(
      errorWith("fluid[0].type=\"torus\""),
      "s.json: fluid[0].type: unknown type \"torus\"; valid: `box` | `sphere` | `cylinder` | `revolution` | `mesh`");
  EXPECT_EQ(errorWith("fluid[0].type=\"sphere\""),
            "s.json: fluid[0].min: unknown field; valid here: center, radius, scale, rotate, translate, fractions, "
            "fractions_below, fractions_above, plane, velocity");
  EXPECT_EQ(errorWith("fluid[0].fractions=[]"),
            "s.json: fluid[0]: missing `fractions` (or `fractions_below` and `fractions_above`)");
  EXPECT_EQ(errorWith("walls[0].open=[\"top\"]"),
            "s.json: walls[0].open[0]: unknown face \"top\"; valid: -x, +x, -y, +y, -z, +z");
  EXPECT_EQ(errorWith("time.cfl=0.5"), "");
  EXPECT_EQ(errorWith("time={\"cfl\":0.5,\"step\":1e-4}"), "s.json: time: give either `step` or `cfl`, not both");
  EXPECT_EQ(errorWith("phases[0].color=[1,0]"),
            "s.json: phases[0].color: must be an array of 3 numbers [x, y, z], got [1,0]");
  EXPECT_EQ(errorWith("phases[1].name=\"a\""), "s.json: phases[1].name: duplicate phase name \"a\"");
  EXPECT_EQ(errorWithout("phases"), "s.json: phases: missing required field");
  EXPECT_EQ(errorWithout("fluid"), "s.json: fluid: the scene has no fluid: give `fluid` regions or `emitters`");
}

TEST(Scene, OverridesReachAnyValue) {
  Json doc = Json::parse(kMinimal);
  applyOverride(doc, "model.drag.coefficient=2.5");
  applyOverride(doc, "phases.0.density=800");
  applyOverride(doc, "phases[1].name=water");
  applyOverride(doc, "model.transport.correction=old");  // not JSON: taken as a string
  applyOverride(doc, "fluid[1]={\"type\":\"box\",\"min\":[0,0.06,0],\"max\":[0.05,0.08,0.05],\"fractions\":[1,0]}");
  const Scene s = readScene(doc, "s.json");
  EXPECT_DOUBLE_EQ(s.solver.drag.coefficient, 2.5);
  EXPECT_DOUBLE_EQ(s.phases[0].restDensity, 800);
  EXPECT_EQ(s.phases[1].name, "water");
  EXPECT_EQ(s.solver.transport.correction, TransportCorrection::OldFix);
  EXPECT_EQ(s.fluid.size(), 2u);
  EXPECT_THROW(applyOverride(doc, "phases[5].density=1"), InputError);
  EXPECT_THROW(applyOverride(doc, "name.first=1"), InputError);
  EXPECT_THROW(applyOverride(doc, "no-equals-sign"), InputError);
}

TEST(Scene, ResolvedSceneReadsBackToTheSameScene) {
  const Scene a = readScene(Json::parse(kMinimal), "s.json");
  const Json resolved = resolvedScene(a);
  const Scene b = readScene(resolved, "resolved");
  EXPECT_EQ(resolvedScene(b), resolved);
  // Every parameter is written, defaults included.
  EXPECT_TRUE(resolved["model"].contains("epsilon"));
  EXPECT_EQ(resolved["model"]["drag"]["integration"], "explicit");
}

TEST(Scene, FilesThatCannotBeReadNameTheFile) {
  try {
    loadScene("/nonexistent/scene.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/scene.json: cannot open the scene file");
  }
  const std::string path = ::testing::TempDir() + "broken.json";
  std::ofstream(path) << "{\n  \"name\": \"x\",\n  \"phases\": [\n}\n";
  try {
    loadScene(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": not valid JSON at line 4"), std::string::npos) << e.what();
  }
}

TEST(Scene, EveryShippedSceneIsValidAndStatesItsMethods) {
  for (const char* name : {"unmixing", "unmixing_small", "transport", "transport_small"}) {
    const std::string file = test::sourceDir() + "/scenes/" + name + ".json";
    const Scene s = loadScene(file);
    EXPECT_EQ(s.name, name);
    std::ifstream in(file);
    const Json raw = Json::parse(in);
    EXPECT_TRUE(raw["model"].contains("type")) << name;
    EXPECT_TRUE(raw["model"]["drag"].contains("integration")) << name;
    EXPECT_TRUE(raw["model"]["transport"].contains("correction")) << name;
  }
}

TEST(Scene, TheReferencePageIsUpToDate) {
  std::ifstream in(test::sourceDir() + "/docs/scene-reference.md");
  std::stringstream page;
  page << in.rdbuf();
  EXPECT_EQ(page.str(), sceneReferenceMarkdown())
      << "regenerate with: build/mixsph scene-reference > docs/scene-reference.md";
}
