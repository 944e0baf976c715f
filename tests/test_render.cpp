// The preview renderer: which sphere lands on which pixel and in which colour, that the
// thread count does not change the image, shaped walls as glass and moving walls at their
// frame's pose, the PNG files, and `mixsph render` as a user runs it.

#include <gtest/gtest.h>
#include <png.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/error.hpp"
#include "render/render_run.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace mixsph;

namespace {

using Pixel = std::array<std::uint8_t, 3>;
using Vec3f = Vec3T<float>;

const Vec3d kRed{1, 0, 0}, kGreen{0, 1, 0};

// The unit cube as domain, no walls, phases of the given colours.
RenderScene cubeScene(std::vector<Vec3d> colors, double radius) {
  RenderScene scene;
  scene.particleRadius = radius;
  scene.phaseColors = std::move(colors);
  scene.domain = Box{{0, 0, 0}, {1, 1, 1}};
  return scene;
}

RenderSettings smallImage(int threads = 1) {
  RenderSettings settings;
  settings.width = 160;
  settings.height = 120;
  settings.policy.threads = threads;
  return settings;
}

FrameData particles(Index phases, std::vector<Vec3f> x, std::vector<float> alpha) {
  FrameData frame;
  frame.phases = phases;
  frame.x = std::move(x);
  frame.alpha = std::move(alpha);
  return frame;
}

Pixel background(const RenderSettings& settings) {
  Image one(1, 1);
  one.set(0, 0, settings.background);
  return one.at(0, 0);
}

Pixel centre(const Image& image) {
  return image.at(image.width() / 2, image.height() / 2);
}

struct PngFile {
  unsigned width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

// The file read back with libpng; width 0 when it is missing or no PNG.
PngFile readPng(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) return {};
  png.format = PNG_FORMAT_RGB;
  PngFile file{png.width, png.height, std::vector<std::uint8_t>(PNG_IMAGE_SIZE(png))};
  if (!png_image_finish_read(&png, nullptr, file.rgb.data(), 0, nullptr)) return {};
  return file;
}

// The default camera's target (the domain centre) moved `distance` towards its eye.
Vec3f towardsEye(const RenderScene& scene, const RenderSettings& settings, double distance) {
  const Camera camera = cameraFor(scene, settings);
  const Vec3d toEye = camera.eye - camera.target;
  return Vec3f(camera.target + toEye * (distance / norm(toEye)));
}

}  // namespace

TEST(Render, SphereAtTheCameraTargetFillsTheCentreAndNotTheCorners) {
  const RenderScene scene = cubeScene({kRed}, 0.1);
  const RenderSettings settings = smallImage();
  const Image image = renderFrame(particles(1, {{0.5f, 0.5f, 0.5f}}, {1.0f}), scene, settings);
  const Pixel c = centre(image);
  EXPECT_GT(c[0], 100);
  EXPECT_GT(c[0], c[1] + 80);  // red, whatever white highlight the light adds
  EXPECT_EQ(c[1], c[2]);
  for (const auto& [x, y] : {std::pair{0, 0}, {159, 0}, {0, 119}, {159, 119}})
    EXPECT_EQ(image.at(x, y), background(settings)) << x << "," << y;
}

TEST(Render, PhaseColoursBlendByFraction) {
  const RenderScene scene = cubeScene({kRed, kGreen}, 0.1);
  const Image image = renderFrame(particles(2, {{0.5f, 0.5f, 0.5f}}, {0.5f, 0.5f}), scene, smallImage());
  const Pixel c = centre(image);
  EXPECT_EQ(c[0], c[1]);
  EXPECT_GT(c[0], c[2] + 40);
}

TEST(Render, NearerSphereHidesTheOneBehindItInEitherOrder) {
  const RenderScene scene = cubeScene({kRed, kGreen}, 0.1);
  const RenderSettings settings = smallImage();
  const Vec3f behind(0.5f, 0.5f, 0.5f), front = towardsEye(scene, settings, 0.3);
  for (const bool frontFirst : {true, false}) {
    const FrameData frame =
        frontFirst ? particles(2, {front, behind}, {0, 1, 1, 0}) : particles(2, {behind, front}, {1, 0, 0, 1});
    const Pixel c = centre(renderFrame(frame, scene, settings));
    EXPECT_GT(c[1], c[0] + 80) << "front first: " << frontFirst;
  }
}

