#pragma once
// Plain parameters of the mixture solver, with the defaults at the declaration. The scene
// loader fills them (docs/scene-reference.md describes every one); the solver never sees JSON.

#include "core/vec3.hpp"
#include "neighbors/cell_sort.hpp"
#include "transport/transport_params.hpp"

namespace mixsph {

// Which mixture model moves the phases (SPEC sections 2 and 6).
enum class MixtureModel {
  Dynamic,      // phase velocities tracked (Jiang & Lan 2021), the default
  Equilibrium,  // drift from the local-equilibrium assumption (Jiang et al. 2020)
};

// How pressure is computed from the density. WCSPH (Eq. 12) is the paper's choice; DFSPH
// solves for the pressure that keeps the mixture incompressible (mixture/pressure_solve.hpp).
enum class PressureSolver { Wcsph, Dfsph };

// The incompressible solves of DFSPH (Bender & Koschier 2017): relaxed Jacobi until the mean
// predicted compression (density solve) and the mean compression rate times dt (divergence
// solve) fall below their tolerances.
struct IncompressibleParams {
  double densityTolerance = 1e-4;     // mean max(0, rho / rho_m - 1) after the step
  double divergenceTolerance = 1e-3;  // mean max(0, dt D(rho / rho_m)/Dt)
  bool divergenceSolve = true;        // the divergence-free solve at the start of each step
  int maxIterations = 100;            // of each solve
  double relaxation = 0.7;            // omega of the Jacobi updates
  // The spectral radius the density solve's Chebyshev semi-iteration assumes of its relaxed
  // Jacobi, from the third update on (0: relaxed Jacobi throughout).
  double chebyshev = 0.9;
  double warmStart = 0.8;             // a solve starts from this share of the last step's solution
  // Where an evaluation leaves the fluid expanded by more than this (relative density, or the
  // relative expansion in a step), the update takes pressure away again, down to zero.
  double releaseExpansion = 2e-3;
  // The scene's step is taken in parts (counted again before each), so that in each a particle
  // moves at most cfl s and a phase drifts at most driftCfl s relative to it (s the spacing). The
  // explicit viscosity stays stable (dt <= h^2 / (4 eta)): in sub-steps within a part with the
  // dynamic model, by shorter parts with the equilibrium model.
  double cfl = 0.4;
  double driftCfl = 2.0;
  int maxSubsteps = 1000;
  // The longest part (s), for steps longer than it (a frame's: the parts then end on the step
  // only once a frame); 0: the scene's step.
  double maxPart = 0;
};

// How walls act on the fluid (SPEC section 4): boundary particles whose pressure is
// extrapolated from the fluid (Adami et al. 2012), or mirrored from the particle's own
// (Akinci et al. 2012). boundaries/particle_walls.hpp has both.
enum class BoundaryMethod { Extrapolated, Mirrored };

// How the inter-phase drag of Eq. 16 is integrated.
enum class DragIntegration {
  Explicit,  // the paper's default; stable while k_d dt rho_m / rho_k stays below ~1
  Implicit,  // backward Euler in closed form, stable for any k_d
};

struct DragParams {
  double coefficient = 10.0;  // k_d (1/s), the linear drag of Eq. 3: M_k = -k_d rho_m alpha_k u_mk
  DragIntegration integration = DragIntegration::Explicit;
};

struct SolverParams {
  double spacing = 0.005;       // s, particle spacing (m); V0 = s^3
  double supportFactor = 2.0;   // h = supportFactor * s
  double timeStep = 1e-4;       // dt (s), resolved from the scene's step or CFL factor
  double speedOfSound = 88.5;   // c_s (m/s)
  double stiffness = 0.0;       // kappa (Pa per kg/m^3); 0: c_s^2 / 7
  double viscosity = 0.05;      // eta of the artificial viscosity, Eq. 14 (m^2/s); below ~0.04 a
                                // compressed lattice at rest rearranges (docs/validation.md, walls)
  double wallViscosity = 0.0;   // eta_w, wall friction (no slip) on top of the free-slip viscosity (m^2/s)
  Vec3d gravity{0.0, -9.81, 0.0};
  MixtureModel model = MixtureModel::Dynamic;
  PressureSolver pressure = PressureSolver::Wcsph;
  BoundaryMethod boundary = BoundaryMethod::Extrapolated;
  IncompressibleParams incompressible;  // pressure = Dfsph
  double separation = 0.05;           // C_m of the equilibrium model (s)
  double equilibriumResponse = 0.02;  // time over which its drift follows the acceleration (s); 0: at once
  DragParams drag;
  double diffusion = 0.0;  // C_d (m^2/s)
  TransportParams transport;  // transport/transport_params.hpp
  double phaseThreshold = 1e-6;         // fraction below which a phase moves with the mixture
  double epsilon = 0.01;                // regulariser of Eq. 14 and 18
  Box domain{{-1, -1, -1}, {1, 1, 1}};  // fluid leaving it is removed (m)

  double supportRadius() const { return supportFactor * spacing; }
  double restVolume() const { return spacing * spacing * spacing; }
  double resolvedStiffness() const { return stiffness > 0 ? stiffness : speedOfSound * speedOfSound / 7.0; }
};

}  // namespace mixsph
