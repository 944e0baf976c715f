#pragma once
// A scene as plain values: what a scene file says, after validation. The solver's own
// parameters (SolverParams) are filled from it; JSON never reaches the solver.

#include <optional>
#include <string>
#include <vector>

#include "mixture/solver_params.hpp"
#include "particles/phase_table.hpp"

namespace mixsph {

// c_CFL when a scene gives neither a step nor a factor: the paper's step (0.1 ms at h = 0.01 m,
// c_s = 88.5 m/s is 0.885). The explicit step's acoustic limit for h = 2 s lies just above: a
// tank at rest stays calm at 0.9, rings at 1.0 and blows up at 1.2 (docs/validation.md, walls).
inline constexpr double kDefaultCfl = 0.9;
// DFSPH's largest step when time.step is not given (s): the velocities divide it.
inline constexpr double kDefaultIncompressibleStep = 0.002;

struct TimeSpec {
  std::optional<double> step;  // dt (s); or
  std::optional<double> cfl;   // c_CFL with dt = c_CFL h / c_s (the paper: 0.5 to 2)
  double end = 1.0;            // simulated time (s)
  double frameRate = 25.0;     // frames per simulated second
};

// A point of a solid of revolution's profile: radius and height along its axis (m).
struct ProfileSpec {
  double r = 0, h = 0;
};

struct RotationSpec {
  Vec3d axis{0, 1, 0};
  double degrees = 0;
};

// A shape other than a box (docs/scene-reference.md): `sphere`, `cylinder`, `revolution` or
// `mesh`, in its own frame, then scaled, rotated about the origin and translated.
struct ShapeSpec {
  Vec3d center;                      // sphere
  double radius = 0;                 // sphere, cylinder (m)
  Vec3d base, axis{0, 1, 0};         // cylinder: the centre of one end and the axis; revolution: the axis
  double height = 0;                 // cylinder (m)
  std::vector<ProfileSpec> profile;  // revolution: (radius, height) points
  double thickness = 0;              // revolution: wall thickness (m); 0: the solid the profile encloses
  Vec3d origin;                      // revolution: where height 0 lies on the axis
  std::string file;                  // mesh: an OBJ file, relative to the scene file
  Vec3d scale{1, 1, 1};
  RotationSpec rotate;
  Vec3d translate;
};

// A plane through `point` with the normal `normal` (any length but zero): "above" is the side
// the normal points to.
struct PlaneSpec {
  Vec3d point, normal{0, 1, 0};
};

// A region filled with fluid particles on a lattice of the particle spacing: a box, or a shape.
struct FluidBlockSpec : ShapeSpec {
  std::string type = "box";
  Vec3d min, max;                 // box corners (m)
  std::vector<double> fractions;  // alpha_k, one per phase, summing to 1; or, split by a plane:
  std::vector<double> fractionsBelow, fractionsAbove;
  PlaneSpec plane;
  Vec3d velocity;  // initial velocity of every phase (m/s)

  // The fractions a particle at x starts with.
  const std::vector<double>& fractionsAt(const Vec3d& x) const {
    if (fractionsBelow.empty()) return fractions;
    return dot(x - plane.point, plane.normal) < 0 ? fractionsBelow : fractionsAbove;
  }
};

// Which side of a shaped wall the fluid is on.
enum class WallSide {
  Inside,   // the shape is the fluid's cavity: a container (the wall is a shell around it)
  Outside,  // the shape is solid: an obstacle, or a vessel's wall (a revolution with a thickness)
};

// A pose of a moving wall at a time: a translation and a rotation about the motion's pivot.
struct KeyframeSpec {
  double time = 0;  // s
  Vec3d translate;  // m
  RotationSpec rotate;
};

enum class MotionType { None, Keyframes, Periodic };
enum class Interpolation { Linear, Smooth };

// A wall's prescribed rigid motion (boundaries/wall_motion.hpp), on top of its placement.
struct MotionSpec {
  MotionType type = MotionType::None;
  std::vector<KeyframeSpec> keyframes;
  Interpolation interpolation = Interpolation::Smooth;
  Vec3d amplitude;        // periodic translation amplitude (m)
  double frequency = 0;   // of the translation (Hz)
  Vec3d axis{0, 1, 0};    // periodic rotation axis
  double angularSpeed = 0;  // deg/s
  Vec3d pivot;            // centre of the rotations (m)
};

// A wall sampled with boundary particles: a box tank or solid box, or a shape.
struct WallSpec : ShapeSpec {
  std::string type = "tank";
  Vec3d min, max;                       // box corners (m): the fluid side of a container
  std::vector<std::string> open{"+y"};  // container faces left open (tank only)
  int layers = 2;                       // boundary particle layers (a second layer stops splashes)
  WallSide side = WallSide::Inside;     // shapes only
  MotionSpec motion;

