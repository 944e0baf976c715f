// VTK XML frames and their .pvd collection, read back by VTK itself (tests/vtu_readback.py
// with Debian's python3-vtk9): every value equal to the solver's, in particle-id order; and
// the formats of a run (output.formats, `mixsph run --format`).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <regex>
#include <sstream>

#include "io/pvd_writer.hpp"
#include "io/simulation.hpp"
#include "io/vtu_writer.hpp"
#include "scene/schema.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace mixsph;
using schema::Json;

namespace {

// Three phases, one with a name that needs escaping in XML; a falling blob so that the
// velocities differ per phase.
const char* kScene = R"({
  "name": "vtu",
  "phases": [ {"name": "light", "density": 500}, {"name": "mid", "density": 800},
              {"name": "heavy <&\"x\">", "density": 1000} ],
  "particles": {"spacing": 0.01},
  "time": {"step": 1e-4, "end": 0.02, "frame_rate": 100},
  "model": {"drag": {"coefficient": 1, "integration": "explicit"}, "diffusion": 0.001},
  "domain": {"min": [0, 0, 0], "max": [0.1, 0.15, 0.1]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.1, 0.05, 0.1], "fractions": [0.2, 0.3, 0.5]},
             {"type": "box", "min": [0.02, 0.06, 0.02], "max": [0.08, 0.1, 0.08], "fractions": [1, 0, 0],
              "velocity": [0, -1, 0]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.1, 0.15, 0.1], "open": []} ]
})";

std::string freshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

using test::Outcome;
using test::runProgram;

std::string writeScene(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// Runs tests/vtu_readback.py; returns its exit status and output.
std::pair<int, std::string> readBack(const std::string& mode, const std::string& file, const Json& reference) {
  const std::string ref = file + ".reference.json", log = file + ".log";
  std::ofstream(ref) << reference.dump();
  const std::string cmd = "/usr/bin/python3 " + test::sourceDir() + "/tests/vtu_readback.py " + mode + " '" + file +
                          "' '" + ref + "' > '" + log + "' 2>&1";
  const int raw = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, s.str()};
}

// The values a frame of `solver` should hold, as float32 / uint32 widened to double (exact),
// particles in id order.
Json frameReference(const MixtureSolver& s) {
  const FieldStore& st = s.store();
  const FluidFields& f = s.fields();
  const Index n = s.particleCount(), K = s.phases().count();
  const auto id = st.get(f.id);
  std::vector<Index> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return id[a] < id[b]; });

  const auto x = st.get(f.x);
  const auto u = st.get(f.u);
  const auto uk = st.get(f.uk);
  const auto alpha = st.get(f.alpha);
  const auto rho = st.get(f.rho);
  const auto p = st.get(f.p);
  auto vectors = [&](auto get) {
    Json v = Json::array();
    for (Index i : order)
      for (int c = 0; c < 3; ++c) v.push_back(double(float(get(i)[c])));
    return v;
  };
  auto scalars = [&](auto get) {
    Json v = Json::array();
    for (Index i : order) v.push_back(double(float(get(i))));
    return v;
  };
  Json arrays;
  arrays["velocity"] = {{"type", "Float32"}, {"components", 3}, {"values", vectors([&](Index i) { return u[i]; })}};
  arrays["density"] = {{"type", "Float32"}, {"components", 1}, {"values", scalars([&](Index i) { return rho[i]; })}};
  arrays["pressure"] = {{"type", "Float32"}, {"components", 1}, {"values", scalars([&](Index i) { return p[i]; })}};
  Json ids = Json::array();
  for (Index i : order) ids.push_back(id[i]);
  arrays["id"] = {{"type", "UInt32"}, {"components", 1}, {"values", ids}};
  for (Index k = 0; k < K; ++k) {
    const std::string& name = s.phases()[k].name;
    arrays["alpha_" + name] = {
        {"type", "Float32"}, {"components", 1}, {"values", scalars([&](Index i) { return alpha[i * K + k]; })}};
    arrays["velocity_" + name] = {
        {"type", "Float32"}, {"components", 3}, {"values", vectors([&](Index i) { return uk[i * K + k]; })}};
  }
  return {
      {"points", n}, {"time", s.time()}, {"coordinates", vectors([&](Index i) { return x[i]; })}, {"arrays", arrays}};
}

}  // namespace

