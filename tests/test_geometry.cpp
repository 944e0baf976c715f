// The geometry layer (src/geometry): transforms, the shapes' inside tests, distances and
// volumes against analytic values and brute force, lattice fills, and wall shells without
// holes whose density is as even along curved walls as measured in shell_sampling.hpp.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <numbers>
#include <random>

#include "core/packed_normal.hpp"
#include "geometry/lattice_fill.hpp"
#include "geometry/primitives.hpp"
#include "geometry/revolution_shape.hpp"
#include "geometry/shell_sampling.hpp"
#include "geometry/transformed_shape.hpp"
#include "geometry/triangle_geometry.hpp"
#include "geometry/triangle_mesh.hpp"
#include "kernels/cubic_spline.hpp"
#include "test_support.hpp"

using namespace mixsph;

namespace {

constexpr double kSpacing = 0.005;  // the brief's scene spacing (m)
constexpr double kPi = std::numbers::pi;

std::string bunnyPath() {
  return test::sourceDir() + "/data/bunny.obj";
}

// The bunny, about 10 units tall in its file, at 0.02 m per unit: 0.19 m tall.
const TriangleMesh& bunny() {
  static const TriangleMesh mesh = TriangleMesh::loadObj(bunnyPath()).transformed(Transform::scaling(0.02));
  return mesh;
}

// A wine-glass-like vessel: floor, a bowl widening upwards, 2 spacings of wall.
RevolutionShape glass() {
  return RevolutionShape({{0, 0}, {0.03, 0}, {0.035, 0.06}, {0.045, 0.12}}, 2 * kSpacing);
}

Vec3d randomIn(const Aabb& box, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  return {box.lo.x + u(rng) * box.extent().x, box.lo.y + u(rng) * box.extent().y, box.lo.z + u(rng) * box.extent().z};
}

// Surface points: random points near the surface moved to their nearest surface point.
std::vector<Vec3d> surfacePoints(const Shape& shape, int n, unsigned seed) {
  std::mt19937 rng(seed);
  const Aabb box = shape.bounds().expanded(2 * kSpacing);
  std::vector<Vec3d> points;
  while (int(points.size()) < n) {
    const Vec3d p = randomIn(box, rng);
    const DistanceAndGradient dg = shape.distanceAndGradient(p);
    if (std::abs(dg.distance) < 2 * kSpacing) points.push_back(p - dg.gradient * dg.distance);
  }
  return points;
}

double nearestDistance(const std::vector<Vec3>& samples, const Vec3d& p) {
  double best = 1e300;
  for (const Vec3& x : samples) best = std::min(best, squaredNorm(Vec3d(x) - p));
  return std::sqrt(best);
}

double closestPair(const std::vector<Vec3>& points) {
  double best = 1e300;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j)
      best = std::min(best, squaredNorm(Vec3d(points[i] - points[j])));
  return std::sqrt(best);
}

// Ray casting against every triangle (Moller-Trumbore), a majority of three rays: the
// reference the winding number is compared with.
bool insideByRays(const MeshData& mesh, const Vec3d& p) {
  const Vec3d directions[3] = {{0.5773, 0.5774, 0.5773}, {-0.2673, 0.8018, -0.5345}, {0.7071, -0.0012, -0.7071}};
  int votes = 0;
  for (const Vec3d& d : directions) {
    int crossings = 0;
    for (const auto& t : mesh.triangles) {
      const Vec3d a = mesh.vertices[t[0]], e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
      const Vec3d h = cross(d, e2);
      const double det = dot(e1, h);
      if (std::abs(det) < 1e-14) continue;
      const Vec3d sv = p - a;
      const double u = dot(sv, h) / det, v = dot(d, cross(sv, e1)) / det, along = dot(e2, cross(sv, e1)) / det;
      if (u >= 0 && v >= 0 && u + v <= 1 && along > 0) ++crossings;
    }
    votes += crossings % 2;
  }
  return votes >= 2;
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

template <class Fn>
void expectInputError(Fn&& fn, const std::vector<std::string>& phrases) {
  try {
    fn();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    for (const std::string& phrase : phrases)
      EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what() << " lacks '" << phrase << "'";
  }
}

// The wall's part of the density, sum_b V_b W(|x - x_b|) with h = 2 s, at the given points.
std::vector<double> wallDensity(const ShellSamples& wall, const std::vector<Vec3d>& at) {
  const CubicSplineKernel kernel(Real(2 * kSpacing));
  std::vector<double> sums;
  for (const Vec3d& x : at) {
    double sum = 0;
    for (std::size_t b = 0; b < wall.x.size(); ++b) sum += wall.volume[b] * kernel.W(Real(norm(x - Vec3d(wall.x[b]))));
    sums.push_back(sum);
  }
  return sums;
}

double standardDeviation(const std::vector<double>& v) {
  double mean = 0, square = 0;
  for (double x : v) mean += x / v.size();
  for (double x : v) square += (x - mean) * (x - mean) / v.size();
  return std::sqrt(square);
}

}  // namespace