TEST(Render, ImageDoesNotDependOnTheThreadCount) {
  RenderScene scene = cubeScene({kRed, kGreen, {0.2, 0.3, 0.9}}, 0.01);
  scene.boxWalls = {{Box{{0, 0, 0}, {1, 1, 1}}}, {Box{{0.4, 0, 0.4}, {0.6, 0.3, 0.6}}}};
  std::mt19937 random(7);
  std::uniform_real_distribution<float> unit(0, 1);
  FrameData frame;
  frame.phases = 3;
  for (int i = 0; i < 30000; ++i) {
    frame.x.push_back({unit(random), 0.4f * unit(random), unit(random)});
    for (int k = 0; k < 3; ++k) frame.alpha.push_back(unit(random));
  }
  scene.shapedWalls.resize(1);
  for (int i = 0; i < 3000; ++i) scene.shapedWalls[0].x.push_back({unit(random), unit(random), unit(random)});
  RenderSettings settings = smallImage(1);
  settings.width = 333;  // tiles cut at the right and bottom edges
  settings.height = 201;
  const Image one = renderFrame(frame, scene, settings);
  settings.policy.threads = 2;
  const Image two = renderFrame(frame, scene, settings);
  EXPECT_TRUE(one.bytes() == two.bytes());
  EXPECT_NE(centre(one), background(settings));
}

namespace {

// A closed axis-aligned box as a surface, wound outward.
SurfaceLayer boxSurface(const Vec3d& lo, const Vec3d& hi, const Vec3d& color) {
  SurfaceLayer layer{{}, color};
  for (int c = 0; c < 8; ++c)
    layer.mesh.vertices.push_back({c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z});
  const std::array<std::array<Index, 4>, 6> faces{{{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                                   {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}}};
  for (const auto& f : faces) {
    layer.mesh.triangles.push_back({f[0], f[1], f[2]});
    layer.mesh.triangles.push_back({f[0], f[2], f[3]});
  }
  return layer;
}

}  // namespace

TEST(RenderSurface, ASurfaceIsDrawnInItsColourAndDepthTestedWithTheParticles) {
  const RenderScene scene = cubeScene({kRed, kGreen}, 0.05);
  const RenderSettings settings = smallImage();
  const std::vector<SurfaceLayer> box{boxSurface({0.4, 0.4, 0.4}, {0.6, 0.6, 0.6}, kGreen)};
  const FrameData none = particles(2, {}, {});
  const Image alone = renderFrame(none, scene, settings, 0, box);
  const Pixel c = centre(alone);
  EXPECT_GT(c[1], 60);
  EXPECT_GT(c[1], c[0] + 40);  // green, lit
  EXPECT_EQ(c[0], c[2]);
  EXPECT_EQ(alone.at(0, 0), background(settings));
  // Every pixel inside the box's outline is covered: no gaps along the triangles' edges.
  const Camera camera = cameraFor(scene, settings);
  const CameraView view(camera, settings.width, settings.height);
  const Vec3d mid = view.toCamera({0.5, 0.5, 0.5});
  const int cx = int(view.pixelX(mid)), cy = int(view.pixelY(mid));
  for (int dy = -4; dy <= 4; ++dy)
    for (int dx = -4; dx <= 4; ++dx) EXPECT_NE(alone.at(cx + dx, cy + dy), background(settings)) << dx << "," << dy;
  // A red particle in front of the box shows; one inside it is hidden.
  const Vec3f front = towardsEye(scene, settings, 0.3);
  const Pixel inFront = centre(renderFrame(particles(2, {front}, {1, 0}), scene, settings, 0, box));
  EXPECT_GT(inFront[0], inFront[1] + 80);
  const Image inside = renderFrame(particles(2, {{0.5f, 0.5f, 0.5f}}, {1, 0}), scene, settings, 0, box);
  EXPECT_EQ(centre(inside), c);
  // The same with two threads.
  RenderSettings two = settings;
  two.policy.threads = 2;
  const Image once = renderFrame(particles(2, {front}, {1, 0}), scene, settings, 0, box);
  const Image twice = renderFrame(particles(2, {front}, {1, 0}), scene, two, 0, box);
  for (int y = 0; y < settings.height; ++y)
    for (int x = 0; x < settings.width; ++x) ASSERT_EQ(twice.at(x, y), once.at(x, y)) << x << "," << y;
}

TEST(Render, DefaultCameraSeesEveryCornerOfTheDomainFromAbove) {
  const Box domain{{0, 0, 0}, {0.3, 0.8, 0.3}};
  for (const auto& [w, h] : {std::pair{960, 540}, {300, 600}}) {
    const Camera camera = defaultCamera(domain, double(w) / h);
    EXPECT_GT(camera.eye.y, domain.hi.y * 0.5);
    const CameraView view(camera, w, h);
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3d c = view.toCamera({corner & 1 ? domain.hi.x : domain.lo.x, corner & 2 ? domain.hi.y : domain.lo.y,
                                     corner & 4 ? domain.hi.z : domain.lo.z});
      ASSERT_GT(c.z, 0);
      EXPECT_GE(view.pixelX(c), 0);
      EXPECT_LE(view.pixelX(c), w);
      EXPECT_GE(view.pixelY(c), 0);
      EXPECT_LE(view.pixelY(c), h);
    }
  }
}

