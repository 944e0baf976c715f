// Soak (label slow): 100,000 steps of the three-phase dam break (scenes/transport_three_phases.json,
// 3,600 particles, 10 s simulated), writing frames and a checkpoint every simulated second as a
// run does: no blow-up, every phase's volume kept to 1e-4, and no memory that grows with the run
// (the peak resident size at the end within 5 % of the one after a tenth of it, its first
// checkpoint included).

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "io/run_output.hpp"
#include "test_support.hpp"

namespace mixsph {
namespace {

// VmHWM of /proc/self/status: the peak resident set size so far (kB).
double peakResidentKb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6));
  ADD_FAILURE() << "no VmHWM in /proc/self/status";
  return 0;
}

TEST(Soak, AHundredThousandStepsOfThreePhasesKeepVolumeAndMemory) {
  const std::uint64_t steps = 100000;
  const Scene scene = test::sceneFile("scenes/transport_three_phases.json",
                                      {"time.end=" + std::to_string(double(steps) * 1e-4)});
  Simulation sim(scene, "transport_three_phases", ExecutionPolicy{1});
  const std::string dir = test::testPath("run");
  std::filesystem::remove_all(dir);
  RunOutput output(dir, sim.scene());
  double atTenth = 0;
  RunControl control;
  control.checkpointSteps = 10000;
  const RunResult r = sim.run({.steps = steps}, &output, nullptr, [&](const FrameRecord& f) {
    // The first frame after a tenth of the run, and so after its first checkpoint (at that
    // step): by then the run has done once everything it does.
    if (atTenth == 0 && f.step > steps / 10) atTenth = peakResidentKb();
  }, control);
  const double atEnd = peakResidentKb();
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_EQ(r.steps, steps);
  double worst = 0;
  for (double e : r.maxVolumeError) worst = std::max(worst, e);
  RecordProperty("max_volume_rel_error", std::to_string(worst));
  RecordProperty("peak_rss_kb_at_tenth", std::to_string(atTenth));
  RecordProperty("peak_rss_kb_at_end", std::to_string(atEnd));
  RecordProperty("ms_per_step", std::to_string(r.meanMs.step));
  std::printf("soak: %llu steps, %.1f s wall, max volume error %.3g, peak RSS %.0f kB at 10 %%, %.0f kB at the end\n",
              static_cast<unsigned long long>(r.steps), r.wallSeconds, worst, atTenth, atEnd);
  EXPECT_LE(worst, 1e-4);
  ASSERT_GT(atTenth, 0);
  EXPECT_LE(atEnd, 1.05 * atTenth);
}

}  // namespace
}  // namespace mixsph