TEST(Transform, InverseUndoesItAndNormalsStayNormal) {
  const Transform t = Transform::fromParts({2, 3, 0.5}, {1, 2, 3}, 37, {1, -2, 3});
  const Transform inv = t.inverse();
  for (const Vec3d& p : {Vec3d(0, 0, 0), Vec3d(1, 2, 3), Vec3d(-4, 0.5, 7)}) {
    const Vec3d back = inv.applyToPoint(t.applyToPoint(p));
    EXPECT_NEAR(norm(back - p), 0, 1e-12);
  }
  // A normal maps to a normal of the mapped surface: orthogonal to every mapped tangent.
  const Vec3d n = Vec3d(1, 1, 1) / std::sqrt(3.0), tangent(1, -1, 0);
  EXPECT_NEAR(dot(t.applyToNormal(n), t.applyToVector(tangent)), 0, 1e-12);
  EXPECT_NEAR(norm(t.applyToNormal(n)), 1, 1e-12);
  EXPECT_NEAR(t.volumeScale(), 3, 1e-12);
  EXPECT_FALSE(t.isSimilarity());
  // A quarter turn about z takes x to y; scale, then rotate, then translate.
  const Transform quarter = Transform::fromParts({2, 2, 2}, {0, 0, 1}, 90, {0, 0, 1});
  EXPECT_NEAR(norm(quarter.applyToPoint({1, 0, 0}) - Vec3d(0, 2, 1)), 0, 1e-12);
  EXPECT_TRUE(quarter.isSimilarity());
  EXPECT_NEAR(quarter.uniformScale(), 2, 1e-12);
  EXPECT_TRUE(Transform::scaling({-1, 1, 1}).flipsOrientation());
  expectInputError([] { Transform::rotation({0, 0, 0}, 10); }, {"axis"});
  expectInputError([] { Transform::scaling({1, 0, 1}); }, {"scale"});
}

TEST(Primitives, DistancesAndVolumesAreTheAnalyticOnes) {
  const BoxShape box({0, 0, 0}, {1, 2, 3});
  EXPECT_DOUBLE_EQ(box.signedDistance({0.5, 1, 1.5}), -0.5);
  EXPECT_DOUBLE_EQ(box.signedDistance({2, 1, 1.5}), 1);
  EXPECT_DOUBLE_EQ(box.signedDistance({2, 3, 1.5}), std::sqrt(2.0));  // beyond an edge
  EXPECT_DOUBLE_EQ(box.signedDistance({-1, -2, -2}), 3);              // beyond a corner
  EXPECT_TRUE(box.contains({1, 2, 3}));
  EXPECT_FALSE(box.contains({1.01, 1, 1}));
  EXPECT_DOUBLE_EQ(box.volume(), 6);

  const SphereShape sphere({1, 1, 1}, 0.5);
  EXPECT_DOUBLE_EQ(sphere.signedDistance({1, 1, 1}), -0.5);
  EXPECT_DOUBLE_EQ(sphere.signedDistance({1, 3, 1}), 1.5);
  EXPECT_NEAR(sphere.volume(), 4.0 / 3 * kPi / 8, 1e-15);

  // Axis along (1, 1, 0): the local (r, z) of a point are known.
  const Vec3d a = Vec3d(1, 1, 0) / std::sqrt(2.0), radial(0, 0, 1);
  const CylinderShape cylinder({0, 0, 0}, {1, 1, 0}, 1, 2);
  EXPECT_NEAR(cylinder.signedDistance(a * 1.0), -1, 1e-12);                     // as far from side and ends
  EXPECT_NEAR(cylinder.signedDistance(a * 1.0 + radial * 0.25), -0.75, 1e-12);  // nearer the side
  EXPECT_NEAR(cylinder.signedDistance(a * 1.0 + radial * 3.0), 2, 1e-12);
  EXPECT_NEAR(cylinder.signedDistance(a * 3.0 + radial * 2.0), std::sqrt(2.0), 1e-12);  // beyond the rim
  EXPECT_NEAR(cylinder.signedDistance(a * -0.5), 0.5, 1e-12);
  EXPECT_NEAR(cylinder.volume(), 2 * kPi, 1e-12);
  const DistanceAndGradient g = cylinder.distanceAndGradient(a * 1.0 + radial * 3.0);
  EXPECT_NEAR(norm(g.gradient - radial), 0, 1e-12);
  for (const Aabb& b : {box.bounds(), sphere.bounds(), cylinder.bounds()}) EXPECT_FALSE(b.empty());
  expectInputError([] { SphereShape({0, 0, 0}, -1); }, {"radius"});
}

