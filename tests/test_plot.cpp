// mixsph plot as a user runs it: PNGs of the requested size from the stats.csv of one run or
// of several in one plot, and bad input answered with exit status 2 before anything is drawn.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "io/stats_reader.hpp"
#include "scene/schema.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using mixsph::schema::Json;

namespace {

// 40 steps at 1000 frames/s: frame 0 and four more, in well under a second.
const char* kTiny = R"({
  "name": "plot_tiny",
  "phases": [ {"name": "light_phase", "density": 500}, {"name": "heavy", "density": 1000} ],
  "particles": {"spacing": 0.01},
  "time": {"step": 1e-4, "end": 0.004, "frame_rate": 1000},
  "model": {"drag": {"coefficient": 10, "integration": "explicit"}},
  "domain": {"min": [0, 0, 0], "max": [0.06, 0.1, 0.06]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.06, 0.04, 0.06], "fractions": [0.5, 0.5]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.06, 0.1, 0.06], "open": []} ]
})";

const char* kPlots[] = {"volume_error.png", "density_error.png", "step_time.png", "energy.png"};

using mixsph::test::Outcome;
using mixsph::test::runProgram;

std::string ownPath(const std::string& name) {
  return mixsph::test::testPath(name);
}

// The test's folder `name`, not there yet.
std::string freshDir(const std::string& name) {
  const std::string dir = ownPath(name);
  fs::remove_all(dir);
  return dir;
}

// A finished tiny run of `scene` with the transport correction `correction`, in the test's folder `dir`.
std::string tinyRun(const std::string& dir, const std::string& correction = "lambda",
                    const std::string& scene = kTiny) {
  const std::string out = freshDir(dir), sceneFile = ownPath("scene.json");
  std::ofstream(sceneFile) << scene;
  const Outcome r =
      runProgram("run '" + sceneFile + "' --out '" + out + "' --quiet --set model.transport.correction=" + correction);
  EXPECT_EQ(r.status, 0) << r.output;
  return out;
}

// Width and height from a PNG's IHDR chunk (big-endian at bytes 16..23); {0, 0} if not a PNG.
std::pair<std::uint32_t, std::uint32_t> pngSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[24] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(signature, signature + 8, head) || std::string(head + 12, head + 16) != "IHDR") return {};
  auto be32 = [&](int at) {
    return std::uint32_t(head[at]) << 24 | std::uint32_t(head[at + 1]) << 16 | std::uint32_t(head[at + 2]) << 8 |
           std::uint32_t(head[at + 3]);
  };
  return {be32(16), be32(20)};
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(Plot, OneRunGivesPngsOfTheRequestedSizeInItsPlotsFolder) {
  const std::string run = tinyRun("lambda");
  const Outcome r = runProgram("plot '" + run + "' --size 640x400");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* name : kPlots) {
    const std::string png = run + "/plots/" + name;
    EXPECT_GT(fs::exists(png) ? fs::file_size(png) : 0, 1000u) << png;
    EXPECT_EQ(pngSize(png), std::make_pair(640u, 400u)) << png;
    EXPECT_FALSE(fs::exists(png + ".gp") || fs::exists(png + ".log")) << png;
  }
  // One run: its phases are the series, by their names in scene.json.
  EXPECT_NE(r.output.find("volume_error.png (light_phase, heavy)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("density_error.png (max, mean)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("energy.png (kinetic, potential, total)"), std::string::npos) << r.output;
}

