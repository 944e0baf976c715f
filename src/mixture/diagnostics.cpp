#include "mixture/diagnostics.hpp"

#include <algorithm>
#include <limits>

namespace mixsph {

Vec3d potentialReference(const Box& domain, const Vec3d& g) {
  Vec3d ref;
  for (int d = 0; d < 3; ++d) ref[d] = g[d] > 0 ? domain.hi[d] : domain.lo[d];
  return ref;
}

MixtureDiagnostics diagnose(const MixtureSolver& solver) {
  const FieldStore& s = solver.store();
  const FluidFields& fld = solver.fields();
  const Index K = solver.phases().count();
  const Index n = s.size();
  const auto x = s.get(fld.x);
  const auto u = s.get(fld.u);
  const auto uk = s.get(fld.uk);
  const auto alpha = s.get(fld.alpha);
  const auto rho = s.get(fld.rho);
  const auto rhoM = s.get(fld.rhoM);
  const auto rhoK = solver.phases().restDensities();
  const double V0 = solver.params().restVolume();
  const Vec3d g = solver.params().gravity;
  const Vec3d xRef = potentialReference(solver.params().domain, g);

  struct Partial {
    double maxSpeed2 = 0, errSum = 0, errMax = -std::numeric_limits<double>::max();
    std::vector<double> vol, minA;
    std::vector<Vec3d> moment;
    Vec3d momentum;
    double mass = 0, kinetic2 = 0, potential = 0;  // each per unit rest volume V0; kinetic2 = 2 E_kin / V0
  };
  std::vector<Partial> partials(blockCount(n));
  forEachBlock(solver.policy(), n, [&](Index begin, Index end, Index b) {
    Partial& p = partials[b];
    p.vol.assign(K, 0.0);
    p.minA.assign(K, std::numeric_limits<double>::max());
    p.moment.assign(K, Vec3d{});
    for (Index i = begin; i < end; ++i) {
      p.maxSpeed2 = std::max(p.maxSpeed2, double(squaredNorm(u[i])));
      const double err = double(rho[i]) / double(rhoM[i]) - 1.0;
      p.errSum += err;
      p.errMax = std::max(p.errMax, err);
      double mass = 0;  // sum_k m_k,i / V0
      for (Index k = 0; k < K; ++k) {
        const double a = alpha[std::size_t(i) * K + k];
        const Vec3d u_k(uk[std::size_t(i) * K + k]);
        p.vol[k] += a;
        p.minA[k] = std::min(p.minA[k], a);
        p.moment[k] += Vec3d(x[i]) * a;
        p.momentum += u_k * (a * double(rhoK[k]));
        p.kinetic2 += a * double(rhoK[k]) * squaredNorm(u_k);
        mass += a * double(rhoK[k]);
      }
      p.mass += mass;
      p.potential += mass * dot(g, xRef - Vec3d(x[i]));
    }
  });

  MixtureDiagnostics d;
  d.fluidCount = n;
  d.volume.assign(K, 0.0);
  d.minAlpha.assign(K, n ? std::numeric_limits<double>::max() : 0.0);
  d.centroid.assign(K, Vec3d{});
  double maxSpeed2 = 0, errSum = 0, errMax = n ? -std::numeric_limits<double>::max() : 0.0;
  for (const Partial& p : partials) {
    maxSpeed2 = std::max(maxSpeed2, p.maxSpeed2);
    errSum += p.errSum;
    errMax = std::max(errMax, p.errMax);
    d.momentum += p.momentum * V0;
    d.mass += p.mass * V0;
    d.kineticEnergy += 0.5 * p.kinetic2 * V0;
    d.potentialEnergy += p.potential * V0;
    for (Index k = 0; k < K; ++k) {
      d.volume[k] += p.vol[k];
      d.minAlpha[k] = std::min(d.minAlpha[k], p.minA[k]);
      d.centroid[k] += p.moment[k];
    }
  }
  for (Index k = 0; k < K; ++k) {
    if (d.volume[k] > 0) d.centroid[k] = d.centroid[k] / d.volume[k];
    d.volume[k] *= V0;
  }
  d.maxSpeed = std::sqrt(maxSpeed2);
  d.meanDensityError = n ? errSum / n : 0.0;
  d.maxDensityError = errMax;
  return d;
}

}  // namespace mixsph