TEST(Primitives, TransformedShapesKeepExactInsideTestsVolumesAndSimilarDistances) {
  const Transform t = Transform::fromParts({2, 2, 2}, {0, 1, 0}, 30, {1, 0, 0});
  const TransformedShape sphere(std::make_unique<SphereShape>(Vec3d(0, 0, 0), 1), t);
  EXPECT_NEAR(sphere.signedDistance({1, 0, 0}), -2, 1e-12);
  EXPECT_NEAR(sphere.signedDistance({1, 5, 0}), 3, 1e-12);
  EXPECT_NEAR(sphere.volume(), 4.0 / 3 * kPi * 8, 1e-9);
  // A per-axis scale keeps a box a box, and its distance across a face exact.
  const TransformedShape box(std::make_unique<BoxShape>(Vec3d(-1, -1, -1), Vec3d(1, 1, 1)),
                             Transform::scaling({1, 3, 0.5}));
  EXPECT_NEAR(box.signedDistance({0, 4, 0}), 1, 1e-12);
  EXPECT_NEAR(box.signedDistance({0, 0, 0.25}), -0.25, 1e-12);
  EXPECT_TRUE(box.contains({0.9, 2.9, 0.4}));
  EXPECT_FALSE(box.contains({0, 0, 0.6}));
  EXPECT_NEAR(box.volume(), 8 * 1.5, 1e-12);
}

TEST(Revolution, ACupProfileWithoutThicknessIsACylinder) {
  const double R = 0.04, H = 0.1;
  const RevolutionShape cup({{0, 0}, {R, 0}, {R, H}}, 0, {0, 0, 0}, {0, 0, 1});
  const CylinderShape cylinder({0, 0, 0}, {0, 0, 1}, R, H);
  std::mt19937 rng(3);
  for (int i = 0; i < 2000; ++i) {
    const Vec3d p = randomIn(cylinder.bounds().expanded(0.02), rng);
    ASSERT_EQ(cup.contains(p), cylinder.contains(p));
    ASSERT_NEAR(cup.signedDistance(p), cylinder.signedDistance(p), 1e-12);
  }
  EXPECT_NEAR(cup.volume(), kPi * R * R * H, 1e-15);
}

TEST(Revolution, AWallOfThicknessTIsTheOffsetOfTheInnerSurface) {
  // A cup of inner radius R and height H with walls t thick: the cylinder (R + t, H + t) less
  // the cavity (R, H); its floor closes on the axis.
  const double R = 0.04, H = 0.1, t = 0.01;
  const RevolutionShape cup({{0, 0}, {R, 0}, {R, H}}, t);
  EXPECT_NEAR(cup.volume(), kPi * ((R + t) * (R + t) * (H + t) - R * R * H), 1e-12);
  EXPECT_NEAR(cup.cavity().volume(), kPi * R * R * H, 1e-15);
  EXPECT_NEAR(cup.signedDistance({0, -t / 2, 0}), -t / 2, 1e-12);  // in the floor, on the axis
  EXPECT_NEAR(cup.signedDistance({0, 0.03, R + t / 2}), -t / 2, 1e-12);
  EXPECT_NEAR(cup.signedDistance({0, 0.05, 0}), R, 1e-12);  // the cavity's middle: nearest the side
  EXPECT_NEAR(cup.signedDistance({0, H + 0.02, 0}), 0.02 * std::sqrt(1 + std::pow(R / 0.02, 2)), 1e-12);
  EXPECT_FALSE(cup.contains({0.01, 0.05, 0}));
  // The points' order does not matter: the wall goes away from the region the profile encloses.
  EXPECT_NEAR(RevolutionShape({{R, H}, {R, 0}, {0, 0}}, t).volume(), cup.volume(), 1e-15);
}

