#include "geometry/shell_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/error.hpp"
#include "geometry/point_grid.hpp"

namespace mixsph {

namespace {

// Constants of the Relaxed method, chosen by the measurements in shell_sampling.hpp; lengths
// in spacings.
constexpr double kJitter = 0.5;         // seed offsets, uniform in +-kJitter/2 per axis
constexpr double kSeedMerge = 0.15;     // seeds this close are one: the kernel gradient vanishes
                                        // at r = 0 and would not part them
constexpr double kRelaxSupport = 2;     // h of the relaxation kernel
constexpr double kRelaxStep = 0.5;      // step per iteration, times s^5 / h^4 |grad W|; at 1 it oscillates
constexpr double kRelaxMaxMove = 0.25;  // largest move per iteration
constexpr int kSettleIterations = 10;   // relaxation around the samples that fill holes
constexpr double kSmallStep = 0.05;     // a step inwards this small (of the target depth) needs no check
constexpr double kHoleStart = 0.6;      // surface points this far from every sample look for a hole
constexpr double kHoleRadius = 0.95;    // a surface point farther than this from every sample gets one
constexpr double kMinSeparation = 0.5;  // the closest two samples may be (but see fillHoles)

// A sample being placed: position, normal from the wall into the fluid, layer.
struct Sample {
  Vec3d x, normal;
  int layer;
  bool pinned = false;  // placed to fill a hole: stays where it is
};

// Depth below the fluid's surface (positive in the wall) and the normal into the fluid.
struct Depth {
  double depth;
  Vec3d normal;
};
Depth depthBelow(const Shape& shape, FluidSide side, const Vec3d& x) {
  const DistanceAndGradient dg = shape.distanceAndGradient(x);
  return side == FluidSide::Inside ? Depth{dg.distance, -dg.gradient} : Depth{-dg.distance, dg.gradient};
}

// Moves the sample along the distance gradient to depth `target`. Where the wall is too thin
// for that depth, the move would cross its middle and come nearer to the opposite face; then it
// goes halfway, a few times over: towards the middle.
void placeAtDepth(const Shape& shape, FluidSide side, double target, Sample& c) {
  const Depth d = depthBelow(shape, side, c.x);
  c.normal = d.normal;
  Vec3d step = -d.normal * (target - d.depth);
  // Towards the surface there is no opposite face to cross; a small step inwards (a sample
  // kept on its layer while it relaxes) crosses one only in a wall thinner than 2 target,
  // where the sample sits in the middle already and the step is not small.
  if (target <= d.depth + kSmallStep * target) {
    c.x += step;
    return;
  }
  for (int halving = 0; halving < 4; ++halving, step *= 0.5) {
    const Depth there = depthBelow(shape, side, c.x + step);
    if (dot(there.normal, d.normal) > 0) {
      c.x += step;
      c.normal = there.normal;
      return;
    }
  }
}

// A deterministic number in [0, 1) per lattice cell and axis: the indices mixed as splitmix64
// mixes.
double cellHash(long i, long j, long k, int axis) {
  std::uint64_t h = std::uint64_t(i) * 0x9E3779B97F4A7C15ull ^ std::uint64_t(j) * 0xC2B2AE3D27D4EB4Full ^
                    std::uint64_t(k) * 0x165667B19E3779F9ull ^ std::uint64_t(axis + 1) * 0x27D4EB2F165667C5ull;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return double(h >> 11) * 0x1.0p-53;
}

// Samples of the same layer and the same side of a thin wall push each other.
bool sameSheet(const Sample& a, const Sample& b) {
  return a.layer == b.layer && dot(a.normal, b.normal) > -0.5;
}

PointGrid gridOf(const std::vector<Sample>& samples, double cell) {
  PointGrid grid(cell);
  for (std::size_t i = 0; i < samples.size(); ++i) grid.insert(samples[i].x, Index(i));
  return grid;
}

// The cubic spline of support h without its factor 8 / (pi h^3), and its derivative by q.
double splineShape(double q) {
  const double a = std::max(1 - q, 0.0), b = std::max(0.5 - q, 0.0);
  return 2 * a * a * a - 8 * b * b * b;
}
double splineSlope(double q) {
  const double a = std::max(1 - q, 0.0), b = std::max(0.5 - q, 0.0);
  return 24 * b * b - 6 * a * a;
}

// A point of the surface the fluid touches, with the normal into the fluid there.
struct SurfacePoint {
  Vec3d x, normal;
};

// The lattice cells whose (jittered) centre lies in the wall's band, each at its layer's depth
// (Relaxed) or where it is (Lattice), in lattice order; and the nearest surface points of the
// cells within a spacing of the surface on either side (a net over the surface, about 2 points
// per s^2, denser on convex edges, onto which the cells beyond them project).
struct Seeds {
  std::vector<Sample> samples;
  std::vector<SurfacePoint> surface;
};
Seeds seed(const Shape& shape, const Lattice& lattice, FluidSide side, int layers, bool snap,
           const ExecutionPolicy& policy) {
  const double s = lattice.spacing;
  const Aabb region =
      side == FluidSide::Inside ? shape.bounds().expanded((layers + 1) * s) : shape.bounds().expanded(s);
  long first[3], last[3];
  lattice.indexRange(region, first, last);
  const std::size_t n = std::max(0L, last[2] - first[2] + 1);
  std::vector<Seeds> planes(n);
  forEachParticle(policy, Index(n), [&](Index plane) {
    const long k = first[2] + long(plane);
    for (long j = first[1]; j <= last[1]; ++j)
      for (long i = first[0]; i <= last[0]; ++i) {
        Vec3d p = lattice.point(i, j, k);
        if (snap)
          for (int d = 0; d < 3; ++d) p[d] += kJitter * (cellHash(i, j, k, d) - 0.5) * s;
        const Depth d = depthBelow(shape, side, p);
        if (snap && std::abs(d.depth) < s) planes[plane].surface.push_back({p + d.normal * d.depth, d.normal});
        if (!(d.depth > 0 && d.depth <= layers * s)) continue;
        Sample c{p, d.normal, int(std::ceil(d.depth / s)) - 1};
        if (snap) placeAtDepth(shape, side, (c.layer + 0.5) * s, c);
        planes[plane].samples.push_back(c);
      }
  });
  Seeds seeds;
  for (const Seeds& plane : planes) {
    seeds.samples.insert(seeds.samples.end(), plane.samples.begin(), plane.samples.end());
    seeds.surface.insert(seeds.surface.end(), plane.surface.begin(), plane.surface.end());
  }
  return seeds;
}

// Keeps, in order, every sample not closer than r to one kept before it.
std::vector<Sample> merge(const std::vector<Sample>& in, double r) {
  PointGrid kept(r);
  std::vector<Sample> out;
  for (const Sample& c : in) {
    bool clear = true;
    kept.forNear(c.x, [&](Index j) { clear &= squaredNorm(out[j].x - c.x) >= r * r; });
    if (!clear) continue;
    kept.insert(c.x, Index(out.size()));
    out.push_back(c);
  }
  return out;
}

// One step of every sample down the gradient of its sheet's kernel density, tangentially, then
// back onto its layer's offset surface: samples spread until each sees the same kernel sum.
void relax(const Shape& shape, FluidSide side, double s, std::vector<Sample>& samples, const ExecutionPolicy& policy) {
  const double h = kRelaxSupport * s;
  const double scale = kRelaxStep * std::pow(s, 5) / std::pow(h, 4) * 8 / std::numbers::pi;
  const PointGrid grid = gridOf(samples, h);
  std::vector<Sample> moved = samples;
  forEachParticle(policy, Index(samples.size()), [&](Index i) {
    const Sample& c = samples[i];
    if (c.pinned) return;
    Vec3d push;
    grid.forNear(c.x, [&](Index j) {
      const Vec3d x_ij = c.x - samples[j].x;
      const double r = norm(x_ij);
      if (j != i && r > 0 && r < h && sameSheet(c, samples[j])) push -= x_ij * (splineSlope(r / h) / r);
    });
    push *= scale;
    push -= c.normal * dot(push, c.normal);
    const double length = norm(push), limit = kRelaxMaxMove * s;
    if (length > limit) push *= limit / length;
    moved[i].x += push;
    placeAtDepth(shape, side, (c.layer + 0.5) * s, moved[i]);
  });
  samples.swap(moved);
}

// Relaxation spreads each layer evenly over its offset surface, which is smaller than the
// surface on convex bumps and has a crease farther than s/2 inside a sharp convex edge: there,
// surface points can end up farther than s from every sample. From each point of the surface
// net not well covered, a few steps along the surface away from the nearest sample find the
// middle of the gap; a gap wider than kHoleRadius s gets a sample s/2 below its middle along
// the normal (on a sharp edge: on the bisector, shallower than s/2), pinned there.
void fillHoles(const Shape& shape, FluidSide side, const std::vector<SurfacePoint>& net, double s,
               std::vector<Sample>& samples) {
  PointGrid grid = gridOf(samples, 1.5 * s);
  std::vector<Sample> added;
  auto at = [&](Index j) -> const Vec3d& { return j < samples.size() ? samples[j].x : added[j - samples.size()].x; };
  // The nearest sample to x within 1.5 s (or none: then x lies in a hole of its own).
  auto nearest = [&](const Vec3d& x, Vec3d& from) {
    double best = 2.25 * s * s;
    from = x;
    grid.forNear(x, [&](Index j) {
      const double d2 = squaredNorm(at(j) - x);
      if (d2 < best) {
        best = d2;
        from = at(j);
      }
    });
    return std::sqrt(best);
  };
  for (const SurfacePoint& start : net) {
    SurfacePoint q = start;
    Vec3d from;
    double gap = nearest(q.x, from);
    if (gap <= kHoleStart * s) continue;
    for (double step = 0.15 * s; step > 0.02 * s;) {
      Vec3d away = q.x - from;
      away -= q.normal * dot(away, q.normal);
      if (!(norm(away) > 0)) break;
      const Depth d = depthBelow(shape, side, q.x + away * (step / norm(away)));
      const SurfacePoint next{q.x + away * (step / norm(away)) + d.normal * d.depth, d.normal};
      Vec3d nextFrom;
      const double nextGap = nearest(next.x, nextFrom);
      if (nextGap > gap) {
        q = next;
        gap = nextGap;
        from = nextFrom;
      } else {
        step *= 0.5;
      }
    }
    if (gap <= kHoleRadius * s) continue;
    // s/2 below the surface, or less in a wall thinner than s: not past its middle.
    Vec3d x = q.x - q.normal * (0.5 * s);
    for (int halving = 0; halving < 4; ++halving) {
      const Depth d = depthBelow(shape, side, x);
      if (d.depth > 0 && dot(d.normal, q.normal) > 0) break;
      x = (x + q.x) * 0.5;
    }
    grid.insert(x, Index(samples.size() + added.size()));
    added.push_back({x, q.normal, 0, true});
  }
  samples.insert(samples.end(), added.begin(), added.end());
}

// s^3 times the flat layer's kernel sum over the sample's sum over its sheet (h = 2 s): the
// volume each stands for when its layer is denser or sparser than a flat lattice layer.
std::vector<Real> layerVolumes(const std::vector<Sample>& samples, double s, const ExecutionPolicy& policy) {
  const double h = 2 * s;
  double flat = 0;
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b) flat += splineShape(s * std::sqrt(double(a * a + b * b)) / h);
  const PointGrid grid = gridOf(samples, h);
  std::vector<Real> volume(samples.size());
  forEachParticle(policy, Index(samples.size()), [&](Index i) {
    double sum = 0;
    grid.forNear(samples[i].x, [&](Index j) {
      if (sameSheet(samples[i], samples[j])) sum += splineShape(norm(samples[i].x - samples[j].x) / h);
    });
    volume[i] = Real(s * s * s * flat / sum);
  });
  return volume;
}

}  // namespace

