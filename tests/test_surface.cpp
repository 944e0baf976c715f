// Surfaces of the phases (src/surface): a block of pure phase encloses its fluid volume, a
// block split in two phases gives each phase its half, the result does not depend on the
// thread count, the .vdb files read back as level sets, and `mixsph surface` as a user runs it.

#include <gtest/gtest.h>
#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>

#include <filesystem>
#include <fstream>

#include "surface/phase_surface.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace mixsph;

namespace {

// A block of n^3 particles of spacing s from the origin (the cells of the lattice fill
// [0, n s]^3), two phases: phase 0 below the plane y = split, phase 1 above it.
FrameData block(int n, double s, double split) {
  FrameData f;
  f.phases = 2;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const float y = float((j + 0.5) * s);
        f.x.push_back({float((i + 0.5) * s), y, float((k + 0.5) * s)});
        const bool below = y < split;
        f.alpha.push_back(below ? 1.0f : 0.0f);
        f.alpha.push_back(below ? 0.0f : 1.0f);
      }
  return f;
}

SurfaceSettings settingsFor(double s) {
  SurfaceSettings settings;
  settings.spacing = s;
  return settings;
}

}  // namespace

TEST(PhaseSurface, ABlockOfPurePhaseEnclosesItsFluidVolume) {
  const double s = 0.01;
  const int n = 20;
  const FrameData f = block(n, s, 1.0);  // all phase 0
  const SurfaceMesh mesh = PhaseSurface(f, 0, settingsFor(s)).mesh();
  const double fluid = n * n * n * s * s * s;
  RecordProperty("volume_ratio", std::to_string(mesh.enclosedVolume() / fluid));
  // Outward faces (a positive volume), within 5 % of the fluid's.
  EXPECT_NEAR(mesh.enclosedVolume() / fluid, 1.0, 0.05);
  // The edges and corners are rounded over about h: a little less area than the cube's.
  const double cube = 6 * (n * s) * (n * s);
  EXPECT_LT(mesh.area(), cube);
  EXPECT_GT(mesh.area(), 0.9 * cube);
  // Every point on the block's surface, within a voxel: not inside, not beyond a cell.
  for (const auto& p : mesh.points) {
    const double out = std::max({std::abs(p.x - n * s / 2), std::abs(p.y - n * s / 2), std::abs(p.z - n * s / 2)});
    EXPECT_LT(out, n * s / 2 + 0.5 * s);
  }
}

TEST(PhaseSurface, EachPhaseOfASplitBlockEnclosesItsHalf) {
  const double s = 0.01;
  const int n = 20;
  const FrameData f = block(n, s, n * s / 2);
  const double halfVolume = n * n * n * s * s * s / 2;
  const double v0 = PhaseSurface(f, 0, settingsFor(s)).mesh().enclosedVolume();
  const double v1 = PhaseSurface(f, 1, settingsFor(s)).mesh().enclosedVolume();
  EXPECT_NEAR(v0 / halfVolume, 1.0, 0.05);
  EXPECT_NEAR(v1 / halfVolume, 1.0, 0.05);
}

TEST(PhaseSurface, APhaseThatIsNowhereHasNoSurface) {
  const FrameData f = block(6, 0.01, 1.0);  // no phase 1
  const PhaseSurface none(f, 1, settingsFor(0.01));
  EXPECT_EQ(none.activeVoxels(), 0u);
  EXPECT_TRUE(none.mesh().empty());
  EXPECT_NE(encodeObj(none.mesh(), "empty").find("# empty"), std::string::npos);
}

TEST(PhaseSurface, TheMeshDoesNotDependOnTheThreadCount) {
  const FrameData f = block(16, 0.01, 0.07);
  const SurfaceMesh one = PhaseSurface(f, 0, settingsFor(0.01), {1}).mesh();
  const SurfaceMesh two = PhaseSurface(f, 0, settingsFor(0.01), {2}).mesh();
  EXPECT_EQ(encodeObj(one, "m"), encodeObj(two, "m"));
}