TEST(Render, CameraAndSizeTextIsCheckedNamingTheOption) {
  EXPECT_NO_THROW(parseCamera("1,2,3, 0,0,0, 0,1,0, 40"));
  for (const char* bad : {"1,2,3", "1,2,3,0,0,0,0,1,0,40,", "1,2,3,0,0,0,0,1,0,x", "0,0,0,0,0,0,0,1,0,40",
                          "0,1,0,0,0,0,0,1,0,40", "1,2,3,0,0,0,0,1,0,180"})
    EXPECT_THROW(parseCamera(bad, "--camera"), InputError) << bad;
  RenderSettings settings;
  parseImageSize("64x32", settings);
  EXPECT_EQ(settings.width, 64);
  EXPECT_EQ(settings.height, 32);
  for (const char* bad : {"64", "64x", "x32", "64x32x2", "0x32", "-4x32", "64 x 32", "99999x10"}) {
    try {
      parseImageSize(bad, settings, "--size");
      ADD_FAILURE() << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "--size");
    }
  }
}

TEST(Render, WrittenPngHasTheImageSizeAndPixels) {
  Image image(37, 23);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) image.set(x, y, {x / 36.0, y / 22.0, 0.5});
  const std::string path = ::testing::TempDir() + "render-size.png";
  writePng(image, path);

  const PngFile file = readPng(path);
  EXPECT_EQ(file.width, 37u);
  EXPECT_EQ(file.height, 23u);
  EXPECT_TRUE(file.rgb == image.bytes());
}

TEST(Render, SideBySidePutsTheImagesNextToEachOther) {
  Image a(3, 2), b(4, 5);
  a.set(2, 1, kRed);
  b.set(0, 4, kGreen);
  const Image both = sideBySide(a, b, {1, 1, 1});
  EXPECT_EQ(both.width(), 7);
  EXPECT_EQ(both.height(), 5);
  EXPECT_EQ(both.at(2, 1), (Pixel{255, 0, 0}));
  EXPECT_EQ(both.at(3, 4), (Pixel{0, 255, 0}));
  EXPECT_EQ(both.at(0, 4), (Pixel{255, 255, 255}));  // below the shorter one
}

TEST(Render, TruncatedPlyIsAnInputErrorNamingTheFile) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty float alpha_0\nend_header\n";
  EXPECT_THROW(decodePlyFrame(header + std::string(20, '\0'), "f.ply"), InputError);
  const FrameData frame = decodePlyFrame(header + std::string(32, '\0'), "f.ply");
  EXPECT_EQ(frame.size(), 2u);
  EXPECT_EQ(frame.phases, 1u);
}

