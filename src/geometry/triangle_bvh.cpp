#include "geometry/triangle_bvh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "geometry/triangle_geometry.hpp"

namespace mixsph {

namespace {

constexpr Index kLeafSize = 4;
constexpr int kMaxDepth = 64;  // the stack of a query; a median split halves the triangles

}  // namespace

TriangleBvh::TriangleBvh(const MeshData& mesh) {
  const std::size_t n = mesh.triangles.size();
  corners_.resize(n);
  std::vector<Vec3d> centers(n);
  for (std::size_t t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) corners_[t][k] = mesh.vertices[mesh.triangles[t][k]];
    centers[t] = (corners_[t][0] + corners_[t][1] + corners_[t][2]) / 3.0;
  }
  std::vector<Index> order(n);
  for (std::size_t t = 0; t < n; ++t) order[t] = Index(t);
  nodes_.reserve(2 * n / kLeafSize + 1);
  if (n > 0) build(order, 0, Index(n), centers);
  // Triangles in leaf order, so that a leaf's corners sit together.
  std::vector<std::array<Vec3d, 3>> sorted(n);
  for (std::size_t i = 0; i < n; ++i) sorted[i] = corners_[order[i]];
  corners_.swap(sorted);
  triangle_ = std::move(order);
}

Index TriangleBvh::build(std::vector<Index>& order, Index begin, Index end, const std::vector<Vec3d>& centers) {
  const Index self = Index(nodes_.size());
  nodes_.push_back({});
  Node node{};
  double area = 0;
  for (Index i = begin; i < end; ++i) {
    const auto& c = corners_[order[i]];
    for (const Vec3d& v : c) node.box.grow(v);
    const Vec3d n = cross(c[1] - c[0], c[2] - c[0]) * 0.5;
    const double a = norm(n);
    node.areaNormal += n;
    node.centroid += centers[order[i]] * a;
    area += a;
  }
  node.centroid = area > 0 ? node.centroid / area : node.box.center();
  for (Index i = begin; i < end; ++i)
    for (const Vec3d& v : corners_[order[i]]) node.radius = std::max(node.radius, norm(v - node.centroid));
  if (end - begin <= kLeafSize) {
    node.first = begin;
    node.count = end - begin;
    nodes_[self] = node;
    return self;
  }
  // Median split along the longest side of the centres' box.
  Aabb centerBox;
  for (Index i = begin; i < end; ++i) centerBox.grow(centers[order[i]]);
  const Vec3d e = centerBox.extent();
  const int axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
  const Index middle = begin + (end - begin) / 2;
  std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end,
                   [&](Index a, Index b) { return centers[a][axis] < centers[b][axis]; });
  build(order, begin, middle, centers);
  node.right = build(order, middle, end, centers);
  nodes_[self] = node;
  return self;
}

TriangleBvh::Nearest TriangleBvh::nearest(const Vec3d& p) const {
  Nearest best{p, std::numeric_limits<double>::max(), 0, TriangleFeature::Face};
  Index stack[kMaxDepth];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.box.squaredDistance(p) >= best.squaredDistance) continue;
    if (node.count > 0) {
      for (Index i = node.first; i < node.first + node.count; ++i) {
        const auto& c = corners_[i];
        const TrianglePoint q = nearestOnTriangle(p, c[0], c[1], c[2]);
        const double d2 = squaredNorm(q.point - p);
        if (d2 < best.squaredDistance) best = {q.point, d2, triangle_[i], q.feature};
      }
      continue;
    }
    // The nearer child last, so that it is searched first and prunes the other.
    const Index left = Index(&node - nodes_.data()) + 1, right = node.right;
    const bool leftNearer = nodes_[left].box.squaredDistance(p) <= nodes_[right].box.squaredDistance(p);
    stack[top++] = leftNearer ? right : left;
    stack[top++] = leftNearer ? left : right;
  }
  return best;
}

double TriangleBvh::windingNumber(const Vec3d& p) const {
  // Outside the box of a closed mesh the winding number is 0; for an open one nearly so.
  if (nodes_.empty() || !nodes_[0].box.contains(p)) return 0;
  double sum = 0;
  Index stack[kMaxDepth];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Index index = stack[--top];
    const Node& node = nodes_[index];
    const Vec3d r = node.centroid - p;
    const double d2 = squaredNorm(r);
    if (d2 > kFarField * kFarField * node.radius * node.radius) {
      // The dipole's solid angle: (area-weighted normal) . r / |r|^3.
      sum += dot(node.areaNormal, r) / (d2 * std::sqrt(d2));
    } else if (node.count > 0) {
      for (Index i = node.first; i < node.first + node.count; ++i)
        sum += solidAngle(p, corners_[i][0], corners_[i][1], corners_[i][2]);
    } else {
      stack[top++] = index + 1;
      stack[top++] = node.right;
    }
  }
  return sum / (4 * std::numbers::pi);
}

double TriangleBvh::exactWindingNumber(const Vec3d& p) const {
  double sum = 0;
  for (const auto& c : corners_) sum += solidAngle(p, c[0], c[1], c[2]);
  return sum / (4 * std::numbers::pi);
}

}  // namespace mixsph
