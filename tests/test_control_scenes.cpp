// The paper's control scenes at their small sizes (scenes/*_small.json, section 6.2): the
// control particles gather the red phase into the sphere, the pattern field draws the image in
// the red phase, the filter holds red back while green passes.

#include <gtest/gtest.h>

#include <algorithm>

#include "control/phase_controls.hpp"
#include "experiments/control.hpp"
#include "render/png_writer.hpp"
#include "test_support.hpp"

using namespace mixsph;

namespace {

Simulation smallScene(const std::string& name, const std::vector<std::string>& set = {}) {
  std::vector<std::string> all{"output.formats=[]"};
  all.insert(all.end(), set.begin(), set.end());
  const std::string file = test::sourceDir() + "/scenes/" + name + "_small.json";
  return Simulation(loadScene(file, all), file);
}

}  // namespace

TEST(ShapeControl, AtTheEndOfTheSphereStageMostRedLiesWithinHOfTheSphere) {
  Simulation probe = smallScene("shape_control");
  const auto& controls = probe.scene().controls;
  const auto found = std::find_if(controls.begin(), controls.end(),
                                  [](const ControlSpec& c) { return c.type == "control_particles"; });
  ASSERT_NE(found, controls.end());
  const ControlSpec& cp = *found;
  const double sphereEnd = cp.targets.at(1).time;
  Simulation sim = smallScene("shape_control", {"time.end=" + std::to_string(sphereEnd)});
  const RunResult r = sim.run({});
  ASSERT_TRUE(r.completed) << r.failure;
  const ControlShapeSpec& sphere = cp.targets.at(0);
  const double share =
      shareNearSphere(sim.solver(), 0, sphere.center, sphere.radius, sim.scene().solver.supportRadius());
  RecordProperty("red_within_h_of_sphere", std::to_string(share));
  EXPECT_GE(share, 0.7);
  // The green phase stayed in the tank.
  EXPECT_LT(shareAbove(sim.solver(), sim.scene().walls.at(0).max.y * 0.5)[1], 0.2);
  for (double e : r.maxVolumeError) EXPECT_LT(e, 1e-4);
}

TEST(PatternControl, TheRedPhaseSeenFromAboveDrawsThePattern) {
  Simulation sim = smallScene("pattern_control");
  const RunResult r = sim.run({});
  ASSERT_TRUE(r.completed) << r.failure;
  const PatternMatch m = matchPattern(sim.solver(), sim.scene(), 0, 64);
  RecordProperty("correlation", std::to_string(m.correlation));
  writePng(patternImage(m, sim.scene().phases[0].color, sim.scene().phases[1].color), test::testPath("pattern.png"));
  EXPECT_GE(m.correlation, 0.5);
  // Before the control acts there is no pattern.
  Simulation still = smallScene("pattern_control", {"controls=[]", "time.end=0.1"});
  ASSERT_TRUE(still.run({}).completed);
  EXPECT_LT(std::abs(matchPattern(still.solver(), sim.scene(), 0, 64).correlation), 0.2);
}

TEST(Filtration, TheFilterHoldsTheRedPhaseInTheFunnelAndPassesTheGreen) {
  Simulation sim = smallScene("filtration");
  double level = 0;
  for (const auto& c : sim.solver().controls())
    if (const auto* f = dynamic_cast<const FilterControl*>(c.get())) level = f->region().bounds().lo.y;
  ASSERT_GT(level, 0.0);
  const RunResult r = sim.run({});
  ASSERT_TRUE(r.completed) << r.failure;
  const std::vector<double> above = shareAbove(sim.solver(), level);
  RecordProperty("red_above", std::to_string(above[0]));
  RecordProperty("green_below", std::to_string(1 - above[1]));
  EXPECT_GE(above[0], 0.9);
  EXPECT_GE(1 - above[1], 0.8);
  for (double e : r.maxVolumeError) EXPECT_LT(e, 1e-4);
}
