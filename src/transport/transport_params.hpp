#pragma once
// Plain parameters of the phase transport (SPEC section 3), with the defaults at the
// declaration. They belong to transport/; mixture/solver_params.hpp holds them as
// SolverParams::transport, and the scene loader fills them (model.transport in
// docs/scene-reference.md).

namespace mixsph {

// How the phase transport keeps fractions non-negative (SPEC section 3).
enum class TransportCorrection {
  Lambda,   // the paper's iterative per-particle flux scaling (Algorithm 2)
  Limiter,  // one pass: each particle's outflows scaled to what it holds (outflow_limiter.hpp)
  OldFix,   // cancel a pair's drift flux when it alone would go negative (Jiang et al. 2020)
  None,     // clamp negatives to zero and renormalise
};

struct TransportParams {
  // The limiter by default: it keeps every phase for any K and C_d where two rounds of lambda
  // do not (docs/validation.md, correction); scenes that reproduce the paper name `lambda`.
  TransportCorrection correction = TransportCorrection::Limiter;
  int maxIterations = 2;  // lambda updates per step (the paper's max_iter = 2), 0..100
  // lambda: after a round, a particle is corrected again only where a prediction is below
  // -negativeTolerance; one within it, the round-off of the round's sums, goes to the clamp.
  double negativeTolerance = 1e-9;
  bool keepFluxes = false;  // lambda: keep the first prediction's fluxes (memory) or evaluate them again
  // Phase volume that moves into a particle brings its phase velocity (momentum_carry.hpp):
  // the u_k . grad u_k term the paper drops, in donor-cell form. Off by default, the paper's
  // model: on, it costs twice the transport's time (docs/validation.md, correction).
  bool carryMomentum = false;
  // Drift the correction holds back decays (PhaseTransport::dropBlockedDrift). Off by default
  // (the paper's model).
  bool dropBlockedDrift = false;
};

}  // namespace mixsph