// Shaped walls drawn as glass, moving walls at their frame's pose.
namespace {

// A glass (a floor and a bowl widening upwards, 2 spacings of wall) holding a frustum of red
// fluid 0.06 m deep, at s = 0.005 m (tests/test_scene_shapes.cpp).
const char* kGlassScene = R"({
  "name": "glass",
  "phases": [ {"name": "red", "density": 1000, "color": [1, 0, 0]},
              {"name": "green", "density": 1000, "color": [0, 1, 0]} ],
  "particles": {"spacing": 0.005},
  "domain": {"min": [0, 0, 0], "max": [0.12, 0.16, 0.12]},
  "fluid": [ {"type": "revolution", "profile": [{"r": 0, "h": 0}, {"r": 0.03, "h": 0}, {"r": 0.035, "h": 0.06}],
              "translate": [0.06, 0.02, 0.06], "fractions": [1, 0]} ],
  "walls": [ {"type": "revolution", "side": "outside", "thickness": 0.01,
              "profile": [{"r": 0, "h": 0}, {"r": 0.03, "h": 0}, {"r": 0.035, "h": 0.06}, {"r": 0.045, "h": 0.12}],
              "translate": [0.06, 0.02, 0.06]} ]
})";

// A ball and a paddle in the unit cube (and fluid in a corner), both carried from x - 0.2 at
// t = 0 to x + 0.2 at t = 1, 25 frames later.
const char* kMovingScene = R"({
  "name": "moving",
  "phases": [ {"name": "a", "density": 1000}, {"name": "b", "density": 1000} ],
  "particles": {"spacing": 0.02},
  "time": {"frame_rate": 25},
  "domain": {"min": [0, 0, 0], "max": [1, 1, 1]},
  "fluid": [ {"type": "box", "min": [0.9, 0, 0], "max": [1, 0.1, 0.1], "fractions": [1, 0]} ],
  "walls": [ {"type": "sphere", "side": "outside", "center": [0.5, 0.3, 0.5], "radius": 0.08,
              "motion": {"type": "keyframes", "interpolation": "linear",
                         "keyframes": [{"time": 0, "translate": [-0.2, 0, 0]}, {"time": 1, "translate": [0.2, 0, 0]}]}},
             {"type": "solid_box", "min": [0.45, 0.7, 0.45], "max": [0.55, 0.8, 0.55],
              "motion": {"type": "keyframes", "interpolation": "linear",
                         "keyframes": [{"time": 0, "translate": [-0.2, 0, 0]}, {"time": 1, "translate": [0.2, 0, 0]}]}} ]
})";

// The scene's fluid as it starts, as a frame.
FrameData initialFluid(const Scene& scene) {
  const SampledScene sampled = sampleScene(scene, "test scene");
  FrameData frame;
  frame.phases = Index(scene.phases.size());
  for (const Vec3& x : sampled.fluid.x) frame.x.push_back(Vec3f(x));
  frame.alpha.assign(sampled.fluid.alpha.begin(), sampled.fluid.alpha.end());
  return frame;
}

// The pixel the world point p lands on.
std::pair<int, int> pixelOf(const RenderScene& scene, const RenderSettings& settings, const Vec3d& p) {
  const CameraView view(cameraFor(scene, settings), settings.width, settings.height);
  const Vec3d c = view.toCamera(p);
  return {int(view.pixelX(c)), int(view.pixelY(c))};
}

// The darkest channel sum among the 3x3 pixels about (x, y).
int darkestAround(const Image& image, std::pair<int, int> at) {
  int darkest = 3 * 255;
  for (int y = at.second - 1; y <= at.second + 1; ++y)
    for (int x = at.first - 1; x <= at.first + 1; ++x) {
      const Pixel p = image.at(x, y);
      darkest = std::min(darkest, p[0] + p[1] + p[2]);
    }
  return darkest;
}

double distance(const Pixel& p, const Vec3d& color) {
  return std::hypot(p[0] - 255 * color.x, p[1] - 255 * color.y, p[2] - 255 * color.z);
}

}  // namespace