TEST(Plot, SeveralRunsAreDrawnTogetherEachNamedByItsFolder) {
  const std::string lambda = tinyRun("lambda"), none = tinyRun("none", "none");
  const std::string single = freshDir("single"), both = freshDir("both");
  ASSERT_EQ(runProgram("plot '" + lambda + "' --out '" + single + "'").status, 0);
  // A folder given with a trailing '/' is named all the same.
  const Outcome r = runProgram("plot '" + lambda + "' '" + none + "/' --out '" + both + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("volume_error.png (lambda: light_phase, lambda: heavy, none: light_phase, none: heavy)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("step_time.png (lambda: step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("none: transport)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("energy.png (lambda: kinetic, lambda: potential, lambda: total, none: kinetic"),
            std::string::npos)
      << r.output;
  for (const char* name : kPlots) {
    EXPECT_EQ(pngSize(both + "/" + name), std::make_pair(960u, 600u)) << name;  // the default size
    // The second run's lines (and legend entries) change the picture.
    EXPECT_NE(fileBytes(both + "/" + name), fileBytes(single + "/" + name)) << name;
  }
  EXPECT_FALSE(fs::exists(lambda + "/plots"));
}

TEST(Plot, RunsInSameNamedFoldersAreNamedByTheirScenes) {
  Json other = Json::parse(kTiny);
  other["name"] = "other_scene";
  const std::string a = tinyRun("a/run"), b = tinyRun("b/run", "lambda", other.dump());
  const Outcome r = runProgram("plot '" + a + "' '" + b + "' --out '" + freshDir("plots") + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("(plot_tiny: max, plot_tiny: mean, other_scene: max, other_scene: mean)"), std::string::npos)
      << r.output;
}

// A run recorded before stats.csv had the energy columns: its other plots are drawn, the energy
// plot only with the runs that have them.
TEST(Plot, RunsWithoutEnergyColumnsAreLeftOutOfTheEnergyPlot) {
  const std::string run = tinyRun("lambda"), old = freshDir("old");
  fs::create_directories(old);
  std::istringstream in(fileBytes(run + "/stats.csv"));
  std::ofstream stats(old + "/stats.csv");
  for (std::string line; std::getline(in, line);) {  // columns 9 and 10 are kinetic_energy, potential_energy
    std::size_t at = 0;
    for (int c = 0; c < 8; ++c) at = line.find(',', at) + 1;
    line.erase(at, line.find(',', line.find(',', at) + 1) + 1 - at);
    stats << line << "\n";
  }
  stats.close();
  ASSERT_FALSE(mixsph::StatsTable::read(old + "/stats.csv").has("kinetic_energy"));
  const std::string alone = freshDir("alone"), both = freshDir("both");
  const Outcome r = runProgram("plot '" + old + "' --out '" + alone + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("energy.png not drawn: no run has the kinetic_energy and potential_energy columns"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(alone + "/energy.png"));
  EXPECT_TRUE(fs::exists(alone + "/volume_error.png"));
  const Outcome r2 = runProgram("plot '" + old + "' '" + run + "' --out '" + both + "'");
  ASSERT_EQ(r2.status, 0) << r2.output;
  EXPECT_NE(r2.output.find("energy.png (lambda: kinetic, lambda: potential, lambda: total)"), std::string::npos)
      << r2.output;
}

TEST(Plot, BadInputIsExitTwoAndDrawsNothing) {
  const std::string run = tinyRun("run");
  const std::string out = freshDir("plots");
  const std::string stats = fileBytes(run + "/stats.csv");

  const Outcome missing = runProgram("plot '" + freshDir("no-such-run") + "' --out '" + out + "'");
  EXPECT_EQ(missing.status, 2) << missing.output;
  EXPECT_NE(missing.output.find("no-such-run/stats.csv: no such file"), std::string::npos) << missing.output;

  const std::string broken = freshDir("broken");
  fs::create_directories(broken);
  std::ofstream(broken + "/stats.csv") << "frame,step,time\n0,0,0\n1,10,0.001\n";
  const Outcome malformed = runProgram("plot '" + run + "' '" + broken + "' --out '" + out + "'");
  EXPECT_EQ(malformed.status, 2) << malformed.output;
  EXPECT_NE(malformed.output.find("broken/stats.csv: no column \"mean_density_error\""), std::string::npos)
      << malformed.output;

  // Line 7 cut short is an error; only a cut last line is taken for a run killed mid-write.
  std::ofstream(broken + "/stats.csv") << stats << "5,50,0.005,1\n7,70\n";
  const Outcome ragged = runProgram("plot '" + broken + "' --out '" + out + "'");
  EXPECT_EQ(ragged.status, 2) << ragged.output;
  EXPECT_NE(ragged.output.find("broken/stats.csv:7: 4 values, expected"), std::string::npos) << ragged.output;

  std::ofstream(broken + "/stats.csv") << stats.substr(0, stats.find('\n') + 1);
  const Outcome headerOnly = runProgram("plot '" + broken + "' --out '" + out + "'");
  EXPECT_EQ(headerOnly.status, 2) << headerOnly.output;
  EXPECT_NE(headerOnly.output.find("broken/stats.csv: 0 frames; a plot needs at least two"), std::string::npos)
      << headerOnly.output;

  const Outcome noOut = runProgram("plot '" + run + "' '" + run + "'");
  EXPECT_EQ(noOut.status, 2) << noOut.output;
  EXPECT_NE(noOut.output.find("--out"), std::string::npos) << noOut.output;

  const Outcome size = runProgram("plot '" + run + "' --out '" + out + "' --size 640by400");
  EXPECT_EQ(size.status, 2) << size.output;
  EXPECT_NE(size.output.find("--size 640by400: expected WIDTHxHEIGHT"), std::string::npos) << size.output;

  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(run + "/plots"));
}

TEST(Plot, WithoutGnuplotSaysHowToInstallIt) {
  const std::string run = tinyRun("run");
  const std::string out = freshDir("plots");
  // A PATH without gnuplot; the program itself is named by its full path.
  const Outcome r = runProgram("plot '" + run + "' --out '" + out + "'", "PATH=/nonexistent");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("apt-get install gnuplot-nox"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(StatsTable, ReadsColumnsAndToleratesACutLastRow) {
  const auto t = mixsph::StatsTable::parse("a,b\r\n1,2\r\n3,nan\r\n4", "test.csv");
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.column("a")[1], 3);
  EXPECT_TRUE(std::isnan(t.column("b")[1]));
  EXPECT_EQ(t.index("b"), 1u);
  EXPECT_THROW(t.index("c"), mixsph::InputError);
  EXPECT_THROW(mixsph::StatsTable::parse("", "empty.csv"), mixsph::InputError);
}
