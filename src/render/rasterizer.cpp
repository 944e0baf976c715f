#include "render/rasterizer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace mixsph {

namespace {

using Vec3f = Vec3T<float>;

constexpr int kTile = 32;
constexpr Index kNone = ~Index(0);
constexpr Index kFacet = Index(1) << 31;  // marks a pixel's owner as a surface triangle
// Lighting, in camera space (x right, y up, z into the image): a light above-left of the
// viewer, so the side of a sphere facing the camera is lit and its upper left brightest.
constexpr float kAmbient = 0.35f, kDiffuse = 0.65f, kSpecular = 0.25f, kShininess = 40.0f;
// Radius of a glass splat, in particle spacings: wide enough that the bumps of a layer (about
// s apart) merge into an even sheet, narrow enough that a wall's outline stays sharp.
constexpr double kGlassBump = 0.85;

Vec3f lightDirection() {
  const Vec3f l{-0.35f, 0.55f, -0.75f};
  return l / norm(l);
}

// A particle as the tiles see it.
struct Splat {
  Vec3f c;                             // centre in camera space
  Vec3f color;                         // blended phase colour (fluid particles)
  int x0 = 1, y0 = 1, x1 = 0, y1 = 0;  // inclusive pixel range it may cover; empty off screen
};

// A surface triangle as the tiles see it, in camera space: corner a, edges e1 = b - a and
// e2 = c - a, the normals at its corners and its colour.
struct Facet {
  Vec3f a, e1, e2;
  Vec3f na, nb, nc;
  Vec3f color;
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

// The 12 edges of every wall box at its pose at `time`, clipped to the space in front of the
// eye.
std::vector<Segment> wallSegments(const RenderScene& scene, const CameraView& view, double zNear, double time) {
  std::vector<Segment> segments;
  for (const BoxWall& wall : scene.boxWalls) {
    const RigidState pose = wall.motion.state(time);
    const Box& box = wall.box;
    auto corner = [&](int c) {
      return view.toCamera(
          pose.position({c & 1 ? box.hi.x : box.lo.x, c & 2 ? box.hi.y : box.lo.y, c & 4 ? box.hi.z : box.lo.z}));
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

// A sphere of radius r about the world point x, projected: its camera-space centre and the
// pixels it may cover. False, and no pixel, when it lies behind the eye, is cut by it, or is
// not finite.
bool project(const CameraView& view, const Vec3d& x, double r, double zNear, int W, int H, Splat& s) {
  const Vec3d c = view.toCamera(x);
  if (!(c.z > r + zNear) || !isFinite(c)) return false;
  double lo, hi;
  tangentRange(c.x, c.z, r, lo, hi);
  pixelRange(view.pixelX({lo, 0, 1}), view.pixelX({hi, 0, 1}), W, s.x0, s.x1);
  tangentRange(c.y, c.z, r, lo, hi);
  pixelRange(view.pixelY({0, hi, 1}), view.pixelY({0, lo, 1}), H, s.y0, s.y1);
  s.c = Vec3f(c);
  return true;
}

// Splats grouped by the tiles they may cover: tile t holds entries[start[t], start[t + 1]).
struct TileBins {
  std::vector<Index> entries, start;
};

// A counting sort per block of splats, blocks in a fixed order: the same bins whatever the
// thread count.
TileBins binToTiles(const std::vector<Splat>& splats, int tilesX, int tilesY, const ExecutionPolicy& policy) {
  const Index n = Index(splats.size());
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
      policy, n,
      [&](Index begin, Index end, Index b) {
        Index* count = slot.data() + std::size_t(b) * T;
        for (Index i = begin; i < end; ++i) forEachTileOf(splats[i], [&](std::size_t t) { ++count[t]; });
      },
      block);
  TileBins bins;
  bins.start.resize(T + 1);
  Index total = 0;
  for (std::size_t t = 0; t < T; ++t) {
    bins.start[t] = total;
    for (Index b = 0; b < blocks; ++b) {
      const Index c = slot[std::size_t(b) * T + t];
      slot[std::size_t(b) * T + t] = total;
      total += c;
    }
  }
  bins.start[T] = total;
  bins.entries.resize(total);
  forEachBlock(
      policy, n,
      [&](Index begin, Index end, Index b) {
        Index* next = slot.data() + std::size_t(b) * T;
        for (Index i = begin; i < end; ++i)
          forEachTileOf(splats[i], [&](std::size_t t) { bins.entries[next[t]++] = i; });
      },
      block);
  return bins;
}

// Everything a tile reads: shared by all tiles, written by none.
struct TileInputs {
  const RenderSettings& settings;
  const CameraView& view;
  const std::vector<Splat>& splats;  // fluid particles
  const TileBins& bins;
  const std::vector<Splat>& glass;  // shaped walls' boundary particles
  const TileBins& glassBins;
  const std::vector<Segment>& segments;
  const std::vector<Facet>& facets;     // surface triangles
  const std::vector<Splat>& facetBoxes;  // the pixels each may cover
  const TileBins& facetBins;
  float radius, glassRadius;
  int tilesX;
};

// Ray w (from the eye) against facet t, Moller-Trumbore: the depth (w's parameter) and the
// barycentric coordinates (b1, b2) of the hit, or false. A hair's tolerance on the edges,
// so that no pixel falls between two triangles that share one.
bool hitFacet(const Facet& t, const Vec3f& w, float& z, float& b1, float& b2) {
  constexpr float kEdge = 1e-5f;
  const Vec3f p = cross(w, t.e2);
  const float det = dot(t.e1, p);
  if (det == 0.0f) return false;
  const float inv = 1.0f / det;
  const Vec3f s = -t.a;
  b1 = dot(s, p) * inv;
  if (b1 < -kEdge || b1 > 1 + kEdge) return false;
  const Vec3f q = cross(s, t.e1);
  b2 = dot(w, q) * inv;
  if (b2 < -kEdge || b1 + b2 > 1 + kEdge) return false;
  z = dot(t.e2, q) * inv;
  return z > 0;
}

// Blinn-Phong with the light of lightDirection(), n the unit normal facing the eye.
Vec3f shade(const Vec3f& color, const Vec3f& n, const Vec3f& w) {
  const Vec3f light = lightDirection();
  const Vec3f toEye = -w / norm(w);
  const Vec3f half = (light + toEye) / norm(light + toEye);
  const float diffuse = std::max(0.0f, dot(n, light));
  const float specular = std::pow(std::max(0.0f, dot(n, half)), kShininess);
  return color * (kAmbient + kDiffuse * diffuse) + Vec3f(1, 1, 1) * (kSpecular * specular);
}

void renderTile(int tile, const TileInputs& in, Image& image) {
  const int W = in.settings.width, H = in.settings.height;
  const int px0 = (tile % in.tilesX) * kTile, py0 = (tile / in.tilesX) * kTile;
  const int tw = std::min(kTile, W - px0), th = std::min(kTile, H - py0);
  // Camera-space ray (u, v, 1) through each pixel centre.
  float u[kTile], v[kTile];
  for (int i = 0; i < tw; ++i) u[i] = float(in.view.rayThrough(px0 + i + 0.5, 0).x);
  for (int j = 0; j < th; ++j) v[j] = float(in.view.rayThrough(0, py0 + j + 0.5).y);

  // The pixels of a splat's range in this tile, in tile coordinates (x0, x1, y0, y1, inclusive).
  const auto tilePixels = [&](const Splat& b) {
    return std::array<int, 4>{std::max(b.x0, px0) - px0, std::min(b.x1, px0 + tw - 1) - px0,
                              std::max(b.y0, py0) - py0, std::min(b.y1, py0 + th - 1) - py0};
  };

  float depth[kTile * kTile];
  Index owner[kTile * kTile];
  std::fill(depth, depth + kTile * kTile, std::numeric_limits<float>::infinity());
  std::fill(owner, owner + kTile * kTile, kNone);

  // Nearest sphere per pixel; in entry order with a strict test, so ties go the same way
  // whatever thread runs the tile.
  const float r2 = in.radius * in.radius;
  for (Index e = in.bins.start[tile]; e < in.bins.start[tile + 1]; ++e) {
    const Index p = in.bins.entries[e];
    const Splat& s = in.splats[p];
    const auto [x0, x1, y0, y1] = tilePixels(s);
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
  // Surface triangles in front of the spheres take the pixel, with where on the triangle.
  float bary1[kTile * kTile], bary2[kTile * kTile];
  for (Index e = in.facetBins.start[tile]; e < in.facetBins.start[tile + 1]; ++e) {
    const Index f = in.facetBins.entries[e];
    const auto [x0, x1, y0, y1] = tilePixels(in.facetBoxes[f]);
    for (int j = y0; j <= y1; ++j)
      for (int i = x0; i <= x1; ++i) {
        float z, b1, b2;
        const int k = j * kTile + i;
        if (!hitFacet(in.facets[f], {u[i], v[j], 1.0f}, z, b1, b2) || !(z < depth[k])) continue;
        depth[k] = z;
        owner[k] = f | kFacet;
        bary1[k] = b1;
        bary2[k] = b2;
      }
  }

  Vec3f color[kTile * kTile];
  const Vec3f background(in.settings.background);
  for (int j = 0; j < th; ++j)
    for (int i = 0; i < tw; ++i) {
      const int k = j * kTile + i;
      const Vec3f w{u[i], v[j], 1.0f};
      if (owner[k] == kNone) {
        color[k] = background;
      } else if (owner[k] & kFacet) {
        const Facet& t = in.facets[owner[k] & ~kFacet];
        Vec3f n = t.na * (1 - bary1[k] - bary2[k]) + t.nb * bary1[k] + t.nc * bary2[k];
        n = n / std::max(norm(n), 1e-20f);
        color[k] = shade(t.color, dot(n, w) > 0 ? -n : n, w);
      } else {
        const Splat& s = in.splats[owner[k]];
        color[k] = shade(s.color, (w * depth[k] - s.c) / in.radius, w);
      }
    }

  // Glass: each boundary particle in front of the fluid adds optical depth, a smooth bump of
  // the ray's distance from it, normalised so that one layer seen face on has the opacity
  // settings.glassOpacity. Where the ray runs along a wall (a glass's sides and rim) it meets
  // many, and the wall reads as an outline; fluid behind a wall shows through it. A sum, so
  // the entry order does not matter but for rounding.
  if (in.glassBins.start[tile] < in.glassBins.start[tile + 1]) {
    float tau[kTile * kTile] = {};
    const float g2 = in.glassRadius * in.glassRadius;
    for (Index e = in.glassBins.start[tile]; e < in.glassBins.start[tile + 1]; ++e) {
      const Splat& s = in.glass[in.glassBins.entries[e]];
      const auto [x0, x1, y0, y1] = tilePixels(s);
      for (int j = y0; j <= y1; ++j)
        for (int i = x0; i <= x1; ++i) {
          const Vec3f w{u[i], v[j], 1.0f};
          const float s0 = dot(w, s.c) / dot(w, w);
          if (!(s0 < depth[j * kTile + i])) continue;
          const float b = 1 - squaredNorm(s.c - w * s0) / g2;
          if (b > 0) tau[j * kTile + i] += b * b;
        }
    }
    // Bumps (1 - d^2/g^2)^2 of radius g = kGlassBump s sum to pi g^2 / 3 per s^2 of a layer.
    const float perBump =
        float(-std::log(1 - in.settings.glassOpacity) * 3 / (std::numbers::pi * kGlassBump * kGlassBump));
    const Vec3f glassColor(in.settings.glassColor);
    for (int j = 0; j < th; ++j)
      for (int i = 0; i < tw; ++i) {
        const int k = j * kTile + i;
        if (tau[k] > 0) color[k] = glassColor + (color[k] - glassColor) * std::exp(-perBump * tau[k]);
      }
  }

  // Box wall edges, antialiased by their distance to the pixel centre, hidden behind fluid by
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

// Appends the triangles of `layer` in front of the eye to facets, with the pixels each may
// cover (a triangle that reaches behind the near plane is left out: the preview's cameras look
// at the domain from outside).
void projectSurface(const SurfaceLayer& layer, const CameraView& view, double zNear, int W, int H,
                    const ExecutionPolicy& policy, std::vector<Facet>& facets, std::vector<Splat>& boxes) {
  const MeshData& mesh = layer.mesh;
  const Index nv = Index(mesh.vertices.size()), nt = Index(mesh.triangles.size());
  std::vector<Vec3d> cv(nv);
  forEachParticle(policy, nv, [&](Index v) { cv[v] = view.toCamera(mesh.vertices[v]); });
  // Vertex normals: the triangles' area-weighted normals summed in triangle order. Camera space
  // is left-handed, so these point inward for outward-wound triangles; shading turns each to
  // face the eye.
  std::vector<Vec3d> normal(nv);
  for (const auto& t : mesh.triangles) {
    const Vec3d n = cross(cv[t[1]] - cv[t[0]], cv[t[2]] - cv[t[0]]);
    for (Index v : t) normal[v] += n;
  }
  const std::size_t first = facets.size();
  facets.resize(first + nt);
  boxes.resize(first + nt);
  const Vec3f color(layer.color);
  forEachParticle(policy, nt, [&](Index f) {
    const auto& t = mesh.triangles[f];
    const Vec3d &a = cv[t[0]], &b = cv[t[1]], &c = cv[t[2]];
    Splat& box = boxes[first + f];
    if (!(a.z > zNear && b.z > zNear && c.z > zNear)) return;  // box stays empty
    auto unit = [](const Vec3d& n) { return Vec3f(n / std::max(norm(n), 1e-300)); };
    facets[first + f] = {Vec3f(a), Vec3f(b - a), Vec3f(c - a), unit(normal[t[0]]), unit(normal[t[1]]), unit(normal[t[2]]), color};
    pixelRange(std::min({view.pixelX(a), view.pixelX(b), view.pixelX(c)}),
               std::max({view.pixelX(a), view.pixelX(b), view.pixelX(c)}), W, box.x0, box.x1);
    pixelRange(std::min({view.pixelY(a), view.pixelY(b), view.pixelY(c)}),
               std::max({view.pixelY(a), view.pixelY(b), view.pixelY(c)}), H, box.y0, box.y1);
  });
}

}  // namespace

Camera cameraFor(const RenderScene& scene, const RenderSettings& settings) {
  return settings.camera ? *settings.camera : defaultCamera(scene.domain, double(settings.width) / settings.height);
}

Image renderFrame(const FrameData& frame, const RenderScene& scene, const RenderSettings& settings, double time,
                  std::span<const SurfaceLayer> surfaces) {
  if (frame.phases != scene.phaseColors.size())
    throw std::invalid_argument("renderFrame: the frame has " + std::to_string(frame.phases) +
                                " phases, the scene colours " + std::to_string(scene.phaseColors.size()));
  const int W = settings.width, H = settings.height;
  const CameraView view(cameraFor(scene, settings), W, H);
  const double r = scene.particleRadius, glassRadius = kGlassBump * 2 * r;
  const double zNear = 1e-3 * norm(view.camera().target - view.camera().eye);

  // 1. Project every particle: camera-space centre, colour and the pixels it may cover; and
  // every shaped wall's boundary particle, at its wall's pose at `time`.
  const Index n = frame.size(), K = frame.phases;
  std::vector<Splat> splats(n);
  forEachParticle(settings.policy, n, [&](Index i) {
    if (project(view, Vec3d(frame.x[i]), r, zNear, W, H, splats[i]))
      splats[i].color = blendedColor(frame.alpha.data() + std::size_t(i) * K, K, scene);
  });
  std::size_t glassCount = 0;
  for (const ShapedWall& wall : scene.shapedWalls) glassCount += wall.x.size();
  std::vector<Splat> glass(glassCount);
  Splat* next = glass.data();
  for (const ShapedWall& wall : scene.shapedWalls) {
    const RigidState pose = wall.motion.state(time);
    forEachParticle(settings.policy, Index(wall.x.size()), [&](Index b) {
      project(view, pose.position(Vec3d(wall.x[b])), glassRadius, zNear, W, H, next[b]);
    });
    next += wall.x.size();
  }

  // And every surface triangle.
  std::vector<Facet> facets;
  std::vector<Splat> facetBoxes;
  for (const SurfaceLayer& layer : surfaces) projectSurface(layer, view, zNear, W, H, settings.policy, facets, facetBoxes);

  // 2. Bin them to tiles.
  const int tilesX = (W + kTile - 1) / kTile, tilesY = (H + kTile - 1) / kTile;
  const TileBins bins = binToTiles(splats, tilesX, tilesY, settings.policy);
  const TileBins glassBins = binToTiles(glass, tilesX, tilesY, settings.policy);
  const TileBins facetBins = binToTiles(facetBoxes, tilesX, tilesY, settings.policy);

  // 3. Each tile gathers its particles and the wall edges, and writes only its own pixels.
  Image image(W, H);
  const std::vector<Segment> segments = wallSegments(scene, view, zNear, time);
  const TileInputs in{settings, view,       splats,   bins,      glass,         glassBins,
                      segments, facets,     facetBoxes, facetBins, float(r),    float(glassRadius), tilesX};
  forEachBlockDynamic(
      settings.policy, Index(tilesX) * tilesY,
      [&](Index begin, Index end, Index) {
        for (Index t = begin; t < end; ++t) renderTile(int(t), in, image);
      },
      1);
  return image;
}

}  // namespace mixsph
