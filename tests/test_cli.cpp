// The mixsph program as a user runs it: exit statuses, what it writes, and what it does not.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "scene/schema.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using mixsph::schema::Json;

namespace {

const char* kTiny = R"({
  "name": "tiny",
  "phases": [ {"name": "light", "density": 500}, {"name": "heavy", "density": 1000} ],
  "particles": {"spacing": 0.01},
  "time": {"step": 1e-4, "end": 0.01, "frame_rate": 400},
  "model": {"drag": {"coefficient": 10, "integration": "explicit"}, "transport": {"correction": "lambda"}},
  "domain": {"min": [0, 0, 0], "max": [0.1, 0.15, 0.1]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.1, 0.05, 0.1], "fractions": [0.5, 0.5]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.1, 0.15, 0.1], "open": []} ]
})";

using mixsph::test::Outcome;
using mixsph::test::runProgram;

std::string writeScene(const std::string& name, const std::string& text) {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string path = ::testing::TempDir() + test->test_suite_name() + "-" + test->name() + "-" + name;
  std::ofstream(path) << text;
  return path;
}

std::string freshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  return dir.string();
}

}  // namespace

TEST(Cli, RunWritesStatisticsFramesAndSummary) {
  const std::string scene = writeScene("tiny.json", kTiny), out = freshDir("tiny-out");
  const Outcome r = runProgram("run " + scene + " --out " + out + " --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream stats(out + "/stats.csv");
  std::string header, row;
  std::getline(stats, header);
  EXPECT_EQ(header,
            "frame,step,time,n_fluid,dt,max_speed,mean_density_error,max_density_error,kinetic_energy,"
            "potential_energy,volume_0,volume_rel_error_0,min_alpha_0,volume_1,volume_rel_error_1,min_alpha_1,"
            "ms_neighbors,ms_density,ms_momentum,ms_transport,ms_step,corrected_particles,clamped_particles,emitted,removed,ms_control,parts");
  int rows = 0;
  while (std::getline(stats, row)) ++rows;
  // 100 steps of 0.1 ms at 400 frames/s: frame 0 and four more.
  EXPECT_EQ(rows, 5);
  for (int f = 0; f < 5; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "/frames/frame_%05d.ply", f);
    EXPECT_TRUE(fs::exists(out + name)) << name;
  }
  std::ifstream summaryFile(out + "/summary.json");
  const Json summary = Json::parse(summaryFile);
  EXPECT_EQ(summary["status"], "completed");
  EXPECT_EQ(summary["particles"]["fluid_initial"], 500);
  EXPECT_LT(summary["max_volume_rel_error"]["light"].get<double>(), 1e-4);
  EXPECT_EQ(summary["parameters"]["model"]["drag"]["integration"], "explicit");
  EXPECT_TRUE(summary["mixsph"].contains("commit"));
  // A block settling in a closed tank loses energy: nothing to warn about.
  EXPECT_EQ(summary["warnings"], Json::array());
  EXPECT_GT(summary["energy"]["initial_J"].get<double>(), 0);
  EXPECT_TRUE(summary["energy"]["growth_checked"].get<bool>());
  EXPECT_TRUE(fs::exists(out + "/scene.json"));
  // No temporary files are left behind.
  for (const auto& e : fs::recursive_directory_iterator(out)) EXPECT_NE(e.path().extension(), ".part");
}

// The last column of stats.csv's rows after frame 0.
std::vector<double> lastColumn(const std::string& statsPath) {
  std::ifstream stats(statsPath);
  std::string row;
  std::getline(stats, row);  // header
  std::getline(stats, row);  // frame 0
  std::vector<double> values;
  while (std::getline(stats, row)) values.push_back(std::stod(row.substr(row.rfind(',') + 1)));
  return values;
}

TEST(Cli, StatsCountThePartsOfTheSteps) {
  const std::string scene = writeScene("tiny.json", kTiny);
  const std::string wcsph = freshDir("tiny-wcsph"), dfsph = freshDir("tiny-dfsph");
  Outcome r = runProgram("run " + scene + " --out " + wcsph + " --quiet --steps 20");
  ASSERT_EQ(r.status, 0) << r.output;
  for (double parts : lastColumn(wcsph + "/stats.csv")) EXPECT_EQ(parts, 1.0);
  // DFSPH at 5 ms steps, two per frame: the explicit viscosity (eta 0.05, h 0.02 m) allows h^2 /
  // (4 eta) = 2 ms at most. The equilibrium model's parts keep within it, so every step takes at
  // least three; the dynamic model takes the viscous force in sub-steps within a part, so the
  // viscosity does not set its parts (the fluid, falling from rest, moves less than cfl s in 5 ms).
  const std::string dfsphRun = " --quiet --set model.pressure=dfsph --set time.cfl=null --set time.step=0.005 "
                               "--set time.end=0.05 --set time.frame_rate=100";
  r = runProgram("run " + scene + " --out " + dfsph + dfsphRun + " --set model.type=equilibrium");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<double> parts = lastColumn(dfsph + "/stats.csv");
  EXPECT_EQ(parts.size(), 5u);
  for (double p : parts) EXPECT_GE(p, 3.0);
  const std::string dynamic = freshDir("tiny-dfsph-dynamic");
  r = runProgram("run " + scene + " --out " + dynamic + dfsphRun);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<double> dynamicParts = lastColumn(dynamic + "/stats.csv");
  EXPECT_EQ(dynamicParts.size(), 5u);
  for (double p : dynamicParts) EXPECT_LT(p, 3.0);
}

