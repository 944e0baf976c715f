#pragma once
// Whole-fluid measures of a solver state: what the statistics file and the tests report.
// Sums are taken in double over fixed blocks in a fixed order, so they are reproducible
// for any thread count.

#include <vector>

#include "mixture/mixture_solver.hpp"

namespace mixsph {

struct MixtureDiagnostics {
  Index fluidCount = 0;
  double maxSpeed = 0;           // max |u_i| (m/s)
  double meanDensityError = 0;   // mean of rho_i / rho_m,i - 1
  double maxDensityError = 0;    // max of rho_i / rho_m,i - 1
  std::vector<double> volume;    // per phase, sum_i alpha_k,i V0 (m^3)
  std::vector<Vec3d> centroid;   // per phase, volume-weighted centre sum alpha_k x / sum alpha_k (m)
  std::vector<double> minAlpha;  // per phase, min_i alpha_k,i
  Vec3d momentum;                // sum_i sum_k alpha_k rho_k V0 u_k (kg m/s)
  double mass = 0;               // sum_i sum_k m_k,i, with the phase masses m_k,i = alpha_k,i rho_k V0 (kg)
  // Mechanical energy of the phases (SPEC section 5's phase masses): the kinetic energy of each
  // phase with its own velocity (not the mixture's: the drift carries energy too), and the
  // potential energy in gravity above potentialReference(). Elastic energy (WCSPH's
  // compression) is not counted.
  double kineticEnergy = 0;    // sum_i sum_k 1/2 m_k,i |u_k,i|^2 (J)
  double potentialEnergy = 0;  // sum_i sum_k m_k,i (-g . (x_i - x_ref)) (J)
};

MixtureDiagnostics diagnose(const MixtureSolver& solver);

// x_ref, the zero of the potential energy: the corner of `domain` lowest along g (on each axis
// the face g points to; the lower face where g has no component), so that the potential energy
// -g . (x - x_ref) is >= 0 everywhere in the domain. With y up and g = (0, -9.81, 0): the
// domain's lower corner, and the potential energy is m |g| (y - domain.min.y).
Vec3d potentialReference(const Box& domain, const Vec3d& g);

}  // namespace mixsph