TEST(Vtu, VtkReadsBackThePointsAndEveryArrayExactlyInIdOrder) {
  Simulation sim(test::sceneFromJson(kScene), "vtu");
  for (int n = 0; n < 20; ++n) sim.solver().step();
  const std::string file = freshDir("vtu-frame") + "/frame_00001.vtu";
  writeVtu(sim.solver(), file);
  const auto [status, output] = readBack("vtu", file, frameReference(sim.solver()));
  EXPECT_EQ(status, 0) << output;
}

TEST(Vtu, ReadBackNoticesAWrongValue) {
  // The check itself must be able to fail: a reference off by one float step in one value.
  Simulation sim(test::sceneFromJson(kScene), "vtu");
  sim.solver().step();
  const std::string file = freshDir("vtu-wrong") + "/frame.vtu";
  writeVtu(sim.solver(), file);
  Json ref = frameReference(sim.solver());
  double& v = ref["arrays"]["density"]["values"][7].get_ref<double&>();
  v = double(std::nextafter(float(v), 1e9f));
  const auto [status, output] = readBack("vtu", file, ref);
  EXPECT_EQ(status, 1) << output;
  EXPECT_NE(output.find("density[7][0]"), std::string::npos) << output;
}

TEST(Vtu, IsTheSameForAnyThreadCount) {
  std::string frames[2];
  for (int t = 0; t < 2; ++t) {
    Simulation sim(test::sceneFromJson(kScene), "vtu", ExecutionPolicy{t + 1});
    for (int n = 0; n < 20; ++n) sim.solver().step();
    frames[t] = encodeVtu(sim.solver());
  }
  EXPECT_TRUE(frames[0] == frames[1]);
}

TEST(Pvd, ListsTheFramesWrittenSoFarWithExactTimes) {
  const std::string dir = freshDir("vtu-series");
  fs::create_directories(dir + "/frames");
  std::ofstream(dir + "/frames.pvd") << "left by an earlier run";
  Simulation sim(test::sceneFromJson(kScene), "vtu");
  PvdWriter pvd(dir + "/frames.pvd");

  auto listed = [&] {
    std::ifstream in(dir + "/frames.pvd");
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    std::vector<std::pair<double, std::string>> found;
    const std::regex dataset(R"re(<DataSet timestep="([^"]*)" group="" part="0" file="([^"]*)"/>)re");
    for (auto m = std::sregex_iterator(s.begin(), s.end(), dataset); m != std::sregex_iterator(); ++m)
      found.emplace_back(std::stod((*m)[1]), (*m)[2]);
    return found;
  };
  EXPECT_TRUE(listed().empty());

  std::vector<std::pair<double, std::string>> expected;
  Json datasets = Json::array();
  for (int frame = 0; frame < 3; ++frame) {
    if (frame > 0)
      for (int n = 0; n < 7; ++n) sim.solver().step();  // 7e-4 s: a time with no short decimal
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%05d.vtu", frame);
    writeVtu(sim.solver(), dir + "/" + name);
    pvd.add(sim.solver().time(), name);
    expected.emplace_back(sim.solver().time(), name);
    // Rewritten after each frame: a run stopped here still opens with what it wrote.
    EXPECT_EQ(listed(), expected);
    datasets.push_back({{"timestep", sim.solver().time()}, {"file", name}, {"points", sim.solver().particleCount()}});
  }
  ASSERT_EQ(pvd.entries().size(), 3u);
  EXPECT_EQ(pvd.entries()[2].time, sim.solver().time());
  EXPECT_FALSE(fs::exists(dir + "/frames.pvd.part"));

  const auto [status, output] = readBack("pvd", dir + "/frames.pvd", {{"datasets", datasets}});
  EXPECT_EQ(status, 0) << output;
}