ShellSamples sampleShell(const Shape& shape, const Lattice& lattice, FluidSide side, const ShellOptions& options,
                         const ExecutionPolicy& policy) {
  const double s = lattice.spacing;
  if (!(s > 0) || !std::isfinite(s)) throw InputError("", "wall sampling: the spacing must be positive");
  if (options.layers < 1) throw InputError("", "wall sampling: needs at least one layer");
  const bool relaxed = options.method == ShellMethod::Relaxed;
  Seeds seeds = seed(shape, lattice, side, options.layers, relaxed, policy);
  std::vector<Sample>& samples = seeds.samples;
  std::vector<Real> volume(samples.size(), Real(s * s * s));
  if (relaxed) {
    samples = merge(samples, kSeedMerge * s);
    for (int iteration = 0; iteration < options.relaxIterations; ++iteration) relax(shape, side, s, samples, policy);
    fillHoles(shape, side, seeds.surface, s, samples);
    // The samples beside a filled hole make room for the one added.
    for (int iteration = 0; iteration < kSettleIterations; ++iteration) relax(shape, side, s, samples, policy);
    // Of two samples too close, the one kept is the one covering the surface: a hole's, then
    // the shallower layer's. Merging may open a hole, which the second filling closes (its
    // samples lie more than kHoleRadius - 1/2 spacings from every other).
    std::stable_sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) {
      return a.pinned != b.pinned ? a.pinned : a.layer < b.layer;
    });
    samples = merge(samples, kMinSeparation * s);
    fillHoles(shape, side, seeds.surface, s, samples);
    volume = layerVolumes(samples, s, policy);
  }
  ShellSamples out;
  out.volume = std::move(volume);
  for (const Sample& c : samples) {
    out.x.push_back(Vec3(c.x));
    out.normal.push_back(Vec3(c.normal));
  }
  return out;
}

}  // namespace mixsph