TEST(Cli, OverridesAndStepLimitsApply) {
  const std::string scene = writeScene("tiny.json", kTiny), out = freshDir("tiny-set");
  const Outcome r = runProgram("run " + scene + " --out " + out +
                               " --quiet --steps 3 --threads 1 --set model.drag.integration=implicit");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream summaryFile(out + "/summary.json");
  const Json summary = Json::parse(summaryFile);
  EXPECT_EQ(summary["steps"], 3);
  EXPECT_EQ(summary["threads"], 1);
  EXPECT_EQ(summary["parameters"]["model"]["drag"]["integration"], "implicit");
}

TEST(Cli, BadInputExitsWithStatusTwoAndWritesNothing) {
  const std::string out = freshDir("bad-out");
  Json doc = Json::parse(kTiny);
  doc["phases"][0]["density"] = -5;
  const Outcome bad = runProgram("run " + writeScene("bad.json", doc.dump()) + " --out " + out);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("phases[0].density: must be > 0"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(out));

  const Outcome missing = runProgram("run /nonexistent.json --out " + out);
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find("/nonexistent.json: cannot open the scene file"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));

  const Outcome badSet =
      runProgram("run " + writeScene("tiny.json", kTiny) + " --out " + out + " --set model.drag.integration=fast");
  EXPECT_EQ(badSet.status, 2);
  EXPECT_NE(badSet.output.find("model.drag.integration: unknown value \"fast\""), std::string::npos);
  EXPECT_FALSE(fs::exists(out));

  Json inWall = Json::parse(kTiny);
  inWall["walls"].push_back({{"type", "solid_box"}, {"min", {0.02, 0.0, 0.02}}, {"max", {0.05, 0.03, 0.05}}});
  const Outcome overlap = runProgram("run " + writeScene("overlap.json", inWall.dump()) + " --out " + out);
  EXPECT_EQ(overlap.status, 2);
  EXPECT_NE(overlap.output.find("fluid[0]: fluid starts inside walls[1]"), std::string::npos) << overlap.output;
  EXPECT_FALSE(fs::exists(out));

  const Outcome badOption = runProgram("run " + writeScene("tiny.json", kTiny) + " --out " + out + " --frobnicate");
  EXPECT_EQ(badOption.status, 2);
}

TEST(Cli, ABlowUpExitsWithStatusThreeAndKeepsTheFramesBefore) {
  // A time step 30 times too large diverges within a few frames.
  Json doc = Json::parse(kTiny);
  doc["time"] = {{"step", 3e-3}, {"end", 0.3}, {"frame_rate", 300}};
  const std::string out = freshDir("blowup-out");
  const Outcome r = runProgram("run " + writeScene("blowup.json", doc.dump()) + " --out " + out);
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("blew up at step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particle"), std::string::npos);
  std::ifstream summaryFile(out + "/summary.json");
  const Json summary = Json::parse(summaryFile);
  EXPECT_EQ(summary["status"], "blew up");
  EXPECT_TRUE(fs::exists(out + "/frames/frame_00000.ply"));
  // Every frame written is complete and finite: the frames stop before the blow-up.
  std::ifstream stats(out + "/stats.csv");
  std::string line;
  std::getline(stats, line);
  while (std::getline(stats, line)) EXPECT_EQ(line.find("nan"), std::string::npos) << line;
}

TEST(Cli, CheckPrintsTheResolvedScene) {
  const Outcome r = runProgram("check " + writeScene("tiny.json", kTiny));
  ASSERT_EQ(r.status, 0) << r.output;
  const Json resolved = Json::parse(r.output);
  EXPECT_EQ(resolved["model"]["transport"]["max_iterations"], 2);
}

