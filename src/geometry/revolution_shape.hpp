#pragma once
// A solid of revolution: a 2-D profile of (radius, height) points revolved about an axis. It
// makes glasses, funnels, bottles and vases of a few points.
//
// The profile is a polyline in the half-plane r >= 0 of (r = distance from the axis, z =
// height along it); only its first and last points may lie on the axis. What is revolved is
// a polygon, its section:
// - thickness 0: the region between the profile and the axis (the polyline closed by the
//   axis: from the last point straight to the axis, along it, and back to the first point). A
//   cup's profile (0, 0), (R, 0), (R, H) makes a solid cylinder: the fluid that fills the cup,
//   or a solid obstacle.
// - thickness t > 0: the wall of a vessel whose inner surface is the profile: the band of width
//   t on the profile's outer side, the side away from the region above (so the order of the
//   points does not matter; a flat profile, which encloses nothing, takes the right-hand
//   side walking from the first point to the last). Its outer surface is the profile offset by
//   t with mitred corners, so the wall is t thick everywhere, measured normal to the profile;
//   its ends are cut square to the profile, except that an end on the axis runs along the
//   offset line to the axis (a glass's floor closes there, with no pinhole). The same profile
//   with thickness 0 is the vessel's cavity (cavity()), the region its fluid fills.
//
// Everything is exact: the inside test, the signed distance (the distance in the profile's
// half-plane to the section's boundary, its edges on the axis left out: they are no
// surface), and the volume (Pappus: 2 pi times the section's first moment about the axis).
// A wall thinner than the particle spacing is sampled on its middle, and the fluid sees it
// denser than a thick one (geometry/shell_sampling.hpp): give a vessel at least `layers`
// spacings of thickness.

#include <vector>

#include "geometry/shape.hpp"

namespace mixsph {

// A point of a profile: its distance from the axis (r >= 0) and its height along the axis.
struct ProfilePoint {
  double r = 0, z = 0;
};

class RevolutionShape : public Shape {
 public:
  // `profile`: at least two points, consecutive ones distinct, none with r < 0, only the ends
  // on the axis, the section it makes simple (not crossing itself). `thickness` >= 0 (m). The
  // axis passes through `origin` along `axis` (any length but zero): z = 0 at the origin.
  // Throws InputError naming what is wrong.
  RevolutionShape(std::vector<ProfilePoint> profile, double thickness, const Vec3d& origin = {0, 0, 0},
                  const Vec3d& axis = {0, 1, 0});

  // The region the profile encloses with the axis: the same profile with thickness 0.
  RevolutionShape cavity() const;

  bool contains(const Vec3d& p) const override;
  double signedDistance(const Vec3d& p) const override;
  DistanceAndGradient distanceAndGradient(const Vec3d& p) const override;
  Aabb bounds() const override;
  double volume() const override;

  // The revolved polygon, counter-clockwise in the (r, z) plane.
  const std::vector<ProfilePoint>& section() const { return section_; }
  double thickness() const { return thickness_; }

 private:
  // p in the profile's half-plane, and the unit radial direction it lies in.
  struct Meridian {
    ProfilePoint q;
    Vec3d radial;
  };
  Meridian meridian(const Vec3d& p) const;
  bool sectionContains(const ProfilePoint& q) const;

  std::vector<ProfilePoint> profile_, section_;
  std::vector<bool> onAxis_;  // per section edge (from point i to i + 1): whether it lies on the axis
  double thickness_;
  Vec3d origin_, axis_;
};

}  // namespace mixsph
