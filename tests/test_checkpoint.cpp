// Runs that survive (issue 15): checkpoints and resume bit for bit, interruption by signal, one
// writer per folder, outputs that cannot be written. The program is run as a user runs it.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "core/byte_stream.hpp"
#include "io/checkpoint.hpp"
#include "io/run_lock.hpp"
#include "particles/field_store.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace mixsph {
namespace {

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeFile(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// The frames of a run folder by name, with their bytes.
std::map<std::string, std::string> frames(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir / "frames")) out[e.path().filename().string()] = readFile(e.path());
  return out;
}

// stats.csv without the wall-clock columns (ms_*), which no two runs share.
std::vector<std::string> statsWithoutTimes(const fs::path& dir) {
  std::ifstream in(dir / "stats.csv");
  std::string line;
  std::vector<bool> keep;
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (keep.empty())
      for (const std::string& c : cells) keep.push_back(c.rfind("ms_", 0) != 0);
    std::string row;
    for (std::size_t c = 0; c < cells.size(); ++c)
      if (c < keep.size() && keep[c]) row += cells[c] + ",";
    rows.push_back(row);
  }
  return rows;
}

// Two runs wrote the same: every frame byte for byte, every stats row but for its timings.
void expectSameRun(const fs::path& a, const fs::path& b) {
  const auto fa = frames(a), fb = frames(b);
  ASSERT_EQ(fa.size(), fb.size());
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name << " differs";
  }
  EXPECT_EQ(statsWithoutTimes(a), statsWithoutTimes(b));
  if (fs::exists(a / "frames.pvd")) {
    EXPECT_EQ(readFile(a / "frames.pvd"), readFile(b / "frames.pvd"));
  }
}

schema::Json summaryOf(const fs::path& dir) { return schema::Json::parse(readFile(dir / "summary.json")); }

double timeStepOf(const std::string& scene) { return test::sceneFile(scene).solver.timeStep; }

// A run folder's path in the test's own folder, emptied.
fs::path freshDir(const std::string& name) {
  const fs::path p = test::testPath(name);
  fs::remove_all(p);
  return p;
}

