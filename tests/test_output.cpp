// Frames: the PLY layout read back value by value, in particle-id order; identical frames
// for any thread count.

#include <gtest/gtest.h>

#include <algorithm>

#include "io/ply_writer.hpp"
#include "io/simulation.hpp"
#include "test_support.hpp"

using namespace mixsph;

namespace {

const char* kScene = R"({
  "name": "frames",
  "phases": [ {"name": "light", "density": 500}, {"name": "mid", "density": 800}, {"name": "heavy", "density": 1000} ],
  "particles": {"spacing": 0.01},
  "time": {"step": 1e-4, "end": 0.02, "frame_rate": 100},
  "model": {"drag": {"coefficient": 1, "integration": "explicit"}, "diffusion": 0.001},
  "domain": {"min": [0, 0, 0], "max": [0.1, 0.15, 0.1]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.1, 0.05, 0.1], "fractions": [0.2, 0.3, 0.5]},
             {"type": "box", "min": [0.02, 0.06, 0.02], "max": [0.08, 0.1, 0.08], "fractions": [1, 0, 0],
              "velocity": [0, -1, 0]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.1, 0.15, 0.1], "open": []} ]
})";

}  // namespace

TEST(Ply, HasTheDocumentedPropertiesAndTheSolverValuesInIdOrder) {
  Simulation sim(test::sceneFromJson(kScene), "frames");
  for (int n = 0; n < 20; ++n) sim.solver().step();
  const MixtureSolver& s = sim.solver();
  const test::Ply ply = test::decodePly(encodePly(s));
  const std::vector<std::string> expected{"x",        "y",       "z",       "vx",    "vy",    "vz",      "density",
                                          "pressure", "alpha_0", "u_0_x",   "u_0_y", "u_0_z", "alpha_1", "u_1_x",
                                          "u_1_y",    "u_1_z",   "alpha_2", "u_2_x", "u_2_y", "u_2_z",   "id",
                                          "red",      "green",   "blue"};
  EXPECT_EQ(ply.properties, expected);
  ASSERT_EQ(ply.count, s.particleCount());
  const FieldStore& st = s.store();
  const auto id = st.get(s.fields().id);
  const auto x = st.get(s.fields().x);
  const auto u = st.get(s.fields().u);
  const auto rho = st.get(s.fields().rho);
  const auto p = st.get(s.fields().p);
  const auto alpha = st.get(s.fields().alpha);
  const auto uk = st.get(s.fields().uk);
  for (Index v = 0; v + 1 < ply.count; ++v) EXPECT_LT(ply.rows[v][20], ply.rows[v + 1][20]);
  for (Index i = 0; i < s.particleCount(); ++i) {
    const auto& r = ply.rows[id[i]];  // nothing was removed, so row = id
    ASSERT_EQ(r[20], id[i]);
    EXPECT_EQ(r[0], x.x[i]);
    EXPECT_EQ(r[1], x.y[i]);
    EXPECT_EQ(r[4], u[i].y);
    EXPECT_EQ(r[6], rho[i]);
    EXPECT_EQ(r[7], p[i]);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(r[8 + 4 * k], alpha[3 * i + k]);
      EXPECT_EQ(r[9 + 4 * k], uk[3 * i + k].x);
      EXPECT_EQ(r[11 + 4 * k], uk[3 * i + k].z);
    }
    // The colour: the phases' colours blended by the fractions, in 0..255.
    for (int d = 0; d < 3; ++d) {
      double c = 0;
      for (int k = 0; k < 3; ++k) c += s.phases()[k].color[d] * alpha[3 * i + k];
      EXPECT_NEAR(r[21 + d], 255 * std::clamp(c, 0.0, 1.0), 0.5 + 1e-9);
    }
  }
}

TEST(Determinism, OneAndTwoThreadsGiveTheSameFramesBitForBit) {
  for (const bool keep : {true, false}) {  // the lambda correction's fluxes kept or evaluated again
    Scene scene = test::sceneFromJson(kScene);
    scene.solver.transport.keepFluxes = keep;
    std::string frames[2];
    for (int t = 0; t < 2; ++t) {
      Simulation sim(scene, "frames", ExecutionPolicy{t + 1});
      for (int n = 0; n < 100; ++n) sim.solver().step();
      frames[t] = encodePly(sim.solver());
    }
    EXPECT_TRUE(frames[0] == frames[1]) << "keep_fluxes " << keep;
  }
}
