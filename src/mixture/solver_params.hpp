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

// How pressure is computed from the density. WCSPH (Eq. 12) is the paper's choice.
enum class PressureSolver { Wcsph };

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
