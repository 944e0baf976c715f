#pragma once
// Prescribed rigid motion of a wall (SPEC section 4: walls may move as prescribed rigid
// bodies). A wall sample placed at x0 by the scene is at
//
//   x(t) = R(t) (x0 - p) + p + c(t)
//
// at time t: a rotation R(t) about the pivot p, then a translation c(t). The motion is either
// - keyframed: (time, translation, rotation) points, the rotation as a rotation vector (axis
//   times angle); `linear` interpolates both piecewise linearly, `smooth` with a C1 cubic
//   through the keyframes (Catmull-Rom tangents, at rest at the first and the last keyframe).
//   Before the first keyframe the wall holds the first pose, after the last the last. The
//   rotation vector is interpolated component by component, exact for keyframes about one
//   axis (a turning stirrer); or
// - periodic: c(t) = A sin(2 pi f t), R(t) a rotation about `axis` by omega t.
//
// The wall particles' velocity v = dR/dt (x0 - p) + dc/dt and acceleration (second
// derivatives) enter the wall's viscous and pressure terms (particle_walls.hpp).

#include <vector>

#include "core/vec3.hpp"
#include "geometry/mat3.hpp"

namespace mixsph {

struct MotionKeyframe {
  double time = 0;      // s
  Vec3d translation;    // c (m)
  Vec3d rotation;       // rotation vector: unit axis times angle (rad)
};

// The pose of a wall at a time, with its first and second time derivatives.
struct RigidState {
  Mat3d R, dR, ddR;
  Vec3d c, dc, ddc;
  Vec3d pivot;

  Vec3d position(const Vec3d& x0) const { return R * (x0 - pivot) + pivot + c; }
  Vec3d velocity(const Vec3d& x0) const { return dR * (x0 - pivot) + dc; }
  Vec3d acceleration(const Vec3d& x0) const { return ddR * (x0 - pivot) + ddc; }
  Vec3d direction(const Vec3d& n0) const { return R * n0; }  // normals turn with the wall
};

class RigidMotion {
 public:
  RigidMotion() = default;  // stands still

  // Keyframes in increasing time order (the caller checks), at least one.
  static RigidMotion keyframed(std::vector<MotionKeyframe> keys, bool smooth, const Vec3d& pivot);
  // Translation amplitude A (m) and frequency f (Hz); rotation about `axis` (unit) through
  // `pivot` at `angularSpeed` (rad/s).
  static RigidMotion periodic(const Vec3d& amplitude, double frequency, const Vec3d& axis, double angularSpeed,
                              const Vec3d& pivot);

  // Pose, velocity and acceleration at t. Derivatives are central differences of the pose over
  // a microsecond (in double: far below float's resolution of the particles); a linear
  // keyframe motion has no acceleration (its velocity jumps at the keyframes).
  RigidState state(double t) const;
  // The pose alone.
  void pose(double t, Mat3d& R, Vec3d& c) const;
  // Whether it never moves (the default motion).
  bool still() const { return kind_ == Kind::Still; }

 private:
  enum class Kind { Still, Linear, Smooth, Periodic };
  Kind kind_ = Kind::Still;
  std::vector<MotionKeyframe> keys_;
  Vec3d pivot_, amplitude_, axis_{0, 1, 0};
  double frequency_ = 0, angularSpeed_ = 0;
};

// The rotation matrix of a rotation vector (Rodrigues' formula).
Mat3d rotationFromVector(const Vec3d& rotation);

}  // namespace mixsph