// The program started in the background (its output to `log`); returns its pid.
pid_t startProgram(const std::string& args, const std::string& log) {
  const std::string command = "exec " + test::binary() + " " + args + " > '" + log + "' 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

int waitExit(pid_t pid) {
  int raw = 0;
  waitpid(pid, &raw, 0);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

bool waitForFile(const fs::path& p, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!fs::exists(p)) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// The scenes whose state covers every kind: fluid poured by an emitter with controls (attract,
// filter with control particles), particles held by a prescribed velocity (lists kept from step
// to step), a moving wall.
struct Case {
  const char* scene;
  int steps, every, frameSteps;
};
const Case kCases[] = {
    {"scenes/filtration_small.json", 90, 35, 6},
    {"scenes/bunny_transport_small.json", 60, 25, 5},
    {"scenes/fast_mixing_stirred_small.json", 60, 25, 5},
};

class ResumeTest : public ::testing::TestWithParam<Case> {};

std::string runArgs(const Case& c, const fs::path& out, int threads) {
  const double dt = timeStepOf(c.scene);
  char args[512];
  std::snprintf(args, sizeof args,
                "run %s/%s -o '%s' --steps %d --threads %d -q --format ply,vtu --checkpoint-every %.17g "
                "--set time.frame_rate=%.17g",
                test::sourceDir().c_str(), c.scene, out.c_str(), c.steps, threads, (c.every + 0.3) * dt,
                1.0 / (c.frameSteps * dt));
  return args;
}

TEST_P(ResumeTest, FromEitherCheckpointOnOneOrTwoThreadsTheRunGoesOnBitForBit) {
  const Case c = GetParam();
  const fs::path whole = freshDir("whole");
  const auto a = test::runProgram(runArgs(c, whole, 1));
  ASSERT_EQ(a.status, 0) << a.output;
  // The newest two checkpoints are kept: steps 2 every and every.
  const std::vector<std::string> kept = checkpointFiles(whole.string());
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_NE(kept[0].find(std::to_string(2 * c.every)), std::string::npos) << kept[0];

  // From the newest, on two threads: the frames and rows after it are written again.
  const fs::path newest = freshDir("newest");
  fs::copy(whole, newest, fs::copy_options::recursive);
  const auto b = test::runProgram("run --resume '" + newest.string() + "' --threads 2");
  ASSERT_EQ(b.status, 0) << b.output;
  EXPECT_NE(b.output.find("resuming at step " + std::to_string(2 * c.every)), std::string::npos) << b.output;
  expectSameRun(whole, newest);
  EXPECT_EQ(summaryOf(newest)["status"], "completed");
  EXPECT_EQ(summaryOf(newest)["steps"], c.steps);

  // From the older (the newest removed), on one thread.
  const fs::path older = freshDir("older");
  fs::copy(whole, older, fs::copy_options::recursive);
  fs::remove(fs::path(older) / "checkpoints" / fs::path(kept[0]).filename());
  const auto d = test::runProgram("run --resume '" + older.string() + "' --threads 1");
  ASSERT_EQ(d.status, 0) << d.output;
  EXPECT_NE(d.output.find("resuming at step " + std::to_string(c.every)), std::string::npos) << d.output;
  expectSameRun(whole, older);
}

std::string caseName(const ::testing::TestParamInfo<Case>& c) { return fs::path(c.param.scene).stem().string(); }
INSTANTIATE_TEST_SUITE_P(Scenes, ResumeTest, ::testing::ValuesIn(kCases), caseName);

TEST(Interrupt, SigintCheckpointsTheStepReachedAndResumeFinishesTheSameRun) {
  const Case c{"scenes/filtration_small.json", 400, 0, 20};
  const fs::path whole = freshDir("whole"), cut = freshDir("cut");
  const double dt = timeStepOf(c.scene);
  char common[256];
  std::snprintf(common, sizeof common, " --steps %d --threads 2 -q --set time.frame_rate=%.17g", c.steps,
                1.0 / (c.frameSteps * dt));
  const std::string scene = test::sourceDir() + "/" + c.scene;
  ASSERT_EQ(test::runProgram("run " + scene + " -o '" + whole.string() + "'" + common).status, 0);

  const pid_t pid = startProgram("run " + scene + " -o '" + cut.string() + "'" + common, test::testPath("cut.log"));
  ASSERT_TRUE(waitForFile(cut / "frames" / "frame_00003.ply", 120));
  kill(pid, SIGINT);
  EXPECT_EQ(waitExit(pid), 130) << readFile(test::testPath("cut.log"));
  const schema::Json s = summaryOf(cut);
  EXPECT_EQ(s["status"], "interrupted");
  const std::uint64_t reached = s["steps"];
  EXPECT_GT(reached, 0u);
  EXPECT_LT(reached, std::uint64_t(c.steps)) << "the run ended before the signal: lengthen it";
  EXPECT_NEAR(double(s["simulated_time_s"]), double(reached) * dt, 1e-9);
  EXPECT_EQ(checkpointFiles(cut.string()).size(), 1u);
  EXPECT_NE(readFile(test::testPath("cut.log")).find("--resume"), std::string::npos);

  const auto r = test::runProgram("run --resume '" + cut.string() + "' --threads 1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("resuming at step " + std::to_string(reached)), std::string::npos) << r.output;
  EXPECT_EQ(summaryOf(cut)["status"], "completed");
  expectSameRun(whole, cut);
}

TEST(Interrupt, ASecondSignalEndsAtOnceLeavingOnlyWholeFrames) {
  // SIGTERM, then SIGINT: either signal counts.
  const fs::path out = freshDir("out");
  const std::string scene = test::sourceDir() + "/scenes/filtration_small.json";
  const pid_t pid = startProgram("run " + scene + " -o '" + out.string() +
                                     "' --steps 100000 --threads 2 -q --set time.frame_rate=2000",
                                 test::testPath("run.log"));
  ASSERT_TRUE(waitForFile(out / "frames" / "frame_00004.ply", 120));
  kill(pid, SIGTERM);
  kill(pid, SIGINT);
  EXPECT_EQ(waitExit(pid), 130);
  // Every frame under its name is whole (a half-written one stays a .part file).
  int whole = 0;
  for (const auto& e : fs::directory_iterator(out / "frames")) {
    if (e.path().extension() != ".ply") continue;
    const test::Ply ply = test::decodePly(readFile(e.path()));
    EXPECT_GT(ply.properties.size(), 8u);
    ++whole;
  }
  EXPECT_GE(whole, 5);
}

// A run with one checkpoint (at step 20 of 30), to damage.
fs::path runWithOneCheckpoint(const std::string& name) {
  const fs::path out = freshDir(name);
  const double dt = timeStepOf("scenes/transport_small.json");
  char args[512];
  std::snprintf(args, sizeof args, "run %s/scenes/transport_small.json -o '%s' --steps 30 --threads 2 -q "
                "--checkpoint-every %.17g --set time.frame_rate=%.17g",
                test::sourceDir().c_str(), out.c_str(), 20.2 * dt, 1.0 / (10 * dt));
  const auto r = test::runProgram(args);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(checkpointFiles(out.string()).size(), 1u);
  return out;
}

// Rewrites the checkpoint with one header field changed and a valid checksum.
void rewriteHeader(const std::string& file, const std::function<void(CheckpointHeader&)>& change) {
  CheckpointHeader h;
  // Read it with the expectations it meets, then change what the test asks.
  std::string bytes = readFile(file);
  std::memcpy(&h.version, bytes.data() + 8, 4);
  std::memcpy(&h.realBytes, bytes.data() + 12, 4);
  std::memcpy(&h.phases, bytes.data() + 16, 4);
  std::memcpy(&h.sceneHash, bytes.data() + 20, 4);
  CheckpointHeader read;
  const std::vector<std::byte> payload = readCheckpoint(file, h, read);
  change(read);
  const std::vector<std::byte> out = encodeCheckpoint(read, payload);
  writeFile(file, std::string(reinterpret_cast<const char*>(out.data()), out.size()));
}

struct Damage {
  const char* name;
  std::function<void(const fs::path& dir, const std::string& file)> apply;
  const char* message;
};

class DamagedCheckpoint : public ::testing::TestWithParam<Damage> {};

TEST_P(DamagedCheckpoint, IsRefusedWithExitTwoSayingWhyAndNothingWritten) {
  const Damage& d = GetParam();
  const fs::path out = runWithOneCheckpoint("run");
  const std::string file = checkpointFiles(out.string()).at(0);
  d.apply(out, file);
  const std::string stats = readFile(out / "stats.csv");
  const auto frameCount = frames(out).size();
  const auto r = test::runProgram("run --resume '" + out.string() + "' -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(d.message), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(fs::path(file).filename().string()), std::string::npos) << r.output;
  EXPECT_EQ(readFile(out / "stats.csv"), stats);
  EXPECT_EQ(frames(out).size(), frameCount);
}

const Damage kDamages[] = {
    {"Truncated", [](const fs::path&, const std::string& f) { fs::resize_file(f, fs::file_size(f) / 2); },
     "truncated"},
    {"BadChecksum",
     [](const fs::path&, const std::string& f) {
       std::string b = readFile(f);
       b[b.size() / 2] = char(b[b.size() / 2] ^ 0x10);
       writeFile(f, b);
     },
     "bad checksum"},
    {"AnotherScene",
     [](const fs::path& dir, const std::string&) {
       std::string s = readFile(dir / "scene.json");
       const auto at = s.find("\"name\": \"");
       s.insert(at + 9, "edited ");
       writeFile(dir / "scene.json", s);
     },
     "another scene"},
    {"AnotherPhaseCount", [](const fs::path&, const std::string& f) { rewriteHeader(f, [](auto& h) { h.phases = 3; }); },
     "3 phases, the scene has 2"},
    {"AnotherPrecision",
     [](const fs::path&, const std::string& f) {
       rewriteHeader(f, [](auto& h) { h.realBytes = sizeof(Real) == 4 ? 8 : 4; });
     },
     sizeof(Real) == 4 ? "written by a double build" : "written by a float build"},
    {"NotACheckpoint", [](const fs::path&, const std::string& f) { writeFile(f, "{\"hello\": 1}"); },
     "not a mixsph checkpoint"},
};

std::string damageName(const ::testing::TestParamInfo<Damage>& d) { return d.param.name; }
INSTANTIATE_TEST_SUITE_P(Kinds, DamagedCheckpoint, ::testing::ValuesIn(kDamages), damageName);

TEST(DamagedCheckpoint, TheOlderCheckpointIsUsedWhenTheNewestIsDamaged) {
  const Case c = kCases[1];
  const fs::path whole = freshDir("whole");
  ASSERT_EQ(test::runProgram(runArgs(c, whole, 2)).status, 0);
  const fs::path damaged = freshDir("damaged");
  fs::copy(whole, damaged, fs::copy_options::recursive);
  const std::string newest = checkpointFiles(damaged.string()).at(0);
  fs::resize_file(newest, 1000);
  const auto r = test::runProgram("run --resume '" + damaged.string() + "' --threads 2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("trying the older checkpoint"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("resuming at step " + std::to_string(c.every)), std::string::npos) << r.output;
  expectSameRun(whole, damaged);
}

TEST(Resume, AFolderWithoutCheckpointsOrWithOverridesIsRefused) {
  const fs::path out = freshDir("run");
  ASSERT_EQ(test::runProgram("run " + test::sourceDir() + "/scenes/transport_small.json -o '" + out.string() +
                             "' --steps 3 -q")
                .status,
            0);
  auto r = test::runProgram("run --resume '" + out.string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("no checkpoint"), std::string::npos) << r.output;
  r = test::runProgram("run --resume '" + out.string() + "' --set time.end=3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--set cannot change"), std::string::npos) << r.output;
  r = test::runProgram("run --resume '" + test::testPath("nowhere") + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("holds no scene.json"), std::string::npos) << r.output;
}

TEST(Lock, ASecondRunIntoTheSameFolderIsRefusedNamingTheHolderUnlessForced) {
  const fs::path out = freshDir("run");
  const RunLock held(out.string(), false);
  ASSERT_TRUE(held.held());
  const std::string run = "run " + test::sourceDir() + "/scenes/transport_small.json -o '" + out.string() +
                          "' --steps 2 -q";
  auto r = test::runProgram(run);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("another run is writing into this folder"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pid " + std::to_string(getpid())), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "stats.csv"));
  r = test::runProgram(run + " --force");
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST(Lock, TheLockEndsWithItsProcess) {
  const fs::path out = freshDir("run");
  { const RunLock first(out.string(), false); }
  const RunLock again(out.string(), false);
  EXPECT_TRUE(again.held());
}

TEST(FailingDisk, AnOutputFolderThatCannotBeMadeExitsFourWithThePathAndReason) {
  const fs::path file = test::testPath("a-file");
  writeFile(file, "x");
  const auto r = test::runProgram("run " + test::sourceDir() + "/scenes/transport_small.json -o '" +
                                  (file / "out").string() + "' --steps 2 -q");
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("cannot write " + file.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Not a directory"), std::string::npos) << r.output;
}

TEST(FailingDisk, AFrameThatCannotBeWrittenEndsTheRunLeavingTheFramesBeforeWhole) {
  const fs::path out = freshDir("run");
  // frame 2's part file is a folder (with something in it, so that the run cannot clear it).
  fs::create_directories(out / "frames" / "frame_00002.ply.part" / "x");
  const double dt = timeStepOf("scenes/transport_small.json");
  char args[512];
  std::snprintf(args, sizeof args, "run %s/scenes/transport_small.json -o '%s' --steps 40 -q --set time.frame_rate=%.17g",
                test::sourceDir().c_str(), out.c_str(), 1.0 / (5 * dt));
  const auto r = test::runProgram(args);
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("cannot write " + (out / "frames" / "frame_00002.ply").string()), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out / "frames" / "frame_00002.ply"));
  for (const char* f : {"frame_00000.ply", "frame_00001.ply"}) EXPECT_GT(test::decodePly(readFile(out / "frames" / f)).count, 1000u);
  EXPECT_EQ(statsWithoutTimes(out).size(), 3u);  // the header and frames 0 and 1
}

TEST(FailingDisk, AFullDiskEndsTheRunWithExitFourAndNoPartialFrame) {
  // The file size limit (ulimit -f) fails a write as a full disk does (EFBIG instead of ENOSPC).
  // filtration_small pours its fluid in: its frames grow until one no longer fits.
  const fs::path out = freshDir("run");
  const double dt = timeStepOf("scenes/filtration_small.json");
  char args[512];
  std::snprintf(args, sizeof args, "run %s/scenes/filtration_small.json -o '%s' --steps 3000 -q --threads 2 "
                "--set time.frame_rate=%.17g",
                test::sourceDir().c_str(), out.c_str(), 1.0 / (100 * dt));
  const auto r = test::runProgram(args, "ulimit -f 64;");  // 32 or 64 KiB, by the shell's block size
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
  int whole = 0;
  for (const auto& e : fs::directory_iterator(out / "frames")) {
    EXPECT_NE(e.path().extension(), ".part") << e.path();
    const test::Ply ply = test::decodePly(readFile(e.path()));
    EXPECT_EQ(ply.rows.size(), ply.count);
    ++whole;
  }
  EXPECT_GE(whole, 2);
  // stats.csv holds whole rows only.
  const std::string stats = readFile(out / "stats.csv");
  EXPECT_EQ(stats.back(), '\n');
}

TEST(CheckpointFormat, StateStreamsRefuseWhatDoesNotFit) {
  FieldStore a;
  const auto x = a.add<Real>("x", 2);
  const auto id = a.add<Index>("id");
  a.resize(3);
  for (Index i = 0; i < 3; ++i) {
    a.get(x)[2 * i] = Real(i);
    a.get(x)[2 * i + 1] = -Real(i);
    a.get(id)[i] = 7 * i;
  }
  ByteWriter w;
  a.save(w);
  FieldStore b;
  const auto bx = b.add<Real>("x", 2);
  const auto bid = b.add<Index>("id");
  ByteReader r(w.bytes());
  b.load(r);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b.get(bx)[5], Real(-2));
  EXPECT_EQ(b.get(bid)[2], 14u);
  EXPECT_EQ(r.remaining(), 0u);

  FieldStore other;
  other.add<Real>("x", 3);
  other.add<Index>("id");
  ByteReader r2(w.bytes());
  EXPECT_THROW(other.load(r2), StreamError);
  ByteReader cut(std::span<const std::byte>(w.bytes()).first(w.bytes().size() - 3));
  FieldStore c;
  c.add<Real>("x", 2);
  c.add<Index>("id");
  EXPECT_THROW(c.load(cut), StreamError);
}

}  // namespace
}  // namespace mixsph