TEST(Pvd, EscapesFileNames) {
  const std::string text = PvdWriter::encode({{0.5, "a&b/\"c\".vtu"}});
  EXPECT_NE(text.find("timestep=\"0.5\""), std::string::npos) << text;
  EXPECT_NE(text.find("file=\"a&amp;b/&quot;c&quot;.vtu\""), std::string::npos) << text;
}

TEST(RunFormats, PlyAndVtuFromTheCommandLineWriteBothAndTheSeries) {
  // The scene asks for ply only; --format replaces its list.
  const std::string scene = writeScene("vtu-run.json", kScene);
  const std::string out = freshDir("vtu-run");
  const Outcome r = runProgram("run '" + scene + "' --out '" + out + "' --format ply,vtu --quiet");
  ASSERT_EQ(r.status, 0) << r.output;

  // The same run in process gives the times and particle counts the series must list.
  Simulation sim(test::sceneFromJson(kScene), "vtu");
  Json datasets = Json::array();
  sim.run({}, nullptr, nullptr, [&](const FrameRecord& record) {
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%05llu.vtu", static_cast<unsigned long long>(record.frame));
    datasets.push_back({{"timestep", record.time}, {"file", name}, {"points", record.fluidCount}});
  });
  ASSERT_EQ(datasets.size(), 3u);  // 0.02 s at 100 frames/s: frame 0 and two more
  for (const Json& d : datasets) {
    const std::string vtu = out + "/" + d["file"].get<std::string>();
    EXPECT_TRUE(fs::exists(vtu)) << vtu;
    EXPECT_TRUE(fs::exists(vtu.substr(0, vtu.size() - 3) + "ply")) << vtu;
  }
  EXPECT_EQ(Json::parse(std::ifstream(out + "/scene.json"))["output"]["formats"], Json({"ply", "vtu"}));
  const auto [status, output] = readBack("pvd", out + "/frames.pvd", {{"datasets", datasets}});
  EXPECT_EQ(status, 0) << output;
}

TEST(RunFormats, AnUnknownFormatIsBadInputAndWritesNothing) {
  const std::string scene = writeScene("vtu-bad.json", kScene);
  const std::string out = freshDir("vtu-bad");
  fs::remove_all(out);
  const Outcome r = runProgram("run '" + scene + "' --out '" + out + "' --format ply,vtk --quiet");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("output.formats[1]: unknown format \"vtk\"; valid: ply, vtu"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));

  Json doc = Json::parse(kScene);
  doc["output"]["formats"] = {"vtu", "vtu"};
  const Outcome twice = runProgram("run '" + writeScene("vtu-twice.json", doc.dump()) + "' --out '" + out + "'");
  EXPECT_EQ(twice.status, 2) << twice.output;
  EXPECT_NE(twice.output.find("output.formats[1]: \"vtu\" is listed twice"), std::string::npos) << twice.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RunFormats, ARunWithoutVtuLeavesNoSeriesOfAnEarlierRun) {
  // An earlier run's frames.pvd would list frames this run has removed.
  const std::string scene = writeScene("vtu-rerun.json", kScene);
  const std::string out = freshDir("vtu-rerun");
  ASSERT_EQ(runProgram("run '" + scene + "' --out '" + out + "' --format vtu --steps 5 --quiet").status, 0);
  ASSERT_TRUE(fs::exists(out + "/frames.pvd"));
  ASSERT_EQ(runProgram("run '" + scene + "' --out '" + out + "' --steps 5 --quiet").status, 0);
  EXPECT_FALSE(fs::exists(out + "/frames.pvd"));
  EXPECT_FALSE(fs::exists(out + "/frames/frame_00000.vtu"));
  EXPECT_TRUE(fs::exists(out + "/frames/frame_00000.ply"));
}
