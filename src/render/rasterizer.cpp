#include "render/rasterizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mixsph {

namespace {

using Vec3f = Vec3T<float>;

constexpr int kTile = 32;
constexpr Index kNone = ~Index(0);
// Lighting, in camera space (x right, y up, z into the image): a light above-left of the
// viewer, so the side of a sphere facing the camera is lit and its upper left brightest.
constexpr float kAmbient = 0.35f, kDiffuse = 0.65f, kSpecular = 0.25f, kShininess = 40.0f;

Vec3f lightDirection() {
  const Vec3f l{-0.35f, 0.55f, -0.75f};
  return l / norm(l);
}

// A particle as the tiles see it.
struct Splat {
  Vec3f c;                             // centre in camera space
  Vec3f color;                         // blended phase colour
  int x0 = 1, y0 = 1, x1 = 0, y1 = 0;  // inclusive pixel range it may cover; empty off screen
};

// A wall edge on the image: pixel end points and their camera-space depths.
struct Segment {
  double ax, ay, bx, by, za, zb;
};

// The tangents of the two lines from the eye touching a circle of radius r at (a, z) with
// z > r: on one image axis they bound the sphere's projection exactly.
void tangentRange(double a, double z, double r, double& lo, double& hi) {
  const double t = a / z, tp = r / std::sqrt(a * a + z * z - r * r);
  const double dLo = 1 + t * tp, dHi = 1 - t * tp;
  lo = dLo > 0 ? (t - tp) / dLo : -std::numeric_limits<double>::infinity();
  hi = dHi > 0 ? (t + tp) / dHi : std::numeric_limits<double>::infinity();
}

// Pixels i with centre i + 0.5 in [lo, hi], clamped to [0, n).
void pixelRange(double lo, double hi, int n, int& i0, int& i1) {
  lo = std::clamp(lo, -2.0, n + 2.0);
  hi = std::clamp(hi, -2.0, n + 2.0);
  i0 = std::max(0, int(std::ceil(lo - 0.5)));
  i1 = std::min(n - 1, int(std::floor(hi - 0.5)));
}

Vec3f blendedColor(const float* alpha, Index K, const RenderScene& scene) {
  Vec3d sum;
  double weight = 0;
  for (Index k = 0; k < K; ++k) {
    const double a = std::clamp(double(alpha[k]), 0.0, 1.0);
    sum += scene.phaseColors[k] * a;
    weight += a;
  }
  return weight > 1e-6 ? Vec3f(sum / weight) : Vec3f(0.5f, 0.5f, 0.5f);
}

// The 12 edges of every wall box, clipped to the space in front of the eye.
std::vector<Segment> wallSegments(const RenderScene& scene, const CameraView& view, double zNear) {
  std::vector<Segment> segments;
  for (const Box& box : scene.walls) {
    auto corner = [&](int c) {
      return view.toCamera({c & 1 ? box.hi.x : box.lo.x, c & 2 ? box.hi.y : box.lo.y, c & 4 ? box.hi.z : box.lo.z});
    };
    for (int a = 0; a < 8; ++a)
      for (int bit = 1; bit < 8; bit <<= 1) {
        if (a & bit) continue;
        Vec3d p = corner(a), q = corner(a | bit);
        if (p.z < zNear && q.z < zNear) continue;
        if (p.z < zNear) p = p + (q - p) * ((zNear - p.z) / (q.z - p.z));
        if (q.z < zNear) q = q + (p - q) * ((zNear - q.z) / (p.z - q.z));
        segments.push_back({view.pixelX(p), view.pixelY(p), view.pixelX(q), view.pixelY(q), p.z, q.z});
      }
  }
  return segments;
}

// Everything a tile reads: shared by all tiles, written by none.
struct TileInputs {
  const RenderSettings& settings;
  const CameraView& view;
  const std::vector<Splat>& splats;
  const std::vector<Index>& entries;    // particle indices, grouped by tile
  const std::vector<Index>& tileStart;  // tile t holds entries[tileStart[t], tileStart[t + 1])
  const std::vector<Segment>& segments;
  float radius;
  int tilesX;
};

void renderTile(int tile, const TileInputs& in, Image& image) {
  const int W = in.settings.width, H = in.settings.height;
  const int px0 = (tile % in.tilesX) * kTile, py0 = (tile / in.tilesX) * kTile;
  const int tw = std::min(kTile, W - px0), th = std::min(kTile, H - py0);
  // Camera-space ray (u, v, 1) through each pixel centre.
  float u[kTile], v[kTile];
  for (int i = 0; i < tw; ++i) u[i] = float(in.view.rayThrough(px0 + i + 0.5, 0).x);
  for (int j = 0; j < th; ++j) v[j] = float(in.view.rayThrough(0, py0 + j + 0.5).y);

  float depth[kTile * kTile];
  Index owner[kTile * kTile];
  std::fill(depth, depth + kTile * kTile, std::numeric_limits<float>::infinity());
  std::fill(owner, owner + kTile * kTile, kNone);

  // Nearest sphere per pixel; in entry order with a strict test, so ties go the same way
  // whatever thread runs the tile.
  const float r2 = in.radius * in.radius;
  for (Index e = in.tileStart[tile]; e < in.tileStart[tile + 1]; ++e) {
    const Index p = in.entries[e];
    const Splat& s = in.splats[p];
    const int x0 = std::max(s.x0, px0) - px0, x1 = std::min(s.x1, px0 + tw - 1) - px0;
    const int y0 = std::max(s.y0, py0) - py0, y1 = std::min(s.y1, py0 + th - 1) - py0;
    for (int j = y0; j <= y1; ++j)
      for (int i = x0; i <= x1; ++i) {
        // Along the ray w = (u, v, 1) the depth is the ray parameter; s0 is the point nearest
        // the centre, q2 the squared distance there (computed as a short vector, so float
        // keeps its precision for spheres far from the eye).
        const Vec3f w{u[i], v[j], 1.0f};
        const float ww = dot(w, w);
        const float s0 = dot(w, s.c) / ww;
        const float q2 = squaredNorm(s.c - w * s0);
        if (q2 >= r2) continue;
        const float z = s0 - std::sqrt((r2 - q2) / ww);
        if (z < depth[j * kTile + i]) {
          depth[j * kTile + i] = z;
          owner[j * kTile + i] = p;
        }
      }
  }

  Vec3f color[kTile * kTile];
  const Vec3f light = lightDirection(), background(in.settings.background);
  for (int j = 0; j < th; ++j)
    for (int i = 0; i < tw; ++i) {
      const int k = j * kTile + i;
      if (owner[k] == kNone) {
        color[k] = background;
        continue;
      }
      const Splat& s = in.splats[owner[k]];
      const Vec3f w{u[i], v[j], 1.0f};
      const Vec3f n = (w * depth[k] - s.c) / in.radius;
      const Vec3f toEye = -w / norm(w);
      const Vec3f half = (light + toEye) / norm(light + toEye);
      const float diffuse = std::max(0.0f, dot(n, light));
      const float specular = std::pow(std::max(0.0f, dot(n, half)), kShininess);
      color[k] = s.color * (kAmbient + kDiffuse * diffuse) + Vec3f(1, 1, 1) * (kSpecular * specular);
    }

  // Wall edges, antialiased by their distance to the pixel centre, hidden behind fluid by
  // their perspective-correct depth.
  const double halfWidth = 0.5 * in.settings.wallLineWidth;
  const Vec3f wallColor(in.settings.wallColor);
  for (const Segment& g : in.segments) {
    const double reach = halfWidth + 1;
    if (std::max(g.ax, g.bx) + reach < px0 || std::min(g.ax, g.bx) - reach > px0 + tw ||
        std::max(g.ay, g.by) + reach < py0 || std::min(g.ay, g.by) - reach > py0 + th)
      continue;
    const double dx = g.bx - g.ax, dy = g.by - g.ay, dd = dx * dx + dy * dy;
    for (int j = 0; j < th; ++j)
      for (int i = 0; i < tw; ++i) {
        const double qx = px0 + i + 0.5 - g.ax, qy = py0 + j + 0.5 - g.ay;
        const double t = dd > 0 ? std::clamp((qx * dx + qy * dy) / dd, 0.0, 1.0) : 0.0;
        const double distance = std::hypot(qx - t * dx, qy - t * dy);
        const double coverage = std::min(1.0, halfWidth + 0.5 - distance);
        if (coverage <= 0) continue;
        const double z = 1.0 / ((1 - t) / g.za + t / g.zb);
        const int k = j * kTile + i;
        if (!(z < depth[k])) continue;
        color[k] = color[k] + (wallColor - color[k]) * float(coverage);
      }
  }

  for (int j = 0; j < th; ++j)
    for (int i = 0; i < tw; ++i) image.set(px0 + i, py0 + j, Vec3d(color[j * kTile + i]));
}

}  // namespace