TEST(Revolution, FillsOfAConeAndAGlassMatchTheirVolumes) {
  const RevolutionShape cone({{0.05, 0}, {0, 0.1}}, 0);
  EXPECT_NEAR(cone.volume(), kPi * 0.05 * 0.05 * 0.1 / 3, 1e-15);
  const double s = 0.0025;
  for (const RevolutionShape& shape : {cone, glass(), glass().cavity()}) {
    const std::vector<Vec3> fill = fillLattice(shape, Lattice{{0.0003, 0.0007, 0.0011}, s});
    EXPECT_NEAR(fill.size() * s * s * s / shape.volume(), 1, 0.02);
  }
}

TEST(Revolution, BadProfilesAreRefusedSayingWhy) {
  expectInputError([] { RevolutionShape({{0.01, 0}}, 0); }, {"at least two points"});
  expectInputError([] { RevolutionShape({{0, 0}, {-0.01, 0.05}}, 0); }, {"crosses the axis", "point 1"});
  expectInputError([] { RevolutionShape({{0.02, 0}, {0, 0.05}, {0.02, 0.1}}, 0); }, {"touches the axis"});
  expectInputError([] { RevolutionShape({{0, 0}, {0.04, 0}, {0.01, 0.05}, {0.04, 0.01}}, 0); }, {"crosses itself"});
  expectInputError([] { RevolutionShape({{0, 0}, {0.04, 0}}, 0); }, {"encloses no area"});
  expectInputError([] { RevolutionShape({{0, 0}, {0.04, 0}}, -1); }, {"thickness"});
}

TEST(TriangleMesh, TheBunnyIsClosedAndItsWindingNumberAgreesWithRayCasting) {
  const TriangleMesh& mesh = bunny();
  EXPECT_TRUE(mesh.defects().closed()) << mesh.defects().describe();
  EXPECT_EQ(mesh.data().triangles.size(), 3674u);
  EXPECT_EQ(mesh.data().vertices.size(), 1839u);
  EXPECT_NEAR(mesh.bounds().extent().y, 0.193, 0.001);
  std::mt19937 rng(5);
  int inside = 0;
  double worst = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3d p = randomIn(mesh.bounds(), rng);
    const bool rays = insideByRays(mesh.data(), p);
    ASSERT_EQ(mesh.contains(p), rays) << "at (" << p.x << ", " << p.y << ", " << p.z << ")";
    inside += rays;
    worst = std::max(worst, std::abs(mesh.windingNumber(p) - mesh.bvh().exactWindingNumber(p)));
  }
  EXPECT_GT(inside, 100);
  EXPECT_LT(worst, 0.1);  // the far field's error, far below the 1/2 the test decides at
}

TEST(TriangleMesh, DistancesAreToTheNearestTriangleSignedByTheInsideTest) {
  const TriangleMesh& mesh = bunny();
  const MeshData& data = mesh.data();
  std::mt19937 rng(9);
  for (int i = 0; i < 200; ++i) {
    const Vec3d p = randomIn(mesh.bounds().expanded(0.02), rng);
    double nearest = 1e300;
    for (const auto& t : data.triangles)
      nearest = std::min(
          nearest, norm(closestPointOnTriangle(p, data.vertices[t[0]], data.vertices[t[1]], data.vertices[t[2]]) - p));
    const DistanceAndGradient dg = mesh.distanceAndGradient(p);
    ASSERT_NEAR(std::abs(dg.distance), nearest, 1e-12);
    ASSERT_EQ(dg.distance < 0, mesh.contains(p));
    ASSERT_NEAR(norm(dg.gradient), 1, 1e-12);
  }
  // The pseudonormal's sign is the winding number's, also a hair's breadth from the surface.
  for (const Vec3d& q : surfacePoints(mesh, 500, 10)) {
    const Vec3d g = mesh.distanceAndGradient(q + Vec3d(1e-9, 2e-9, 3e-9)).gradient;
    for (double offset : {-1e-5, 1e-5})
      ASSERT_EQ(mesh.signedDistance(q + g * offset) < 0, mesh.contains(q + g * offset));
  }
}

