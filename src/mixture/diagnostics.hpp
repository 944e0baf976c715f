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
};

MixtureDiagnostics diagnose(const MixtureSolver& solver);

}  // namespace mixsph