Camera cameraFor(const RenderScene& scene, const RenderSettings& settings) {
  return settings.camera ? *settings.camera : defaultCamera(scene.domain, double(settings.width) / settings.height);
}

Image renderFrame(const FrameData& frame, const RenderScene& scene, const RenderSettings& settings) {
  if (frame.phases != scene.phaseColors.size())
    throw std::invalid_argument("renderFrame: the frame has " + std::to_string(frame.phases) +
                                " phases, the scene colours " + std::to_string(scene.phaseColors.size()));
  const int W = settings.width, H = settings.height;
  const CameraView view(cameraFor(scene, settings), W, H);
  const double r = scene.particleRadius;
  const double zNear = 1e-3 * norm(view.camera().target - view.camera().eye);

  // 1. Project every particle: camera-space centre, colour and the pixels it may cover.
  const Index n = frame.size(), K = frame.phases;
  std::vector<Splat> splats(n);
  forEachParticle(settings.policy, n, [&](Index i) {
    Splat& s = splats[i];
    const Vec3d c = view.toCamera(Vec3d(frame.x[i]));
    if (!(c.z > r + zNear) || !isFinite(c)) return;  // behind, cut by the eye, or NaN
    double lo, hi;
    tangentRange(c.x, c.z, r, lo, hi);
    pixelRange(view.pixelX({lo, 0, 1}), view.pixelX({hi, 0, 1}), W, s.x0, s.x1);
    tangentRange(c.y, c.z, r, lo, hi);
    pixelRange(view.pixelY({0, hi, 1}), view.pixelY({0, lo, 1}), H, s.y0, s.y1);
    s.c = Vec3f(c);
    s.color = blendedColor(frame.alpha.data() + std::size_t(i) * K, K, scene);
  });

  // 2. Bin them to tiles: a counting sort per block of particles, blocks in a fixed order.
  const int tilesX = (W + kTile - 1) / kTile, tilesY = (H + kTile - 1) / kTile;
  const std::size_t T = std::size_t(tilesX) * tilesY;
  const Index block = std::max(kReductionBlock, (n + 63) / 64);  // at most 64 blocks of counts
  const Index blocks = blockCount(n, block);
  std::vector<Index> slot(std::size_t(blocks) * T, 0);
  auto forEachTileOf = [&](const Splat& s, auto&& fn) {
    if (s.x0 > s.x1 || s.y0 > s.y1) return;
    for (int ty = s.y0 / kTile; ty <= s.y1 / kTile; ++ty)
      for (int tx = s.x0 / kTile; tx <= s.x1 / kTile; ++tx) fn(std::size_t(ty) * tilesX + tx);
  };
  forEachBlock(
      settings.policy, n,
      [&](Index begin, Index end, Index b) {
        Index* count = slot.data() + std::size_t(b) * T;
        for (Index i = begin; i < end; ++i) forEachTileOf(splats[i], [&](std::size_t t) { ++count[t]; });
      },
      block);
  std::vector<Index> tileStart(T + 1);
  Index total = 0;
  for (std::size_t t = 0; t < T; ++t) {
    tileStart[t] = total;
    for (Index b = 0; b < blocks; ++b) {
      const Index c = slot[std::size_t(b) * T + t];
      slot[std::size_t(b) * T + t] = total;
      total += c;
    }
  }
  tileStart[T] = total;
  std::vector<Index> entries(total);
  forEachBlock(
      settings.policy, n,
      [&](Index begin, Index end, Index b) {
        Index* next = slot.data() + std::size_t(b) * T;
        for (Index i = begin; i < end; ++i) forEachTileOf(splats[i], [&](std::size_t t) { entries[next[t]++] = i; });
      },
      block);

  // 3. Each tile gathers its particles and the wall edges, and writes only its own pixels.
  Image image(W, H);
  const std::vector<Segment> segments = wallSegments(scene, view, zNear);
  const TileInputs in{settings, view, splats, entries, tileStart, segments, float(r), tilesX};
  forEachBlockDynamic(
      settings.policy, Index(T),
      [&](Index begin, Index end, Index) {
        for (Index t = begin; t < end; ++t) renderTile(int(t), in, image);
      },
      1);
  return image;
}

}  // namespace mixsph
