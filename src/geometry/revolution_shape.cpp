#include "geometry/revolution_shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include "core/error.hpp"

namespace mixsph {

namespace {

using P = ProfilePoint;

P operator-(const P& a, const P& b) {
  return {a.r - b.r, a.z - b.z};
}
P operator+(const P& a, const P& b) {
  return {a.r + b.r, a.z + b.z};
}
P operator*(const P& a, double s) {
  return {a.r * s, a.z * s};
}
double dot2(const P& a, const P& b) {
  return a.r * b.r + a.z * b.z;
}
double cross2(const P& a, const P& b) {
  return a.r * b.z - a.z * b.r;
}
double length(const P& a) {
  return std::hypot(a.r, a.z);
}

double signedArea(const std::vector<P>& polygon) {
  double a = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) a += cross2(polygon[i], polygon[(i + 1) % polygon.size()]);
  return 0.5 * a;
}

P closestOnSegment(const P& q, const P& a, const P& b) {
  const P ab = b - a;
  const double t = std::clamp(dot2(q - a, ab) / dot2(ab, ab), 0.0, 1.0);
  return a + ab * t;
}

// Whether segments [a, b] and [c, d] share a point (touching counts).
bool segmentsMeet(const P& a, const P& b, const P& c, const P& d) {
  auto side = [](const P& o, const P& u, const P& v) { return cross2(u - o, v - o); };
  auto within = [](const P& o, const P& u, const P& v) {
    return std::min(o.r, u.r) <= v.r && v.r <= std::max(o.r, u.r) && std::min(o.z, u.z) <= v.z &&
           v.z <= std::max(o.z, u.z);
  };
  const double d1 = side(c, d, a), d2 = side(c, d, b), d3 = side(a, b, c), d4 = side(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return (d1 == 0 && within(c, d, a)) || (d2 == 0 && within(c, d, b)) || (d3 == 0 && within(a, b, c)) ||
         (d4 == 0 && within(a, b, d));
}

// "point 2 (0.035, 0.06)": counted from 0, as the scene's JSON arrays are.
std::string pointName(std::size_t i, const P& p) {
  std::ostringstream out;
  out << "point " << i << " (" << p.r << ", " << p.z << ")";
  return out.str();
}

// The profile closed by the axis: the section of thickness 0, in the profile's order.
std::vector<P> closedByAxis(const std::vector<P>& profile) {
  std::vector<P> polygon = profile;
  if (profile.back().r > 0) polygon.push_back({0, profile.back().z});
  if (profile.front().r > 0) polygon.push_back({0, profile.front().z});
  // A closing point that repeats its neighbour (a flat profile) would make an edge of no length.
  auto same = [](const P& a, const P& b) { return a.r == b.r && a.z == b.z; };
  polygon.erase(std::unique(polygon.begin(), polygon.end(), same), polygon.end());
  while (polygon.size() > 1 && same(polygon.front(), polygon.back())) polygon.pop_back();
  return polygon;
}

// The wall of thickness t on the profile's outer side: the profile, then its offset backwards.
std::vector<P> wallSection(const std::vector<P>& profile, double t) {
  const std::size_t n = profile.size();
  // The outer side is the right-hand one where the profile runs counter-clockwise around the
  // region it encloses with the axis.
  const double outward = signedArea(closedByAxis(profile)) >= 0 ? 1 : -1;
  std::vector<P> direction(n - 1), normal(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    direction[i] = (profile[i + 1] - profile[i]) * (1 / length(profile[i + 1] - profile[i]));
    normal[i] = P{direction[i].z, -direction[i].r} * outward;
  }
  std::vector<P> offset(n);
  offset[0] = profile[0] + normal[0] * t;
  offset[n - 1] = profile[n - 1] + normal[n - 2] * t;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    // The mitre: where the two offset lines meet, at distance t from both segments.
    const double c = 1 + dot2(normal[i - 1], normal[i]);
    if (c < 1e-6) throw InputError("", "revolution profile: it turns back on itself at " + pointName(i, profile[i]));
    offset[i] = profile[i] + (normal[i - 1] + normal[i]) * (t / c);
  }
  // An end on the axis: along the offset line to the axis, so the wall closes there.
  if (profile[0].r == 0)
    offset[0] = {0, profile[0].z + t * (normal[0].z - normal[0].r * direction[0].z / direction[0].r)};
  if (profile[n - 1].r == 0) {
    const P& d = direction[n - 2];
    const P& m = normal[n - 2];
    offset[n - 1] = {0, profile[n - 1].z + t * (m.z - m.r * d.z / d.r)};
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (offset[i].r < 0 && offset[i].r > -1e-12 * (1 + length(profile[i]))) offset[i].r = 0;
    if (offset[i].r < 0)
      throw InputError(
          "", "revolution profile: its thickness makes the wall cross the axis beside " + pointName(i, profile[i]));
  }
  std::vector<P> polygon = profile;
  polygon.insert(polygon.end(), offset.rbegin(), offset.rend());
  return polygon;
}

void requireSimple(const std::vector<P>& polygon) {
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours around the closing point
      if (segmentsMeet(polygon[i], polygon[(i + 1) % n], polygon[j], polygon[(j + 1) % n]))
        throw InputError("", "revolution profile: its section crosses itself (edges from " + pointName(i, polygon[i]) +
                                 " and " + pointName(j, polygon[j]) + ")");
    }
}