TEST(TriangleMesh, ItsFillHoldsItsVolume) {
  const TriangleMesh& mesh = bunny();
  const std::vector<Vec3> fill = fillLattice(mesh, Lattice{{0, 0, 0}, kSpacing});
  EXPECT_NEAR(fill.size() * std::pow(kSpacing, 3) / mesh.volume(), 1, 0.03);
  // A lattice: no two points nearer than s (0.9 s asked), all inside.
  EXPECT_GT(closestPair(fill), 0.9 * kSpacing);
  for (const Vec3& p : fill) ASSERT_TRUE(mesh.contains(Vec3d(p)));
  // The same points whatever the thread count.
  EXPECT_EQ(fillLattice(mesh, Lattice{{0, 0, 0}, kSpacing}, ExecutionPolicy{2}), fill);
}

TEST(TriangleMesh, MissingUnreadableAndOpenFilesAreNamed) {
  expectInputError([] { TriangleMesh::loadObj("/nonexistent/cup.obj"); }, {"/nonexistent/cup.obj", "does not exist"});
  const std::string garbage = test::testPath("garbage.obj");
  writeFile(garbage, "this is not\na mesh\n");
  expectInputError([&] { TriangleMesh::loadObj(garbage); }, {garbage, "no triangle"});
  // The bunny less its first triangle: a hole of three boundary edges.
  std::ifstream in(bunnyPath());
  std::string line, text;
  bool dropped = false;
  while (std::getline(in, line)) {
    if (!dropped && line.rfind("f ", 0) == 0) {
      dropped = true;
      continue;
    }
    text += line + "\n";
  }
  const std::string open = test::testPath("open.obj");
  writeFile(open, text);
  expectInputError([&] { TriangleMesh::loadObj(open); }, {open, "not closed", "3 boundary edges"});
  const TriangleMesh allowed = TriangleMesh::loadObj(open, MeshCheck::AllowOpen);
  EXPECT_EQ(allowed.defects().boundaryEdges, 3u);
  expectInputError([&] { (void)allowed.volume(); }, {open, "not closed"});
  // The winding number closes the small hole: the inside test still works.
  EXPECT_TRUE(allowed.contains({0, 3, 0}));
}

// Every surface point of a sphere, a cylinder, the glass and the bunny lies within s of a sample
// (the flat lattice wall: sqrt(3)/2 s); no two samples are nearer than the half spacing;
// normals point into the fluid.
TEST(ShellSampling, WallsHaveNoHoleWiderThanTheSpacing) {
  const SphereShape sphere({0, 0, 0}, 0.05);
  const CylinderShape cylinder({0, 0, 0}, {0, 1, 0}, 0.05, 0.1);
  const RevolutionShape vessel = glass();
  struct Case {
    const char* name;
    const Shape& shape;
    FluidSide side;
  };
  for (const Case& c :
       {Case{"sphere container", sphere, FluidSide::Inside}, Case{"sphere obstacle", sphere, FluidSide::Outside},
        Case{"cylinder container", cylinder, FluidSide::Inside}, Case{"glass", vessel, FluidSide::Outside},
        Case{"bunny", bunny(), FluidSide::Outside}}) {
    SCOPED_TRACE(c.name);
    const ShellSamples wall = sampleShell(c.shape, Lattice{{0, 0, 0}, kSpacing}, c.side);
    double widest = 0;
    for (const Vec3d& q : surfacePoints(c.shape, 2000, 11)) widest = std::max(widest, nearestDistance(wall.x, q));
    EXPECT_LE(widest, kSpacing);
    EXPECT_GE(closestPair(wall.x), 0.45 * kSpacing);
    for (std::size_t b = 0; b < wall.x.size(); ++b) {
      const Vec3d x(wall.x[b]), n(wall.normal[b]);
      ASSERT_NEAR(norm(n), 1, 1e-5);
      // Stepping along the normal leaves the wall: the fluid side's signed distance falls.
      const double inWall = c.side == FluidSide::Inside ? 1 : -1;
      ASSERT_LT(inWall * c.shape.signedDistance(x + n * (0.1 * kSpacing)), inWall * c.shape.signedDistance(x));
      ASSERT_GT(wall.volume[b], 0);
    }
  }
}