TEST(Cli, BenchWholeRunsTheSceneToItsEndAndReportsMeans) {
  const std::string scene = writeScene("tiny.json", kTiny);
  const Outcome r = runProgram("bench --whole " + scene + " --end-time 0.005 --threads 1 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const Json row = Json::parse(r.output);
  EXPECT_EQ(row["case"], "tiny");
  EXPECT_EQ(row["status"], "completed");
  // 0.005 s at 0.1 ms: 50 steps, every one of them in the means.
  EXPECT_EQ(row["steps"], 50);
  EXPECT_NEAR(row["simulated_s"].get<double>(), 0.005, 1e-12);
  double stages = 0;
  for (const char* stage : {"neighbors_ms", "density_ms", "momentum_ms", "transport_ms"}) {
    EXPECT_GT(row[stage].get<double>(), 0.0) << stage;
    stages += row[stage].get<double>();
  }
  // The stages are parts of the step; the wall time holds the steps and the frames' diagnostics.
  EXPECT_LE(stages, row["ms_per_step"].get<double>() * (1 + 1e-9));
  EXPECT_GE(row["wall_s"].get<double>(), 50 * row["ms_per_step"].get<double>() * 1e-3 * (1 - 1e-9));
  EXPECT_NEAR(row["wall_s_per_simulated_s"].get<double>(), row["wall_s"].get<double>() / 0.005,
              1e-9 * row["wall_s_per_simulated_s"].get<double>());
  EXPECT_LT(row["max_volume_rel_error"].get<double>(), 1e-5);
  // At least the fields' state: positions, two fractions, two phase velocities and the mixture's.
  EXPECT_GT(row["peak_solver_bytes_per_particle"].get<double>(), 12.0 + 8 + 24 + 12);

  // With DFSPH: the parts, and the bounds that set them, which add up to the parts. The tiny tank
  // at rest in steps of 10 ms and parts of at most 2 ms: max_part sets them.
  const Outcome dfsph = runProgram("bench --whole " + scene +
                                   " --end-time 0.02 --threads 1 --json --set model.pressure=dfsph --set time.cfl=null"
                                   " --set time.step=0.01 --set model.incompressible.max_part=0.002");
  ASSERT_EQ(dfsph.status, 0) << dfsph.output;
  const Json parts = Json::parse(dfsph.output);
  EXPECT_EQ(parts["pressure"], "dfsph");
  EXPECT_EQ(parts["parts"], 10);
  std::uint64_t setBy = 0;
  for (const char* bound : {"step", "max_part", "velocity", "drift", "viscosity"})
    setBy += parts["parts_set_by"][bound].get<std::uint64_t>();
  EXPECT_EQ(setBy, 10u);
  EXPECT_EQ(parts["parts_set_by"]["max_part"], 10);

  // --end-time belongs to whole runs.
  const Outcome bad = runProgram("bench " + scene + " --end-time 0.005");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--end-time"), std::string::npos) << bad.output;
}

TEST(Cli, Table1FullRunsEveryCaseToTheEndTime) {
  const std::string out = freshDir("table1-full");
  const Outcome r = runProgram("experiment table1 --quick --full --end-time 0.002 --threads 1 --quiet --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream csv(out + "/table1_full.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_NE(header.find("wall_s_per_simulated_s"), std::string::npos) << header;
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 7);  // transport (lambda, none, old), unmixing (dynamic, equilibrium), fast mixing (still, stirred)
  std::ifstream report(out + "/report.md");
  const std::string text((std::istreambuf_iterator<char>(report)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("over whole runs"), std::string::npos);
  EXPECT_EQ(text.find("blew up"), std::string::npos) << text;
}

TEST(Cli, BenchPrintsOneRowWithMemoryByPart) {
  const Outcome r = runProgram("bench " + writeScene("tiny.json", kTiny) + " --steps 3 --warmup 1 --threads 1 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const Json row = Json::parse(r.output);
  EXPECT_EQ(row["case"], "tiny");
  EXPECT_EQ(row["steps"], 3);
  for (const char* stage : {"neighbors_ms", "density_ms", "momentum_ms", "transport_ms"})
    EXPECT_GT(row[stage].get<double>(), 0.0) << stage;
  // The parts add up to the solver's total, and each holds something.
  double sum = 0;
  for (const char* part : {"fields", "fluid_neighbors", "walls", "transport", "sort"}) {
    const double b = row["solver_bytes_per_particle_by_part"][part].get<double>();
    EXPECT_GT(b, 0.0) << part;
    sum += b;
  }
  EXPECT_NEAR(sum, row["solver_bytes_per_particle"].get<double>(), 1e-9 * sum);
  // Two phases: x, u, rho_m, id, rho, p (one each), two fractions and phase velocities, the
  // force, the next fractions and the transport's records (x and alpha_0): 108 bytes of fields
  // per particle in float.
  if (row["precision"] == "float") {
    EXPECT_DOUBLE_EQ(row["solver_bytes_per_particle_by_part"]["fields"].get<double>(), 108.0);
  }
}