void requireValidProfile(const std::vector<P>& profile, double thickness) {
  if (profile.size() < 2)
    throw InputError("", "revolution profile: needs at least two points, got " + std::to_string(profile.size()));
  if (!(thickness >= 0) || !std::isfinite(thickness))
    throw InputError("", "revolution profile: the thickness must be finite and not negative");
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const P& p = profile[i];
    if (!std::isfinite(p.r) || !std::isfinite(p.z))
      throw InputError("", "revolution profile: " + pointName(i, p) + " is not finite");
    if (p.r < 0)
      throw InputError("", "revolution profile: " + pointName(i, p) +
                               " crosses the axis (r is the distance from the axis and must not be negative)");
    if (p.r == 0 && i > 0 && i + 1 < profile.size())
      throw InputError("", "revolution profile: " + pointName(i, p) + " touches the axis; only the ends may");
    if (i > 0 && p.r == profile[i - 1].r && p.z == profile[i - 1].z)
      throw InputError("", "revolution profile: " + pointName(i, p) + " repeats the point before it");
  }
}

}  // namespace

RevolutionShape::RevolutionShape(std::vector<ProfilePoint> profile, double thickness, const Vec3d& origin,
                                 const Vec3d& axis)
    : profile_(std::move(profile)), thickness_(thickness), origin_(origin) {
  if (!(norm(axis) > 0) || !isFinite(axis) || !isFinite(origin))
    throw InputError("", "revolution: the origin must be finite and the axis finite and non-zero");
  axis_ = axis / norm(axis);
  requireValidProfile(profile_, thickness_);
  section_ = thickness_ > 0 ? wallSection(profile_, thickness_) : closedByAxis(profile_);
  const double area = signedArea(section_);
  if (std::abs(area) <= 1e-12 * std::pow(bounds().extent().x + bounds().extent().y + bounds().extent().z, 2))
    throw InputError("", "revolution profile: encloses no area with the axis (give it a thickness)");
  if (area < 0) std::reverse(section_.begin(), section_.end());
  requireSimple(section_);
  onAxis_.resize(section_.size());
  for (std::size_t i = 0; i < section_.size(); ++i)
    onAxis_[i] = section_[i].r == 0 && section_[(i + 1) % section_.size()].r == 0;
}

RevolutionShape RevolutionShape::cavity() const {
  return RevolutionShape(profile_, 0, origin_, axis_);
}

RevolutionShape::Meridian RevolutionShape::meridian(const Vec3d& p) const {
  const Vec3d rel = p - origin_;
  const double z = dot(rel, axis_);
  const Vec3d radial = rel - axis_ * z;
  const double r = norm(radial);
  if (r > 0) return {{r, z}, radial / r};
  // On the axis every direction is radial.
  const Vec3d helper = std::abs(axis_.x) < 0.9 ? Vec3d(1, 0, 0) : Vec3d(0, 1, 0);
  const Vec3d n = cross(axis_, helper);
  return {{0, z}, n / norm(n)};
}

bool RevolutionShape::sectionContains(const ProfilePoint& q) const {
  // Crossing number of a ray towards +r.
  bool inside = false;
  for (std::size_t i = 0, n = section_.size(); i < n; ++i) {
    const P& a = section_[i];
    const P& b = section_[(i + 1) % n];
    if ((a.z > q.z) != (b.z > q.z) && q.r < a.r + (q.z - a.z) * (b.r - a.r) / (b.z - a.z)) inside = !inside;
  }
  return inside;
}

bool RevolutionShape::contains(const Vec3d& p) const {
  return sectionContains(meridian(p).q);
}

double RevolutionShape::signedDistance(const Vec3d& p) const {
  return distanceAndGradient(p).distance;
}

DistanceAndGradient RevolutionShape::distanceAndGradient(const Vec3d& p) const {
  // The nearest surface point lies in p's own meridian half-plane.
  const Meridian m = meridian(p);
  double best = std::numeric_limits<double>::max();
  P nearest{}, edgeNormal{};
  for (std::size_t i = 0, n = section_.size(); i < n; ++i) {
    if (onAxis_[i]) continue;
    const P& a = section_[i];
    const P& b = section_[(i + 1) % n];
    const P c = closestOnSegment(m.q, a, b);
    const double d = length(m.q - c);
    if (d < best) {
      best = d;
      nearest = c;
      edgeNormal = P{b.z - a.z, a.r - b.r} * (1 / length(b - a));  // outward: the section runs counter-clockwise
    }
  }
  const bool inside = sectionContains(m.q);
  P g = best > 0 ? (m.q - nearest) * ((inside ? -1 : 1) / best) : edgeNormal;
  return {inside ? -best : best, m.radial * g.r + axis_ * g.z};
}

Aabb RevolutionShape::bounds() const {
  double rMax = 0, zMin = std::numeric_limits<double>::max(), zMax = -zMin;
  for (const P& q : section_.empty() ? profile_ : section_) {
    rMax = std::max(rMax, q.r);
    zMin = std::min(zMin, q.z);
    zMax = std::max(zMax, q.z);
  }
  Vec3d reach;
  for (int d = 0; d < 3; ++d) reach[d] = rMax * std::sqrt(std::max(0.0, 1 - axis_[d] * axis_[d]));
  Aabb b;
  for (double z : {zMin, zMax}) {
    b.grow(origin_ + axis_ * z - reach);
    b.grow(origin_ + axis_ * z + reach);
  }
  return b;
}

double RevolutionShape::volume() const {
  // Pappus with Green's theorem: V = 2 pi int r dA = pi sum over the edges of int r^2 dz.
  double sum = 0;
  for (std::size_t i = 0, n = section_.size(); i < n; ++i) {
    const P& a = section_[i];
    const P& b = section_[(i + 1) % n];
    sum += (b.z - a.z) * (a.r * a.r + a.r * b.r + b.r * b.r);
  }
  return std::numbers::pi / 3 * sum;
}

}  // namespace mixsph