TEST(RenderGlass, GlassInFrontOfFluidTintsItAndGlassBehindIsHidden) {
  RenderScene scene = cubeScene({kRed}, 0.1);
  const RenderSettings settings = smallImage();
  const FrameData ball = particles(1, {{0.5f, 0.5f, 0.5f}}, {1.0f});
  const Pixel plain = centre(renderFrame(ball, scene, settings));
  scene.shapedWalls = {{{towardsEye(scene, settings, -0.3)}}};
  EXPECT_EQ(centre(renderFrame(ball, scene, settings)), plain);
  scene.shapedWalls = {{{towardsEye(scene, settings, 0.3)}}};
  const Pixel tinted = centre(renderFrame(ball, scene, settings));
  EXPECT_GT(tinted[1], plain[1] + 10);   // towards the grey glass
  EXPECT_GT(tinted[0], tinted[1] + 80);  // still the red ball
}

TEST(RenderGlass, AGlassOfRevolutionShowsItsWallsAndTheColouredFluidInside) {
  const Scene spec = test::sceneFromJson(kGlassScene);
  const RenderScene scene = renderSceneOf(spec);
  ASSERT_EQ(scene.shapedWalls.size(), 1u);
  EXPECT_TRUE(scene.warnings.empty());
  RenderScene noGlass = scene;
  noGlass.shapedWalls.clear();
  RenderSettings settings = smallImage();
  settings.width = 320;
  settings.height = 240;
  const FrameData fluid = initialFluid(spec), none = particles(2, {}, {});

  // The glass alone: every pixel it touches between the background and the glass colour, those
  // along its outline at least half way to the glass colour, the domain's corners untouched.
  const Image glass = renderFrame(none, scene, settings);
  const Pixel bg = background(settings);
  const double bgToGlass = distance(bg, settings.glassColor);
  int covered = 0, dense = 0;
  for (int y = 0; y < settings.height; ++y)
    for (int x = 0; x < settings.width; ++x) {
      const Pixel p = glass.at(x, y);
      if (p == bg) continue;
      ++covered;
      EXPECT_LE(distance(p, settings.glassColor), bgToGlass + 1) << x << "," << y;
      if (distance(p, settings.glassColor) < 0.5 * bgToGlass) ++dense;
    }
  EXPECT_GT(covered, settings.width * settings.height / 20);
  EXPECT_GT(dense, 50);
  for (const Vec3d& outside : {Vec3d(0, 0, 0.12), Vec3d(0.12, 0, 0.12), Vec3d(0, 0.16, 0), Vec3d(0.12, 0.16, 0)}) {
    const auto [x, y] = pixelOf(scene, settings, outside);
    EXPECT_EQ(glass.at(x, y), bg) << x << "," << y;
  }
  // The side of the glass above the fluid, on the image's left: where the bowl's outer
  // surface (r = 0.045 + 0.01 at the top) stands side on to the camera.
  const auto [sideX, sideY] = pixelOf(scene, settings, {0.06 - 0.048, 0.02 + 0.1, 0.06});
  int side = 3 * 255;
  for (int x = sideX - 6; x <= sideX + 6; ++x) {
    const Pixel p = glass.at(x, sideY);
    side = std::min(side, p[0] + p[1] + p[2]);
  }
  EXPECT_LT(side, bg[0] + bg[1] + bg[2] - 60);

  // With the fluid: red through the glass, a little greyed by it.
  const Image full = renderFrame(fluid, scene, settings), bare = renderFrame(fluid, noGlass, settings);
  const auto [cx, cy] = pixelOf(scene, settings, {0.06, 0.05, 0.06});
  const Pixel through = full.at(cx, cy), plain = bare.at(cx, cy);
  EXPECT_GT(plain[0], plain[1] + 60);
  EXPECT_GT(through[0], through[1] + 40);  // the fluid shows
  EXPECT_GT(through[1], plain[1] + 5);     // behind the glass's front wall
  EXPECT_EQ(full.at(0, 0), bg);
}