  // A box (`tank`, `solid_box`: min, max, sampled on the lattice) rather than a shape.
  bool isBox() const { return type == "tank" || type == "solid_box"; }
};

enum class EmitterShape { Disc, Rectangle };

// Fluid poured in through an opening (mixture/fluid_sources.hpp).
struct EmitterSpec {
  EmitterShape shape = EmitterShape::Disc;
  Vec3d center;
  Vec3d direction{0, -1, 0};  // any length but zero
  double radius = 0;          // disc (m)
  double width = 0, height = 0;  // rectangle (m)
  Vec3d up{0, 1, 0};          // rectangle: the direction of its height
  double speed = 0;           // m/s
  std::vector<double> fractions;
  double start = 0;           // s
  std::optional<double> end;  // s; unset: until the run ends
};

// A box whose fluid is removed.
struct SinkSpec {
  Vec3d min, max;
};

// A shape of a control: a region's part or a control-particle target (a box by `min` and `max`,
// or a ShapeSpec); targets also have the time they take over.
struct ControlShapeSpec : ShapeSpec {
  std::string type = "box";
  Vec3d min, max;    // box corners (m)
  double time = 0;   // targets: from when this shape is the target (s)
};

struct VelocityKeyframeSpec {
  double time = 0;  // s
  Vec3d velocity;   // m/s
};

enum class ControlSampling { Volume, Surface };

// A control of one phase (control/phase_controls.hpp); which members apply depends on `type`:
// `attract`, `control_particles`, `pattern`, `prescribed_velocity` or `filter`.
struct ControlSpec {
  std::string type = "attract";
  std::string phase;         // the controlled phase's name
  Index phaseIndex = 0;      // resolved by the loader
  double start = 0;          // s
  std::optional<double> end;  // s; unset: until the run ends
  double ramp = 0;           // s
  std::optional<double> release;  // s; the fade out, unset: ramp
  std::vector<ControlShapeSpec> region;  // union; empty: everywhere (filter: required)
  double strength = 0;       // k1 (attract), k2 (control_particles, filter), k4 (pattern)
  // attract:
  Vec3d center;
  MotionSpec motion;         // attract: moves the centre; control_particles: the targets
  // control_particles:
  std::vector<ControlShapeSpec> targets;
  ControlSampling sample = ControlSampling::Volume;
  std::optional<double> spacing;  // of the control particles (m); unset: the particle spacing
  double k3 = 0.1;
  double blend = 0;          // s
  // pattern:
  std::string image;         // PNG, relative to the scene file
  Vec3d origin, uAxis{1, 0, 0}, vAxis{0, 0, -1};
  double width = 0, height = 0, blur = 0;
  // prescribed_velocity:
  Vec3d velocity;
  std::vector<VelocityKeyframeSpec> keyframes;
  // filter:
  double drag = 0;           // k_f (1/s)
};

// How the fluid starts (docs/scene-reference.md, `initial`).
struct InitialSpec {
  bool fitToWalls = true;   // lattice at the same distance from every wall a fluid box touches
  bool hydrostatic = true;  // layers compressed to the hydrostatic pressure of their depth
  // Damped settling before t = 0 (s); unset: 0.3 s where a fluid region is a shape, else none.
  std::optional<double> settle;
  double resolvedSettle(bool shapeFills) const { return settle.value_or(shapeFills ? 0.3 : 0.0); }
};

struct OutputSpec {
  std::vector<std::string> formats{"ply"};  // frame formats
  double checkpointEvery = 0;               // simulated s between checkpoints; 0: none
};

struct Scene {
  std::string name;
  std::string description;
  std::vector<Phase> phases;
  SolverParams solver;  // particles, model and its sub-objects
  TimeSpec time;
  Box domain{{0, 0, 0}, {1, 1, 1}};
  std::vector<FluidBlockSpec> fluid;
  std::vector<WallSpec> walls;
  std::vector<EmitterSpec> emitters;
  std::vector<SinkSpec> sinks;
  std::vector<ControlSpec> controls;
  InitialSpec initial;
  OutputSpec output;
};

}  // namespace mixsph
