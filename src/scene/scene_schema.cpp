#include "scene/scene_schema.hpp"

namespace mixsph {

using schema::IntSpec;
using schema::ListSpec;
using schema::NumberSpec;
using schema::Object;
using schema::TextSpec;

namespace {

// The members of a shape (ShapeSpec) of the given type, for a fluid region or a wall.
template <class S>
void addShape(Object<S>& o, const std::string& type) {
  Object<ProfileSpec> point("a point of a profile");
  point.number("r", &ProfileSpec::r, {.unit = "m", .doc = "Radius.", .min = 0, .required = true})
      .number("h", &ProfileSpec::h, {.unit = "m", .doc = "Height along the axis.", .required = true});
  Object<RotationSpec> rotation("a rotation about the origin");
  rotation.vector3("axis", &RotationSpec::axis, {.doc = "Axis (any length but zero)."})
      .number("degrees", &RotationSpec::degrees, {.unit = "deg", .doc = "Angle, right-handed about the axis."});
  if (type == "sphere") {
    o.vector3("center", &S::center, {.unit = "m", .doc = "Centre.", .required = true})
        .number("radius", &S::radius, {.unit = "m", .doc = "Radius.", .min = 0, .minExclusive = true, .required = true});
  } else if (type == "cylinder") {
    o.vector3("base", &S::base, {.unit = "m", .doc = "Centre of one end.", .required = true})
        .vector3("axis", &S::axis, {.doc = "Direction of the axis from `base` (any length but zero)."})
        .number("radius", &S::radius, {.unit = "m", .doc = "Radius.", .min = 0, .minExclusive = true, .required = true})
        .number("height", &S::height,
                {.unit = "m", .doc = "Length along the axis.", .min = 0, .minExclusive = true, .required = true});
  } else if (type == "revolution") {
    o.list("profile", static_cast<std::vector<ProfileSpec> S::*>(&S::profile), point,
           {.doc = "The profile polyline, (radius, height) points revolved about the axis: only its ends may lie on "
                   "the axis, and it must not cross itself (a wine glass, a funnel: a few points).",
            .minItems = 2,
            .required = true})
        .number("thickness", &S::thickness,
                {.unit = "m",
                 .doc = "Wall thickness: the solid is the profile thickened by it, to one side (a glass; give at "
                        "least `layers` spacings). 0: the solid the profile encloses with the axis.",
                 .min = 0})
        .vector3("origin", &S::origin, {.unit = "m", .doc = "The point of the axis at height 0."})
        .vector3("axis", &S::axis, {.doc = "Direction of the axis (any length but zero)."});
  } else if (type == "mesh") {
    o.text("file", &S::file,
           {.doc = "A closed triangle mesh (OBJ), relative to the scene file; its inside is found by the winding "
                   "number.",
            .required = true});
  }
  o.vector3("scale", &S::scale, {.doc = "Scale per axis, applied first (no zero)."})
      .object("rotate", static_cast<RotationSpec S::*>(&S::rotate), rotation, {.doc = "Rotation, after the scale."})
      .vector3("translate", &S::translate, {.unit = "m", .doc = "Translation, applied last."});
}

Object<Scene> buildSceneSchema() {
  Object<Phase> phase("a phase of the mixture");
  phase.text("name", &Phase::name, {.doc = "Name used in output columns and attributes.", .required = true})
      .number("density", &Phase::restDensity,
              {.unit = "kg/m^3", .doc = "Rest density rho_k.", .min = 0, .minExclusive = true, .required = true})
      .vector3("color", &Phase::color,
               {.unit = "RGB in [0, 1]", .doc = "Display colour, blended by fraction in renders."});

  Object<SolverParams> particles("discretisation");
  particles
      .number("spacing", &SolverParams::spacing,
              {.unit = "m",
               .doc = "Particle spacing s; the rest volume is V0 = s^3.",
               .min = 0,
               .minExclusive = true,
               .required = true})
      .number("support_factor", &SolverParams::supportFactor,
              {.unit = "",
               .doc = "Kernel support radius h in units of s (cubic spline, h = 2 s in the paper).",
               .min = 1,
               .max = 4});

  Object<DragParams> drag("inter-phase drag, Eq. 3 and 16");
  drag.number("coefficient", &DragParams::coefficient,
              {.unit = "1/s", .doc = "k_d of the linear drag M_k = -k_d rho_m alpha_k (u_k - u_m).", .min = 0})
      .choice("integration", &DragParams::integration,
              {{"explicit", DragIntegration::Explicit}, {"implicit", DragIntegration::Implicit}},
              {.doc = "Explicit Eq. 16 (the paper's default) or backward Euler in closed form (any k_d)."});

  Object<TransportParams> transport("phase transport correction, Algorithm 2");
  transport
      .choice("correction", &TransportParams::correction,
              {{"lambda", TransportCorrection::Lambda},
               {"limiter", TransportCorrection::Limiter},
               {"old", TransportCorrection::OldFix},
               {"none", TransportCorrection::None}},
              {.doc = "`lambda`: the paper's iterative flux scaling (Algorithm 2); `limiter`: one pass that scales "
                      "each particle's outflows to the volume it holds, so no fraction goes negative and every "
                      "phase is conserved, for any number of phases and any diffusion; `old`: cancel a pair's "
                      "drift flux that alone would go negative (Jiang et al. 2020); `none`: clamp negatives and "
                      "renormalise."})
      .integer("max_iterations", &TransportParams::maxIterations,
               {.doc = "Lambda updates per step (the paper's max_iter).", .min = 0, .max = 100})
      .number("negative_tolerance", &TransportParams::negativeTolerance,
              {.unit = "",
               .doc = "Lambda: after a round, a particle is corrected again only where a predicted fraction is "
                      "below minus this; one within it is left to the clamp. In transport.json's splash (0.5 s) a round "
                      "leaves every prediction below zero within 1e-11 of it (the round-off of its sums), and "
                      "another round over them and their neighbours would cost a pass over most pairs (0: "
                      "correct every negative, as the paper). The first prediction's negatives are all corrected.",
               .min = 0})
      .boolean("keep_fluxes", &TransportParams::keepFluxes,
               {.doc = "Lambda: evaluate the pairs' fluxes again in each correction (the default), or keep them "
                       "from the first prediction, in 16 bits: about 60 B more per particle and some conservation "
                       "lost to the rounding, and slower (in transport.json's splash the transport took about 1.2 to "
                       "1.4 times as long with them kept)."})
      .boolean("carry_momentum", &TransportParams::carryMomentum,
               {.doc = "Phase volume that moves into a particle brings its phase velocity: after the transport, "
                       "u_k becomes the volume-weighted mean of the volume that stayed and the volume that came in "
                       "(the u_k . grad u_k term the paper drops, in donor-cell form), so the transport keeps every "
                       "phase's momentum (exactly with `limiter`). Off by default (the paper's model): the extra pass over "
                       "the pairs costs about twice the transport's own time (unmixing.json: 14.3 against 4.9 ms "
                       "per step)."})
      .boolean("drop_blocked_drift", &TransportParams::dropBlockedDrift,
               {.doc = "With `lambda` or `limiter`: the drift velocities u_k - u that the correction holds back "
                       "decay in the time a phase takes to cross a particle: each step, u_k - u is scaled by "
                       "mu^c, mu the share of the particle's phase exchange (sum over pairs and phases of "
                       "|T_k,ij|) that the correction let through and c its fastest drift times dt over the "
                       "spacing; the mixture velocity stays. Without it a phase held back at an interface "
                       "between pure layers keeps gaining velocity against a weak drag and, once its particle "
                       "loses the other phase, throws it off (transport.json: drops from the settled tank at 2.7 "
                       "m/s with WCSPH, 6.2 with DFSPH). Off by default (the paper's model); costs a pass over "
                       "the pairs."});

  Object<IncompressibleParams> incompressible("the incompressible solves of `pressure: dfsph`");
  incompressible
      .number("density_tolerance", &IncompressibleParams::densityTolerance,
              {.unit = "",
               .doc = "The constant-density solve iterates until the mean compression the step would leave, "
                      "mean max(0, rho / rho_m - 1), is at most this.",
               .min = 0,
               .minExclusive = true})
      .number("divergence_tolerance", &IncompressibleParams::divergenceTolerance,
              {.unit = "",
               .doc = "The divergence-free solve iterates until the mean compression rate times the time step, "
                      "mean max(0, dt D(rho / rho_m)/Dt), is at most this.",
               .min = 0,
               .minExclusive = true})
      .boolean("divergence_solve", &IncompressibleParams::divergenceSolve,
               {.doc = "Make the velocities divergence-free at the start of each step (Bender & Koschier 2015); "
                       "false: the constant-density solve alone."})
      .integer("max_iterations", &IncompressibleParams::maxIterations,
               {.doc = "Evaluations of each solve at most (at least 2: one update).", .min = 2, .max = 10000})
      .number("relaxation", &IncompressibleParams::relaxation,
              {.unit = "", .doc = "omega of the relaxed Jacobi updates.", .min = 0, .max = 1, .minExclusive = true})
      .number("chebyshev", &IncompressibleParams::chebyshev,
              {.unit = "",
               .doc = "From its third update on, the constant-density solve extrapolates each relaxed Jacobi "
                      "update from the iterate two before (Chebyshev semi-iteration), with this as the spectral "
                      "radius it assumes of the Jacobi: where the pressure of a whole region is still missing "
                      "(an impact, a deep column), Jacobi alone takes tens of evaluations. 0: relaxed Jacobi "
                      "throughout. A solve that ends within three evaluations is the same either way.",
               .min = 0,
               .max = 0.99})
      .number("warm_start", &IncompressibleParams::warmStart,
              {.unit = "",
               .doc = "Each solve starts from this share of the last step's pressure and only adds to it where the "
                      "fluid would be compressed: a region that came out slightly expanded keeps most of its "
                      "pressure for a step instead of dropping into free fall (0: from zero; near 1 the "
                      "pressure ratchets up).",
               .min = 0,
               .max = 0.95})
      .number("release_expansion", &IncompressibleParams::releaseExpansion,
              {.unit = "",
               .doc = "Where an evaluation of a solve leaves the fluid expanded by more than this (1 - rho / rho_m "
                      "after the step in the constant-density solve, the expansion over the step in the "
                      "divergence-free one), its update takes pressure away again, down to zero: the pressure "
                      "that stopped an impact does not go on pushing the fluid away after it. Within it, the "
                      "warm start's pressure stays (1: never taken away).",
               .min = 0,
               .max = 1,
               .minExclusive = true})
      .number("cfl", &IncompressibleParams::cfl,
              {.unit = "",
               .doc = "The scene's time step is taken in parts, counted again before each from the velocities, so "
                      "that every particle moves at most this many particle spacings in each. The explicit "
                      "viscosity stays stable, dt <= h^2 / (4 eta) with eta the larger of `viscosity` and "
                      "`wall_viscosity`: the dynamic model takes it in sub-steps of its own within a longer part, "
                      "the equilibrium model's parts keep within it.",
               .min = 0,
               .max = 2,
               .minExclusive = true})
      .number("drift_cfl", &IncompressibleParams::driftCfl,
              {.unit = "",
               .doc = "Likewise for the phases: a phase drifts at most this many particle spacings relative to the "
                      "mixture in each part.",
               .min = 0,
               .max = 4,
               .minExclusive = true})
      .integer("max_substeps", &IncompressibleParams::maxSubsteps,
               {.doc = "Parts of a step at most.", .min = 1, .max = 1000000})
      .number("max_part", &IncompressibleParams::maxPart,
              {.unit = "s",
               .doc = "The longest part (0: the scene's step). The parts of a step end on the step, each as "
                      "long as the others, so a step a few parts long takes parts shorter than the velocities "
                      "allow: with time.step a frame's and max_part the longest part wanted (such as 0.002), "
                      "they are nearly as long as allowed.",
               .min = 0});

  Object<SolverParams> model("the mixture model and its numerics");
  model
      .choice("type", &SolverParams::model,
              {{"dynamic", MixtureModel::Dynamic}, {"equilibrium", MixtureModel::Equilibrium}},
              {.doc = "`dynamic`: phase velocities tracked (Jiang & Lan 2021); `equilibrium`: local-equilibrium "
                      "drift of the previous model (Jiang et al. 2020)."})
      .choice("pressure", &SolverParams::pressure, {{"wcsph", PressureSolver::Wcsph}, {"dfsph", PressureSolver::Dfsph}},
              {.doc = "Pressure solver: `wcsph`, weakly compressible SPH with the Tait equation (Eq. 12); `dfsph`, "
                      "divergence-free SPH (Bender & Koschier 2017): the pressure that keeps the mixture at its "
                      "rest density, solved for each step (see `incompressible`)."})
      .object("incompressible", &SolverParams::incompressible, incompressible,
              {.doc = "The solves of `pressure: dfsph`."})
      .choice("boundary", &SolverParams::boundary,
              {{"extrapolated", BoundaryMethod::Extrapolated}, {"mirrored", BoundaryMethod::Mirrored}},
              {.doc = "Wall model, boundary particles: `extrapolated`, the wall pressure extrapolated from the "
                      "fluid's around each particle with the hydrostatic gradient (Adami et al. 2012); "
                      "`mirrored`, the particle's own pressure mirrored onto the wall (Akinci et al. 2012), which "
                      "feeds energy into fluid at rest at edges and corners (docs/validation.md)."})
      .number("speed_of_sound", &SolverParams::speedOfSound,
              {.unit = "m/s",
               .doc = "c_s; stiffness kappa = c_s^2 / 7 and dt = c_CFL h / c_s.",
               .min = 0,
               .minExclusive = true})
      .number("stiffness", &SolverParams::stiffness,
              {.unit = "Pa m^3/kg", .doc = "kappa of Eq. 12; 0 derives it from the speed of sound.", .min = 0})
      .number("viscosity", &SolverParams::viscosity,
              {.unit = "m^2/s", .doc = "eta of the artificial viscosity (Eq. 14).", .min = 0})
      .number("wall_viscosity", &SolverParams::wallViscosity,
              {.unit = "m^2/s",
               .doc = "Wall friction eta_w: the artificial viscosity of Eq. 14 against the walls' velocity (no "
                      "slip), which slows fluid sliding along a wall. 0: frictionless walls, where the fluid's own "
                      "`viscosity` acts on the normal part of the relative velocity only (free slip: impacts are "
                      "damped, sliding is not).",
               .min = 0})
      .vector3("gravity", &SolverParams::gravity, {.unit = "m/s^2", .doc = "Gravitational acceleration g."})
      .object("drag", &SolverParams::drag, drag, {.doc = "Inter-phase drag."})
      .number("diffusion", &SolverParams::diffusion,
              {.unit = "m^2/s", .doc = "C_d of the phase diffusion (Eq. 8, 18).", .min = 0})
      .object("transport", &SolverParams::transport, transport, {.doc = "Phase transport correction."})
      .number("separation", &SolverParams::separation,
              {.unit = "s", .doc = "C_m of the equilibrium model's drift (0.05 in the paper's comparison).", .min = 0})
      .number("equilibrium_response", &SolverParams::equilibriumResponse,
              {.unit = "s",
               .doc = "Time over which the equilibrium model's drift follows the mixture acceleration (first-order "
                      "lag); 0 follows it at once, which the pressure noise of weakly compressible SPH makes unstable "
                      "at C_m = 0.05 (docs/validation.md).",
               .min = 0})
      .number("phase_threshold", &SolverParams::phaseThreshold,
              {.unit = "",
               .doc = "A phase whose fraction is below this carries the mixture velocity (no drift).",
               .min = 0,
               .max = 0.01})
      .number("epsilon", &SolverParams::epsilon,
              {.unit = "",
               .doc = "Regulariser eps of Eq. 14 and 18 (times h^2).",
               .min = 0,
               .max = 1,
               .minExclusive = true});

  Object<TimeSpec> time("time stepping and output rate");
  time.number("step", &TimeSpec::step,
              {.unit = "s",
               .doc = "Time step dt. Give this or `cfl`, not both. With `model.pressure: dfsph` the largest step (0.002 "
                      "if not given), which the solver takes in parts as the velocities need.",
               .min = 0,
               .minExclusive = true})
      .number("cfl", &TimeSpec::cfl,
              {.unit = "",
               .doc = "c_CFL with dt = c_CFL h / c_s. Used when `step` is unset; 0.9 if neither is given (the "
                      "paper's 0.1 ms at s = 0.005 m is 0.885). The paper names 0.5 to 2, but for h = 2 s the "
                      "explicit step's acoustic limit lies just above 0.9: fluid at rest rings at 1.0 and blows "
                      "up at 1.2.",
               .min = 0,
               .max = 4,
               .minExclusive = true})
      .number("end", &TimeSpec::end, {.unit = "s", .doc = "Simulated time to reach.", .min = 0, .minExclusive = true})
      .number("frame_rate", &TimeSpec::frameRate,
              {.unit = "1/s",
               .doc = "Frames written per simulated second (the paper: 400 steps a frame).",
               .min = 0,
               .minExclusive = true});

  Object<Box> domain("simulation domain");
  domain.vector3("min", &Box::lo, {.unit = "m", .doc = "Lower corner.", .required = true})
      .vector3("max", &Box::hi,
               {.unit = "m",
                .doc = "Upper corner. Fluid farther than the support radius outside the domain is removed.",
                .required = true});

  // What every fluid region has besides its shape.
  Object<PlaneSpec> plane("a plane");
  plane.vector3("point", &PlaneSpec::point, {.unit = "m", .doc = "A point of the plane."})
      .vector3("normal", &PlaneSpec::normal, {.doc = "Its normal, towards \"above\" (any length but zero)."});
  auto addContents = [plane](Object<FluidBlockSpec>& o) {
    o.numbers("fractions", &FluidBlockSpec::fractions,
              {.doc = "Volume fraction of each phase, in the order of `phases`; they sum to 1. Give this, or "
                      "`fractions_below` and `fractions_above` with a `plane`.",
               .min = 0,
               .max = 1})
        .numbers("fractions_below", &FluidBlockSpec::fractionsBelow,
                 {.doc = "A two-coloured fill: the fractions of the particles below `plane`.", .min = 0, .max = 1})
        .numbers("fractions_above", &FluidBlockSpec::fractionsAbove,
                 {.doc = "The fractions of the particles on or above `plane`.", .min = 0, .max = 1})
        .object("plane", &FluidBlockSpec::plane, plane, {.doc = "The plane splitting a two-coloured fill."})
        .vector3("velocity", &FluidBlockSpec::velocity, {.unit = "m/s", .doc = "Initial velocity of every phase."});
  };
  Object<FluidBlockSpec> box("a box of fluid");
  box.vector3("min", &FluidBlockSpec::min, {.unit = "m", .doc = "Lower corner.", .required = true})
      .vector3("max", &FluidBlockSpec::max, {.unit = "m", .doc = "Upper corner.", .required = true});
  addContents(box);
  // Fluid shapes: the lattice points inside, those closer than 0.9 spacings to a wall particle
  // left out.
  auto fluidShape = [&](const std::string& type, const std::string& title) {
    Object<FluidBlockSpec> o(title);
    addShape(o, type);
    addContents(o);
    return o;
  };

  Object<RotationSpec> keyRotation("a rotation about the motion's pivot");
  keyRotation.vector3("axis", &RotationSpec::axis, {.doc = "Axis (any length but zero)."})
      .number("degrees", &RotationSpec::degrees, {.unit = "deg", .doc = "Angle, right-handed about the axis."});
  Object<KeyframeSpec> keyframe("a pose of a moving wall");
  keyframe.number("time", &KeyframeSpec::time, {.unit = "s", .doc = "When the wall has this pose.", .required = true})
      .vector3("translate", &KeyframeSpec::translate, {.unit = "m", .doc = "Translation from the wall's placement."})
      .object("rotate", &KeyframeSpec::rotate, keyRotation,
              {.doc = "Rotation about `pivot`, before the translation (interpolated as a rotation vector: exact for "
                      "keyframes about one axis)."});
  Object<MotionSpec> motion("a wall's prescribed rigid motion");
  motion
      .choice("type", &MotionSpec::type,
              {{"none", MotionType::None}, {"keyframes", MotionType::Keyframes}, {"periodic", MotionType::Periodic}},
              {.doc = "`keyframes`: poses at times, interpolated; `periodic`: a translation A sin(2 pi f t) and a "
                      "rotation at a constant angular speed; `none`: the wall stands still."})
      .list("keyframes", &MotionSpec::keyframes, keyframe,
            {.doc = "Keyframes, in increasing time; before the first and after the last the wall holds their pose."})
      .choice("interpolation", &MotionSpec::interpolation,
              {{"linear", Interpolation::Linear}, {"smooth", Interpolation::Smooth}},
              {.doc = "Between keyframes: `linear` (the velocity jumps at each keyframe) or `smooth` (a C1 cubic, "
                      "Catmull-Rom, starting and ending at rest)."})
      .vector3("amplitude", &MotionSpec::amplitude, {.unit = "m", .doc = "Periodic: translation amplitude A."})
      .number("frequency", &MotionSpec::frequency, {.unit = "Hz", .doc = "Periodic: frequency f of the translation.", .min = 0})
      .vector3("axis", &MotionSpec::axis, {.doc = "Periodic: rotation axis through `pivot` (any length but zero)."})
      .number("angular_speed", &MotionSpec::angularSpeed,
              {.unit = "deg/s", .doc = "Periodic: angular speed of the rotation, right-handed about `axis`."})
      .vector3("pivot", &MotionSpec::pivot, {.unit = "m", .doc = "The point the rotations turn about."});

  Object<WallSpec> tank("a container: a hollow box holding fluid inside");
  tank.vector3("min", &WallSpec::min, {.unit = "m", .doc = "Lower corner of the inside.", .required = true})
      .vector3("max", &WallSpec::max, {.unit = "m", .doc = "Upper corner of the inside.", .required = true})
      .strings("open", &WallSpec::open,
               {.doc = "Faces left open, from `-x`, `+x`, `-y`, `+y`, `-z`, `+z` (default: an open top)."})
      .integer("layers", &WallSpec::layers, {.doc = "Layers of boundary particles.", .min = 1, .max = 4});
  Object<WallSpec> solid("a solid box the fluid flows around");
  solid.vector3("min", &WallSpec::min, {.unit = "m", .doc = "Lower corner.", .required = true})
      .vector3("max", &WallSpec::max, {.unit = "m", .doc = "Upper corner.", .required = true})
      .integer("layers", &WallSpec::layers, {.doc = "Layers of boundary particles.", .min = 1, .max = 4});
  const TextSpec motionDoc{.doc = "A prescribed rigid motion: the wall's particles move, and their velocity enters the "
                                  "pressure and viscous terms, so the wall pushes and (with `wall_viscosity`) drags "
                                  "fluid."};
  tank.object("motion", &WallSpec::motion, motion, motionDoc);
  solid.object("motion", &WallSpec::motion, motion, motionDoc);

  auto wallShape = [&](const std::string& type, const std::string& title) {
    Object<WallSpec> o(title);
    addShape(o, type);
    o.choice("side", &WallSpec::side, {{"inside", WallSide::Inside}, {"outside", WallSide::Outside}},
             {.doc = "`inside`: the shape is the fluid's cavity, a container (the wall is a shell around it); "
                     "`outside`: the shape is solid, an obstacle or a vessel's wall (a revolution with a thickness).",
              .required = true})
        .integer("layers", &WallSpec::layers, {.doc = "Layers of boundary particles.", .min = 1, .max = 4})
        .object("motion", &WallSpec::motion, motion, motionDoc);
    return o;
  };

  Object<EmitterSpec> emitter("an opening fluid is poured in through");
  emitter
      .choice("shape", &EmitterSpec::shape, {{"disc", EmitterShape::Disc}, {"rectangle", EmitterShape::Rectangle}},
              {.doc = "The opening: a disc of `radius` or a rectangle of `width` by `height`."})
      .vector3("center", &EmitterSpec::center, {.unit = "m", .doc = "Centre of the opening.", .required = true})
      .vector3("direction", &EmitterSpec::direction,
               {.doc = "The way the fluid leaves the opening, its normal (any length but zero)."})
      .number("radius", &EmitterSpec::radius, {.unit = "m", .doc = "Disc: radius.", .min = 0})
      .number("width", &EmitterSpec::width, {.unit = "m", .doc = "Rectangle: width.", .min = 0})
      .number("height", &EmitterSpec::height, {.unit = "m", .doc = "Rectangle: height, along `up`.", .min = 0})
      .vector3("up", &EmitterSpec::up, {.doc = "Rectangle: the direction of its height (made perpendicular to `direction`)."})
      .number("speed", &EmitterSpec::speed,
              {.unit = "m/s",
               .doc = "Speed U of the emitted fluid: the volume rate is the opening's area times U (layers of the "
                      "lattice, points closer than 0.9 spacings to fluid already there skipped).",
               .min = 0,
               .minExclusive = true,
               .required = true})
      .numbers("fractions", &EmitterSpec::fractions,
               {.doc = "Volume fraction of each phase of the emitted fluid; they sum to 1.", .min = 0, .max = 1,
                .required = true})
      .number("start", &EmitterSpec::start, {.unit = "s", .doc = "When the emitter opens.", .min = 0})
      .number("end", &EmitterSpec::end, {.unit = "s", .doc = "When it closes (unset: never).", .min = 0});
  Object<SinkSpec> sink("a box whose fluid is removed");
  sink.vector3("min", &SinkSpec::min, {.unit = "m", .doc = "Lower corner.", .required = true})
      .vector3("max", &SinkSpec::max, {.unit = "m", .doc = "Upper corner.", .required = true});

  // Controls of individual phases (SPEC section 5).
  auto controlShape = [&](const std::string& type, const std::string& title, bool target) {
    Object<ControlShapeSpec> o(title);
    if (type == "box")
      o.vector3("min", &ControlShapeSpec::min, {.unit = "m", .doc = "Lower corner.", .required = true})
          .vector3("max", &ControlShapeSpec::max, {.unit = "m", .doc = "Upper corner.", .required = true});
    else
      addShape(o, type);
    if (target)
      o.number("time", &ControlShapeSpec::time,
               {.unit = "s", .doc = "From when this shape is the target (the first is also before).", .min = 0});
    return o;
  };
  auto controlShapes = [&](bool target) {
    const std::string what = target ? "a target" : "a part of the region";
    return std::vector<std::pair<std::string, Object<ControlShapeSpec>>>{
        {"box", controlShape("box", what + ": a box", target)},
        {"sphere", controlShape("sphere", what + ": a sphere", target)},
        {"cylinder", controlShape("cylinder", what + ": a cylinder", target)},
        {"revolution", controlShape("revolution", what + ": a solid of revolution", target)},
        {"mesh", controlShape("mesh", what + ": a closed mesh", target)}};
  };
  Object<VelocityKeyframeSpec> velocityKey("a prescribed velocity at a time");
  velocityKey.number("time", &VelocityKeyframeSpec::time, {.unit = "s", .doc = "Time.", .required = true})
      .vector3("velocity", &VelocityKeyframeSpec::velocity, {.unit = "m/s", .doc = "u at that time.", .required = true});
  auto control = [&](const std::string& type, const std::string& title) {
    Object<ControlSpec> o(title);
    o.text("phase", &ControlSpec::phase, {.doc = "Name of the phase it acts on.", .required = true})
        .number("start", &ControlSpec::start, {.unit = "s", .doc = "When it starts acting.", .min = 0})
        .number("end", &ControlSpec::end, {.unit = "s", .doc = "When it stops (unset: never).", .min = 0})
        .number(
            "ramp", &ControlSpec::ramp,
            {.unit = "s", .doc = "Fades in over this long after `start` and out before `end` (smoothstep).", .min = 0})
        .number("release", &ControlSpec::release,
                {.unit = "s", .doc = "Fades out over this long before `end` instead (unset: `ramp`).", .min = 0});
    if (type != "prescribed_velocity" && type != "control_particles")
      o.taggedList("region", &ControlSpec::region, &ControlShapeSpec::type, controlShapes(false),
                   {.doc = type == "filter" ? "The filter: the union of these shapes (at least one)."
                                            : "Where it acts: the union of these shapes (empty: everywhere).",
                    .required = type == "filter"});
    if (type == "attract") {
      o.number("strength", &ControlSpec::strength,
               {.unit = "m^2/s^2", .doc = "k1 of the far field F = -k1 m_k (x - x0) / |x - x0|^2.", .required = true})
          .vector3("center", &ControlSpec::center, {.unit = "m", .doc = "The centre x0.", .required = true})
          .object("motion", &ControlSpec::motion, motion, {.doc = "Moves the centre (keyframes or periodic)."});
    } else if (type == "control_particles") {
      o.taggedList("targets", &ControlSpec::targets, &ControlShapeSpec::type, controlShapes(true),
                   {.doc = "The shapes the control particles sample, in time order: each is the target from its "
                           "`time` until the next's.",
                    .minItems = 1,
                    .required = true})
          .choice("sample", &ControlSpec::sample,
                  {{"volume", ControlSampling::Volume}, {"surface", ControlSampling::Surface}},
                  {.doc = "Control particles on the lattice points inside each shape, or one layer half a spacing "
                          "inside its surface."})
          .number("spacing", &ControlSpec::spacing,
                  {.unit = "m",
                   .doc = "Spacing of the control particles (unset: twice the particle spacing, about four within h "
                          "of a fluid particle).",
                   .min = 0,
                   .minExclusive = true})
          .number("strength", &ControlSpec::strength,
                  {.unit = "m/s^2",
                   .doc = "k2 of the near field F = -m_k sum_j k2 / (rho_j + k3) cos(pi r / (4 h)) x_ij / r.",
                   .required = true})
          .number("k3", &ControlSpec::k3,
                  {.unit = "", .doc = "k3, added to the fake density rho_j.", .min = 0, .minExclusive = true})
          .number(
              "blend", &ControlSpec::blend,
              {.unit = "s", .doc = "Each target fades in (the one before out) over this long from its time.", .min = 0})
          .object("motion", &ControlSpec::motion, motion, {.doc = "Moves all the targets (rigidly)."});
    } else if (type == "pattern") {
      o.text("image", &ControlSpec::image,
             {.doc = "A PNG (converted to grey), relative to the scene file: c(x) is its grey level in [0, 1].",
              .required = true})
          .vector3("origin", &ControlSpec::origin, {.unit = "m", .doc = "The image's lower left corner.", .required = true})
          .vector3("u_axis", &ControlSpec::uAxis, {.doc = "Along the image's width (any length but zero)."})
          .vector3("v_axis", &ControlSpec::vAxis,
                   {.doc = "Along its height, upwards in the image (not parallel to `u_axis`; made perpendicular)."})
          .number("width", &ControlSpec::width,
                  {.unit = "m", .doc = "Width along `u_axis`.", .min = 0, .minExclusive = true, .required = true})
          .number("height", &ControlSpec::height,
                  {.unit = "m", .doc = "Height along `v_axis`.", .min = 0, .minExclusive = true, .required = true})
          .number("blur", &ControlSpec::blur,
                  {.unit = "m", .doc = "Standard deviation of a Gaussian blur of the image.", .min = 0})
          .number("strength", &ControlSpec::strength,
                  {.unit = "m^2/s^2", .doc = "k4 of F = -m_k k4 grad c (towards dark).", .required = true});
    } else if (type == "prescribed_velocity") {
      o.vector3("velocity", &ControlSpec::velocity, {.unit = "m/s", .doc = "u (when no keyframes are given)."})
          .list("keyframes", &ControlSpec::keyframes, velocityKey,
                {.doc = "u at times, in increasing time, linear between them (before the first and after the last: "
                        "theirs)."});
    } else if (type == "filter") {
      o.number("drag", &ControlSpec::drag,
               {.unit = "1/s", .doc = "k_f: the phase's velocity inside the filter relaxes to rest at this rate.",
                .min = 0, .required = true})
          .number("strength", &ControlSpec::strength,
                  {.unit = "m/s^2",
                   .doc = "k2 of the near field of control particles filling the filter (0: none).",
                   .min = 0})
          .number("k3", &ControlSpec::k3,
                  {.unit = "", .doc = "k3 of the near field.", .min = 0, .minExclusive = true})
          .number("spacing", &ControlSpec::spacing,
                  {.unit = "m", .doc = "Spacing of the control particles filling the filter (unset: twice the "
                                       "particle spacing).", .min = 0, .minExclusive = true});
    }
    return o;
  };

  Object<InitialSpec> initial("how the fluid starts");
  initial
      .boolean("fit_to_walls", &InitialSpec::fitToWalls,
               {.doc = "A fluid box's lattice starts half a spacing from each wall face it lies against; where its "
                       "extent is not a multiple of the spacing, the rest goes to the free side, or half to each "
                       "side between two walls, so the particles sit at the same distance from every wall they "
                       "touch (false: from the box's lower corner)."})
      .boolean("hydrostatic", &InitialSpec::hydrostatic,
               {.doc = "Each column of fluid is compressed along gravity so that its density is the hydrostatic one "
                       "of its depth (Tait's equation inverted), as engineering SPH codes start: the fluid begins at "
                       "rest instead of with a pressure shock (false: every particle at the rest spacing)."})
      .number("settle", &InitialSpec::settle,
              {.unit = "s",
               .doc = "Simulated time the fluid settles for before t = 0, the phases held in place: first 300 "
                      "steps of a tenth of the time step, strongly damped (particles that a fill cut from the "
                      "lattice starts too close to a curved wall are pushed off it), then this long at the time "
                      "step, its velocities damped by e every 30 ms (it flows into the gaps beside the wall); then "
                      "set to rest. Default: 0.3 s where a fluid region is a shape, none for boxes (fitted to "
                      "their walls); 0: no settling.",
               .min = 0});

  Object<OutputSpec> output("what a run writes");
  output
      .strings("formats", &OutputSpec::formats,
               {.doc = "Frame formats: `ply` (binary PLY) and `vtu` (VTK XML, with `frames.pvd` listing the frames "
                       "for ParaView); `mixsph run --format` overrides the list."})
      .number("checkpoint_every", &OutputSpec::checkpointEvery,
              {.unit = "s",
               .doc = "Simulated time between checkpoints: the whole state, written to `checkpoints/` of the run "
                      "folder (the newest two kept), from which `mixsph run --resume FOLDER` continues bit for bit. "
                      "`mixsph run --checkpoint-every` overrides it; 0: none (an interrupted run still writes one).",
               .min = 0});

  Object<Scene> scene("a mixsph scene");
  scene.text("name", &Scene::name, {.doc = "Name of the scene, recorded in the outputs.", .required = true})
      .text("description", &Scene::description, {.doc = "What the scene shows."})
      .list("phases", &Scene::phases, phase,
            {.doc = "The phases, K >= 2 (at most 16).", .minItems = 2, .maxItems = 16, .required = true})
      .object("particles", &Scene::solver, particles, {.doc = "Discretisation.", .required = true})
      .object("time", &Scene::time, time, {.doc = "Time stepping."})
      .object("model", &Scene::solver, model, {.doc = "Mixture model and numerics."})
      .object("domain", &Scene::domain, domain, {.doc = "Simulation domain.", .required = true})
      .taggedList("fluid", &Scene::fluid, &FluidBlockSpec::type,
                  {{"box", box},
                   {"sphere", fluidShape("sphere", "a ball of fluid")},
                   {"cylinder", fluidShape("cylinder", "a cylinder of fluid")},
                   {"revolution", fluidShape("revolution", "fluid in a solid of revolution")},
                   {"mesh", fluidShape("mesh", "fluid filling a closed mesh")}},
                  {.doc = "Fluid regions: boxes, fitted to the walls they touch, or shapes, filled with the lattice "
                          "points inside them (and inside the domain) but for those closer than 0.9 spacings to a wall "
                          "particle. May be empty where emitters bring the fluid."})
      .taggedList(
          "walls", &Scene::walls, &WallSpec::type,
          {{"tank", tank},
           {"solid_box", solid},
           {"sphere", wallShape("sphere", "a spherical wall")},
           {"cylinder", wallShape("cylinder", "a cylindrical wall with flat ends")},
           {"revolution", wallShape("revolution", "a wall of revolution: a glass, a funnel")},
           {"mesh", wallShape("mesh", "a wall given by a closed triangle mesh (OBJ)")}},
          {.doc = "Walls sampled with boundary particles: boxes on the lattice, shapes with `layers` layers "
                  "of samples spread evenly over their surfaces, no hole wider than the spacing "
                  "(geometry/shell_sampling.hpp). The preview renderer draws boxes as outlines and shapes as glass."})
      .list("emitters", &Scene::emitters, emitter,
            {.doc = "Openings that pour fluid in; stats.csv counts the particles `emitted`, and the volume "
                    "accounting adds their volume."})
      .list("sinks", &Scene::sinks, sink,
            {.doc = "Boxes that take fluid out; stats.csv counts the particles `removed` (with those leaving the "
                    "domain), and the volume accounting subtracts their volume."})
      .taggedList("controls", &Scene::controls, &ControlSpec::type,
                  {{"attract", control("attract", "far-field attraction of a phase to a centre")},
                   {"control_particles", control("control_particles", "control particles pulling a phase into shapes")},
                   {"pattern", control("pattern", "an image's grey level as a potential for a phase")},
                   {"prescribed_velocity",
                    control("prescribed_velocity", "particles held, the two phases' velocities prescribed")},
                   {"filter", control("filter", "a region that holds a phase back while the others pass")}},
                  {.doc = "Forces on one phase alone (SPEC section 5), each between its `start` and `end`; the phases "
                          "should share a density (1000 in the paper's scenes) so that they do not separate by "
                          "themselves."})
      .object("initial", &Scene::initial, initial, {.doc = "How the fluid starts."})
      .object("output", &Scene::output, output, {.doc = "Output."});
  return scene;
}

}  // namespace

const schema::Object<Scene>& sceneSchema() {
  static const Object<Scene> schema = buildSceneSchema();
  return schema;
}

std::string sceneReferenceMarkdown() {
  std::vector<schema::SectionDoc> sections;
  sceneSchema().document(sections, "");
  const std::string preamble =
      "# Scene file reference\n\n"
      "Generated by `mixsph scene-reference` from the one description of the format in\n"
      "`src/scene/scene_schema.cpp`; a test keeps this page equal to it. A scene is a JSON object;\n"
      "unknown keys are errors. Units are SI. Any value can be overridden on the command line with\n"
      "`--set path=value`, e.g. `--set model.drag.integration=implicit` or `--set phases[0].density=800`\n"
      "(the value is read as JSON when it parses as JSON, as a string otherwise).\n\n"
      "Coordinates: y is up in the shipped scenes (gravity (0, -9.81, 0)); a tank's default open face is `+y`.\n";
  return schema::renderReference(sections, preamble);
}

}  // namespace mixsph
