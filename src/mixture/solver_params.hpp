#pragma once
// Plain parameters of the mixture solver, with the defaults at the declaration. The scene
// loader fills them (docs/scene-reference.md describes every one); the solver never sees JSON.

#include "core/vec3.hpp"
#include "neighbors/cell_sort.hpp"

namespace mixsph {

// Which mixture model moves the phases (SPEC sections 2 and 6).
enum class MixtureModel {
  Dynamic,      // phase velocities tracked (Jiang & Lan 2021), the default
  Equilibrium,  // drift from the local-equilibrium assumption (Jiang et al. 2020)
};

// How pressure is computed from the density. WCSPH (Eq. 12) is the paper's choice.
enum class PressureSolver { Wcsph };

// How walls act on the fluid (SPEC section 4).
enum class BoundaryMethod { Akinci };

// How the inter-phase drag of Eq. 16 is integrated.
enum class DragIntegration {
  Explicit,  // the paper's default; stable while k_d dt rho_m / rho_k stays below ~1
  Implicit,  // backward Euler in closed form, stable for any k_d
};

// How the phase transport keeps fractions non-negative (SPEC section 3).
enum class TransportCorrection {
  Lambda,  // the paper's iterative per-particle flux scaling (Algorithm 2)
  OldFix,  // cancel a pair's drift flux when it alone would go negative (Jiang et al. 2020)
  None,    // clamp negatives to zero and renormalise
};

struct DragParams {
  double coefficient = 10.0;  // k_d (1/s), the linear drag of Eq. 3: M_k = -k_d rho_m alpha_k u_mk
  DragIntegration integration = DragIntegration::Explicit;
};

struct TransportParams {
  TransportCorrection correction = TransportCorrection::Lambda;
  int maxIterations = 2;   // lambda updates per step (the paper's max_iter = 2)
  bool keepFluxes = false;  // lambda: keep the first prediction's fluxes (memory) or evaluate them again
};

struct SolverParams {
  double spacing = 0.005;       // s, particle spacing (m); V0 = s^3
  double supportFactor = 2.0;   // h = supportFactor * s
  double timeStep = 1e-4;       // dt (s), resolved from the scene's step or CFL factor
  double speedOfSound = 88.5;   // c_s (m/s)
  double stiffness = 0.0;       // kappa (Pa per kg/m^3); 0: c_s^2 / 7
  double viscosity = 0.02;      // eta of the artificial viscosity, Eq. 14 (m^2/s)
  double wallViscosity = 0.02;  // eta against walls: friction, and damping of wall impacts (m^2/s)
  Vec3d gravity{0.0, -9.81, 0.0};
  MixtureModel model = MixtureModel::Dynamic;
  PressureSolver pressure = PressureSolver::Wcsph;
  BoundaryMethod boundary = BoundaryMethod::Akinci;
  double separation = 0.05;           // C_m of the equilibrium model (s)
  double equilibriumResponse = 0.02;  // time over which its drift follows the acceleration (s); 0: at once
  DragParams drag;
  double diffusion = 0.0;  // C_d (m^2/s)
  TransportParams transport;
  double phaseThreshold = 1e-6;         // fraction below which a phase moves with the mixture
  double epsilon = 0.01;                // regulariser of Eq. 14 and 18
  Box domain{{-1, -1, -1}, {1, 1, 1}};  // fluid leaving it is removed (m)

  double supportRadius() const { return supportFactor * spacing; }
  double restVolume() const { return spacing * spacing * spacing; }
  double resolvedStiffness() const { return stiffness > 0 ? stiffness : speedOfSound * speedOfSound / 7.0; }
};

}  // namespace mixsph
