#include "mixture/diagnostics.hpp"

#include <algorithm>
#include <limits>

namespace mixsph {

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

  struct Partial {
    double maxSpeed2 = 0, errSum = 0, errMax = -std::numeric_limits<double>::max();
    std::vector<double> vol, minA;
    std::vector<Vec3d> moment;
    Vec3d momentum;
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
      for (Index k = 0; k < K; ++k) {
        const double a = alpha[std::size_t(i) * K + k];
        p.vol[k] += a;
        p.minA[k] = std::min(p.minA[k], a);
        p.moment[k] += Vec3d(x[i]) * a;
        p.momentum += Vec3d(uk[std::size_t(i) * K + k]) * (a * double(rhoK[k]));
      }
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
