#include "io/id_order.hpp"

namespace mixsph {

std::vector<Index> particlesInIdOrder(const MixtureSolver& solver) {
  const auto id = solver.store().get(solver.fields().id);
  // Ids run over 0..N0-1 and on over the emitted particles; particles that left leave gaps.
  constexpr Index kGone = ~Index(0);
  std::vector<Index> byId(solver.initialParticleCount() + solver.emittedParticles(), kGone);
  for (Index i = 0; i < Index(id.size()); ++i) byId[id[i]] = i;
  std::vector<Index> order;
  order.reserve(id.size());
  for (Index i : byId)
    if (i != kGone) order.push_back(i);
  return order;
}

}  // namespace mixsph