TEST(RenderGlass, MovingWallsAreDrawnAtTheirPoseAtTheFrameTime) {
  const RenderScene scene = renderSceneOf(test::sceneFromJson(kMovingScene));
  ASSERT_EQ(scene.shapedWalls.size(), 1u);
  ASSERT_EQ(scene.boxWalls.size(), 1u);
  const RenderSettings settings = smallImage();
  const FrameData none = particles(2, {}, {});
  const double start = scene.frameTime(0), end = scene.frameTime(25);
  EXPECT_DOUBLE_EQ(end, 1.0);
  const Image first = renderFrame(none, scene, settings, start), last = renderFrame(none, scene, settings, end);
  const Pixel bg = background(settings);
  const int bgSum = bg[0] + bg[1] + bg[2];

  // The ball's centre: glass at x = 0.3 in the first frame, at 0.7 in the last.
  for (const auto& [x, atStart] : {std::pair{0.3, true}, {0.7, false}}) {
    const auto at = pixelOf(scene, settings, {x, 0.3, 0.5});
    EXPECT_EQ(first.at(at.first, at.second) != bg, atStart) << "ball at x = " << x << ", first frame";
    EXPECT_EQ(last.at(at.first, at.second) != bg, !atStart) << "ball at x = " << x << ", last frame";
  }
  // A front corner of the paddle: an outline's end there in one frame, nothing in the other.
  for (const auto& [x, atStart] : {std::pair{0.25, true}, {0.65, false}}) {
    const auto at = pixelOf(scene, settings, {x, 0.8, 0.55});
    EXPECT_EQ(darkestAround(first, at) < bgSum - 150, atStart) << "paddle corner at x = " << x << ", first frame";
    EXPECT_EQ(darkestAround(last, at) < bgSum - 150, !atStart) << "paddle corner at x = " << x << ", last frame";
  }
}

TEST(RenderGlass, AWallThatCannotBeBuiltIsLeftOutWithAWarningNamingIt) {
  Scene spec = test::sceneFromJson(kMovingScene);
  WallSpec mesh;
  mesh.type = "mesh";
  mesh.file = "/nonexistent/bunny.obj";
  spec.walls.push_back(mesh);
  const RenderScene scene = renderSceneOf(spec, "run/scene.json");
  EXPECT_EQ(scene.shapedWalls.size(), 1u);  // the ball
  EXPECT_EQ(scene.boxWalls.size(), 1u);
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_NE(scene.warnings[0].find("run/scene.json: walls[2]"), std::string::npos) << scene.warnings[0];
  EXPECT_NE(scene.warnings[0].find("/nonexistent/bunny.obj"), std::string::npos) << scene.warnings[0];
  EXPECT_EQ(scene.warnings[0].find("walls[0]"), std::string::npos) << scene.warnings[0];
}

// The program, on the frames of a small run.
namespace {

const char* kTinyScene = R"({
  "name": "tiny",
  "phases": [ {"name": "light", "density": 500, "color": [0.9, 0.2, 0.2]},
              {"name": "heavy", "density": 1000, "color": [0.2, 0.8, 0.3]} ],
  "particles": {"spacing": 0.01},
  "time": {"step": 1e-4, "end": 0.004, "frame_rate": 1000},
  "model": {"drag": {"coefficient": 10, "integration": "explicit"}},
  "domain": {"min": [0, 0, 0], "max": [0.1, 0.15, 0.1]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.1, 0.05, 0.1], "fractions": [0.5, 0.5]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.1, 0.15, 0.1]} ]
})";

using test::Outcome;
using test::runProgram;

// A fresh folder named after the test, with `leaf` appended.
std::string testDir(const std::string& leaf) {
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path dir = fs::path(::testing::TempDir()) / (name + "-" + leaf);
  fs::remove_all(dir);
  return dir.string();
}

// Runs the tiny scene into a fresh folder (5 frames) and returns the folder.
std::string tinyRun(const std::string& extraArgs = "") {
  const std::string scene = testDir("scene.json"), out = testDir("run");
  std::ofstream(scene) << kTinyScene;
  const Outcome r = runProgram("run " + scene + " --out " + out + " --quiet " + extraArgs);
  EXPECT_EQ(r.status, 0) << r.output;
  return out;
}