TEST(PhaseSurface, TheVdbFileIsANamedLevelSetNegativeInside) {
  const double s = 0.01;
  const int n = 12;
  const std::string path = test::testPath("block.vdb");
  PhaseSurface(block(n, s, 1.0), 0, settingsFor(s)).writeVdb(path, "surface_red");
  EXPECT_FALSE(fs::exists(path + ".part"));
  openvdb::io::File file(path);
  file.open();
  const openvdb::GridBase::Ptr base = file.readGrid("surface_red");
  file.close();
  const auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  ASSERT_TRUE(grid);
  EXPECT_EQ(grid->getGridClass(), openvdb::GRID_LEVEL_SET);
  auto at = [&](double x, double y, double z) {
    return grid->tree().getValue(grid->transform().worldToIndexCellCentered(openvdb::Vec3d(x, y, z)));
  };
  const double c = n * s / 2;
  EXPECT_LT(at(c, c, c), 0.0f);                 // inside
  EXPECT_GT(at(c, c, n * s + 2 * s), 0.0f);     // outside, beyond the top face
  EXPECT_NEAR(at(c, c, n * s), 0.0f, 0.5 * s);  // the face: a distance in metres
}

TEST(SurfaceCommand, WritesAMeshAndAGridPerPhaseAndFrame) {
  const std::string run = test::testPath("run");
  const std::string scene = test::sourceDir() + "/scenes/unmixing_small.json";
  ASSERT_EQ(test::runProgram("run " + scene + " --out " + run + " --quiet --steps 40 --threads 2").status, 0);
  const test::Outcome r = test::runProgram("surface " + run + " --phase light --threads 2");
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path obj = fs::path(run) / "surfaces" / "frame_00000_light.obj";
  ASSERT_TRUE(fs::exists(obj)) << r.output;
  EXPECT_TRUE(fs::exists(fs::path(run) / "surfaces" / "frame_00000_light.vdb"));
  EXPECT_FALSE(fs::exists(fs::path(run) / "surfaces" / "frame_00000_heavy.obj"));
  std::ifstream in(obj);
  std::string first;
  std::getline(in, first);
  EXPECT_NE(first.find("phase light"), std::string::npos) << first;
}

TEST(SurfaceCommand, AnUnknownPhaseIsRefusedNamingThePhasesAndNothingIsWritten) {
  const std::string run = test::testPath("run");
  const std::string scene = test::sourceDir() + "/scenes/unmixing_small.json";
  ASSERT_EQ(test::runProgram("run " + scene + " --out " + run + " --quiet --steps 5").status, 0);
  const test::Outcome r = test::runProgram("surface " + run + " --phase foam");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("foam"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("light"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(fs::path(run) / "surfaces"));
  EXPECT_EQ(test::runProgram("surface " + run + " --format stl").status, 2);
  EXPECT_FALSE(fs::exists(fs::path(run) / "surfaces"));
}

TEST(SurfaceCommand, RenderDrawsTheSurfacesAndTheOtherPhasesAsParticles) {
  const std::string run = test::testPath("run");
  fs::remove_all(run);  // no surfaces of an earlier run of this test
  const std::string scene = test::sourceDir() + "/scenes/unmixing_small.json";
  ASSERT_EQ(test::runProgram("run " + scene + " --out " + run + " --quiet --steps 5").status, 0);
  // Without the surfaces: exit 2 naming the file and saying how to make it; an unknown phase
  // names the option; both before anything is written.
  test::Outcome r = test::runProgram("render " + run + " --size 64x48 --surface light");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("frame_00000_light.obj"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("mixsph surface"), std::string::npos) << r.output;
  r = test::runProgram("render " + run + " --size 64x48 --surface foam");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--surface"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(fs::path(run) / "images"));  // nothing written
  ASSERT_EQ(test::runProgram("surface " + run + " --format obj").status, 0);
  const fs::path image = fs::path(run) / "images" / "frame_00000.png";
  ASSERT_EQ(test::runProgram("render " + run + " --size 64x48").status, 0);
  const std::string particles = test::fileBytes(image.string());
  r = test::runProgram("render " + run + " --size 64x48 --surface light");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string light = test::fileBytes(image.string());
  r = test::runProgram("render " + run + " --size 64x48 --surface");  // every phase
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string all = test::fileBytes(image.string());
  EXPECT_FALSE(particles.empty());
  EXPECT_NE(light, particles);
  EXPECT_NE(all, light);
}