// The measure the method was picked by: the wall's density at s/2 from a curved wall, along it.
TEST(ShellSampling, RelaxedWallsGiveAnEvenDensityAlongCurvedWalls) {
  const SphereShape sphere({0, 0, 0}, 0.05);
  std::vector<Vec3d> probes;
  for (const Vec3d& q : surfacePoints(sphere, 400, 13)) probes.push_back(q * (1 - 0.5 * kSpacing / 0.05));
  ShellOptions lattice;
  lattice.method = ShellMethod::Lattice;
  const Lattice grid{{0, 0, 0}, kSpacing};
  const double relaxed = standardDeviation(wallDensity(sampleShell(sphere, grid, FluidSide::Inside), probes));
  const double staircase =
      standardDeviation(wallDensity(sampleShell(sphere, grid, FluidSide::Inside, lattice), probes));
  EXPECT_LT(relaxed, 0.003);
  EXPECT_GT(staircase, 10 * relaxed);
}

TEST(ShellSampling, IsTheSameWhateverTheThreadCount) {
  const SphereShape sphere({0.001, 0, 0}, 0.03);
  const ShellSamples one =
      sampleShell(sphere, Lattice{{0, 0, 0}, kSpacing}, FluidSide::Outside, {}, ExecutionPolicy{1});
  const ShellSamples two =
      sampleShell(sphere, Lattice{{0, 0, 0}, kSpacing}, FluidSide::Outside, {}, ExecutionPolicy{2});
  EXPECT_EQ(one.x, two.x);
  EXPECT_EQ(one.volume, two.volume);
}

// The walls keep their normals in 4 bytes (octahedral): a tank's face normals come back
// exactly, every other direction within 1e-4 (the distance of the unit vectors, about the angle
// in rad: 6.4e-5 at worst over a million random ones, 4.3e-5 for a tank's edges and corners), as
// a unit vector; opposite directions stay opposite.
TEST(PackedNormal, KeepsEveryDirectionWithinATenthOfAMilliradian) {
  for (int d = 0; d < 3; ++d)
    for (Real s : {Real(1), Real(-1)}) {
      Vec3 n;
      (d == 0 ? n.x : d == 1 ? n.y : n.z) = s;
      const Vec3 back = unpackNormal(packNormal(n));
      EXPECT_EQ(back.x, n.x);
      EXPECT_EQ(back.y, n.y);
      EXPECT_EQ(back.z, n.z);
    }
  auto error = [](const Vec3& a, const Vec3& b) { return norm(Vec3d(a) - Vec3d(b)); };
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) {
        if (a == 0 && b == 0 && c == 0) continue;
        const Vec3 n = Vec3(Real(a), Real(b), Real(c)) / std::sqrt(Real(a * a + b * b + c * c));
        EXPECT_LT(error(unpackNormal(packNormal(n)), n), 1e-4) << a << b << c;
      }
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  double worst = 0;
  for (int k = 0; k < 100000; ++k) {
    const Vec3d r(g(rng), g(rng), g(rng));
    const Vec3 n(r / std::sqrt(dot(r, r)));
    const Vec3 back = unpackNormal(packNormal(n));
    EXPECT_NEAR(norm(Vec3d(back)), 1.0, 1e-6);
    worst = std::max(worst, error(back, n));
    EXPECT_LT(error(unpackNormal(packNormal(-n)), -back), 1e-6);
    // The direction the force loop reads: the normal times a length between 1 / sqrt(3) and 1.
    const Vec3 m = unpackDirection(packNormal(n));
    EXPECT_LT(error(m / norm(m), back), 1e-6);
    EXPECT_GE(norm(m), Real(0.577));
    EXPECT_LE(norm(m), Real(1.000001));
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(worst, 1e-6);  // quantised indeed: 16 bits per coordinate, not the float itself
}