std::pair<unsigned, unsigned> pngSize(const std::string& path) {
  const PngFile file = readPng(path);
  return {file.width, file.height};
}

}  // namespace

TEST(RenderCli, RendersEveryFrameAtTheRequestedSize) {
  const std::string run = tinyRun();
  const Outcome r = runProgram("render " + run + " --size 80x60 --threads 2");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* name : {"frame_00000.png", "frame_00004.png"})
    EXPECT_EQ(pngSize(run + "/images/" + name), (std::pair{80u, 60u})) << name;
}

TEST(RenderCli, RenderRunFrameGivesTheImageTheCommandWrites) {
  const std::string run = tinyRun();
  ASSERT_EQ(runProgram("render " + run + " --size 96x64").status, 0);
  RenderSettings settings;
  settings.width = 96;
  settings.height = 64;
  const Image last = renderRunFrame(run, listFrames(run).back().number, settings);
  EXPECT_TRUE(readPng(run + "/images/frame_00004.png").rgb == last.bytes());
  EXPECT_THROW(renderRunFrame(run, 5, settings), InputError);
}

TEST(RenderCli, RunWithRenderWritesAnImagePerFrame) {
  const std::string run = tinyRun("--render");
  for (int f = 0; f < 5; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "/images/frame_%05d.png", f);
    EXPECT_EQ(pngSize(run + name), (std::pair{960u, 540u})) << name;
  }
}

TEST(RenderCli, RunWithRenderOfASceneWithoutPlyFramesSaysSoBeforeWriting) {
  const std::string scene = testDir("scene.json"), out = testDir("run");
  std::ofstream(scene) << kTinyScene;
  const Outcome r = runProgram("run " + scene + " --out " + out + " --quiet --render --set 'output.formats=[]'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--render"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCli, BadInputIsExitTwoNamingTheOptionOrFolder) {
  const std::string run = tinyRun();
  for (const auto& [args, named] : {std::pair<std::string, std::string>{"--size 80by60", "--size"},
                                    {"--size 0x60", "--size"},
                                    {"--camera 1,2,3", "--camera"},
                                    {"--every 0", "--every"}}) {
    const Outcome r = runProgram("render " + run + " " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(named), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(run + "/images"));
  const std::string missing = testDir("missing");
  const Outcome r = runProgram("render " + missing);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
  fs::create_directories(missing);
  EXPECT_EQ(runProgram("render " + missing).status, 2);  // a folder without frames
}

TEST(RenderCli, VideoWithoutFfmpegSaysHowToGetItAfterWritingTheImages) {
  const std::string run = tinyRun(), emptyPath = testDir("bin");
  fs::create_directories(emptyPath);
  const Outcome r = runProgram("render " + run + " --size 32x32 --video " + run + "/run.mp4", "env PATH=" + emptyPath);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("apt-get install ffmpeg"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(run + "/images/frame_00004.png"));
}

TEST(RenderCli, VideoStreamsTheRenderedImagesToFfmpeg) {
  // A stand-in ffmpeg that keeps what it is sent in its last argument, the output file.
  const std::string run = tinyRun(), bin = testDir("bin");
  fs::create_directories(bin);
  std::ofstream(bin + "/ffmpeg") << "#!/bin/sh\nfor last; do :; done\ncat > \"$last\"\n";
  fs::permissions(bin + "/ffmpeg", fs::perms::owner_all);
  const Outcome r = runProgram("render " + run + " --size 32x32 --every 2 --video " + run + "/run.mp4",
                               "env PATH=" + bin + ":/usr/bin:/bin");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(run + "/run.mp4", std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  const std::string sent = s.str(), signature = "\x89PNG\r\n\x1a\n";
  int images = 0;
  for (std::size_t at = sent.find(signature); at != std::string::npos; at = sent.find(signature, at + 1)) ++images;
  EXPECT_EQ(images, 3);  // frames 0, 2 and 4
  EXPECT_EQ(sent.rfind(signature, 0), 0u);
}
