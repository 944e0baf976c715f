#pragma once
// The transport fix of the divergence-free mixture model (Jiang et al. 2020), the paper's
// "old fix" row: a pair whose drift flux alone (T_m,ij dt, of any phase) would drive the
// fraction of i or of j negative loses its drift flux for all phases; the diffusion flux is
// kept. The test is per pair, so several "safe" fluxes can still drive a fraction negative;
// fractions are then clamped to [0, 1] and normalised.

#include "transport/phase_transport.hpp"

namespace mixsph {

class OldFixCorrection final : public TransportScheme {
 public:
  void predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
               TransportReport& report) override;
  bool clampsAboveOne() const override { return true; }
  void carryMomentum(const ExecutionPolicy& policy, const TransportInputs& in,
                     const PhaseVelocityCarry& v) const override;
};

}  // namespace mixsph
