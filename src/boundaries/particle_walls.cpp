#include "boundaries/particle_walls.hpp"

#include <algorithm>
#include <stdexcept>
#include <type_traits>

#include "neighbors/neighbor_lanes.hpp"

namespace mixsph {

void ParticleWalls::prepare(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel,
                            Real spacing) {
  particles_.prepare(policy, grid, kernel, spacing);
  if (!moving_.empty()) moving_.prepare(policy, grid, kernel, spacing);
}

void ParticleWalls::moveTo(const ExecutionPolicy& policy, const UniformGrid& grid, double t) {
  if (!moving_.empty()) moving_.place(policy, grid, t);
}

void ParticleWalls::findNeighbors(const ExecutionPolicy& policy, const UniformGrid& grid,
                                  const CubicSplineKernel& kernel, ConstVec3ArrayView x,
                                  std::span<const Index> fluidCellStart) {
  neighbors_.buildSorted(policy, grid, kernel.supportRadius(), x, fluidCellStart, particles_.positions(),
                         particles_.cellStart(), /*excludeSelf=*/false, particles_.cellsNearWalls());
  if (!moving_.empty())
    movingNeighbors_.buildSorted(policy, grid, kernel.supportRadius(), x, fluidCellStart, moving_.view().x,
                                 moving_.cellStart(), /*excludeSelf=*/false, moving_.cellsNearWalls());
}

void ParticleWalls::addDensity(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, ConstVec3ArrayView x,
                               std::span<Real> ratio) const {
  const CubicSplineKernel kernel = kernelRef;  // a local copy stays in registers
  auto add = [&](const WallSampleView& walls, const NeighborList& neighbors) {
    const ConstVec3ArrayView xb = walls.x;
    const auto Vb = walls.volume;
    forEachParticle(policy, x.size(), [&](Index i) {
      if (neighbors[i].empty()) return;
      const Vec3 xi = x[i];
      Real sum[kLanes] = {};
      forEachNeighborLane(neighbors, i, [&](int t, Index b, Real w) {
        const Real dx = xi.x - xb.x[b], dy = xi.y - xb.y[b], dz = xi.z - xb.z[b];
        sum[t] += w * Vb[b] * kernel.W(std::sqrt(dx * dx + dy * dy + dz * dz));
      });
      ratio[i] += laneSum(sum);
    });
  };
  add(particles_.view(), neighbors_);
  if (!moving_.empty()) add(moving_.view(), movingNeighbors_);
}

void ParticleWalls::velocityGradients(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef,
                                      ConstVec3ArrayView x, std::span<Vec3> G, std::span<Real> c) const {
  const CubicSplineKernel kernel = kernelRef;
  auto add = [&](const WallSampleView& walls, const NeighborList& neighbors) {
    const ConstVec3ArrayView xb = walls.x;
    const auto Vb = walls.volume;
    const auto vb = walls.velocity;
    forEachParticle(policy, x.size(), [&](Index i) {
      if (neighbors[i].empty()) return;
      const Vec3 xi = x[i];
      Real gx[kLanes] = {}, gy[kLanes] = {}, gz[kLanes] = {}, sc[kLanes] = {};
      forEachNeighborLane(neighbors, i, [&](int t, Index b, Real w) {
        const Vec3 x_ib = xi - xb[b];
        const Real s = w * Vb[b] * kernel.gradFactor(std::sqrt(squaredNorm(x_ib)));
        gx[t] += s * x_ib.x;
        gy[t] += s * x_ib.y;
        gz[t] += s * x_ib.z;
        if (!vb.empty()) sc[t] += s * dot(vb[b], x_ib);
      });
      G[i] += laneSum(gx, gy, gz);
      if (!vb.empty()) c[i] += laneSum(sc);
    });
  };
  forEachParticle(policy, x.size(), [&](Index i) { G[i] = Vec3{}; });
  if (!c.empty()) forEachParticle(policy, x.size(), [&](Index i) { c[i] = 0; });
  add(particles_.view(), neighbors_);
  if (!moving_.empty()) add(moving_.view(), movingNeighbors_);
}

void ParticleWalls::addForces(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, const ForceInputs& in,
                              std::span<Vec3> f) const {
  // The two shares of ForceInputs: for static walls, the push without pressure, G_i of these walls alone.
  const bool push = in.push != Vec3{}, split = !in.wallGrad.empty();
  if ((push || split) && !moving_.empty())
    throw std::logic_error("ParticleWalls::addForces: the pressure force in two shares is for static walls");
  if ((push && in.pressure) || (split && (!in.pressure || in.viscosity != 0 || in.wallFriction > 0)))
    throw std::logic_error(
        "ParticleWalls::addForces: the push goes with the viscous force, the rest with the pressure");
  addForcesOf(particles_.view(), neighbors_, policy, kernel, in, f);
  if (!moving_.empty()) addForcesOf(moving_.view(), movingNeighbors_, policy, kernel, in, f);
}

void ParticleWalls::addForcesOf(const WallSampleView& walls, const NeighborList& neighbors,
                                const ExecutionPolicy& policy, const CubicSplineKernel& kernel, const ForceInputs& in,
                                std::span<Vec3> f) const {
  // The variants chosen outside the loops, which a branch would keep from being vectorised.
  // Without viscosity (DFSPH's solves) the loop reads neither the velocities nor the normals.
  const bool moving = !walls.velocity.empty(), friction = in.wallFriction > 0;
  const bool viscous = in.viscosity != 0 || friction;
  if (in.push != Vec3{}) {  // the viscous force's pass, static walls (addForces)
    if (!viscous)
      addForcesWith<false, false, false, false, true>(walls, neighbors, policy, kernel, in, f);
    else
      friction ? addForcesWith<false, false, true, true, true>(walls, neighbors, policy, kernel, in, f)
               : addForcesWith<false, false, false, true, true>(walls, neighbors, policy, kernel, in, f);
    return;
  }
  auto with = [&](auto extrapolated) {
    constexpr bool e = decltype(extrapolated)::value;
    if (!viscous)
      moving ? addForcesWith<e, true, false, false>(walls, neighbors, policy, kernel, in, f)
             : addForcesWith<e, false, false, false>(walls, neighbors, policy, kernel, in, f);
    else if (moving)
      friction ? addForcesWith<e, true, true, true>(walls, neighbors, policy, kernel, in, f)
               : addForcesWith<e, true, false, true>(walls, neighbors, policy, kernel, in, f);
    else
      friction ? addForcesWith<e, false, true, true>(walls, neighbors, policy, kernel, in, f)
               : addForcesWith<e, false, false, true>(walls, neighbors, policy, kernel, in, f);
  };
  // Without pressure (p not read, gravity 0) the mirrored variant gives p_b = 0 and skips the
  // extrapolation's pass over the fluid neighbours.
  if (pressure_ == WallPressure::Extrapolated && in.pressure)
    with(std::true_type{});
  else
    with(std::false_type{});
}

template <bool Extrapolated, bool Moving, bool Friction, bool Viscous, bool Push>
void ParticleWalls::addForcesWith(const WallSampleView& walls, const NeighborList& neighbors,
                                  const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef,
                                  const ForceInputs& in, std::span<Vec3> f) const {
  const CubicSplineKernel kernel = kernelRef;
  const ConstVec3ArrayView xb = walls.x;
  const auto vb = walls.velocity, ab = walls.acceleration;
  const auto nb = walls.normal;
  const auto Vb = walls.volume;
  const Real eta = in.viscosity, etaW = in.wallFriction;
  const Real gh = norm(in.gravity) * kernel.supportRadius();  // the most g . x_ib can lower p_b by, per rho_i
  forEachParticle(policy, in.x.size(), [&](Index i) {
    if (neighbors[i].empty()) return;
    const Vec3 xi = in.x[i], ui = in.u[i];
    const Real pi = in.pressure ? in.p[i] : Real(0), rhoi = in.rho[i], rhoMi = in.rhoM[i];
    // The pressure and the point it is carried to the samples from (see the header).
    Real pBase = pi;
    Vec3 xBase = xi;
    if constexpr (Extrapolated) {
      Real sw[kLanes] = {}, sp[kLanes] = {}, sx[kLanes] = {}, sy[kLanes] = {}, sz[kLanes] = {};
      auto add = [&](int t, Index j, Real dx, Real dy, Real dz, Real w) {
        const Real Wij = w * kernel.W(std::sqrt(dx * dx + dy * dy + dz * dz));
        sw[t] += Wij;
        sp[t] += Wij * in.p[j];
        sx[t] += Wij * dx;
        sy[t] += Wij * dy;
        sz[t] += Wij * dz;
      };
      if (!in.fluidPoints.empty()) {
        forEachNeighborRecord(
            *in.fluidNeighbors, in.fluidPoints, i, xi, [](const Index*) {},
            [&](int t, Index j, const Vec3& x_ij, Real, Real w) { add(t, j, -x_ij.x, -x_ij.y, -x_ij.z, w); });
      } else {
        forEachNeighborLane(*in.fluidNeighbors, i, [&](int t, Index j, Real w) {
          add(t, j, in.x.x[j] - xi.x, in.x.y[j] - xi.y, in.x.z[j] - xi.z, w);
        });
      }
      const Real W0 = kernel.W0(), sumW = W0 + laneSum(sw);
      pBase = (W0 * pi + laneSum(sp)) / sumW;
      xBase = xi + laneSum(sx, sy, sz) / sumW;
    }
    // The pressure's share alone (ForceInputs::wallGrad): p_b = c - rho_i g . x_ib >= c - rho_i |g| h.
    // Where that may clamp, the samples' force less the push rho_i S_i, which is in the velocities.
    Real pushed = 0;
    if constexpr (!Moving && !Viscous)
      if (!in.wallGrad.empty()) {
        const Real c = pBase + rhoi * dot(in.gravity, xi - xBase);
        if (c >= rhoi * gh) {
          f[i] -= (pi + c) * in.wallGrad[i];
          return;
        }
        pushed = rhoi;
      }
    Real fx[kLanes] = {}, fy[kLanes] = {}, fz[kLanes] = {};
    forEachNeighborLane(neighbors, i, [&](int t, Index b, Real w) {
      const Vec3 x_ib = xi - xb[b];
      const Real r2 = squaredNorm(x_ib);
      const Real g = kernel.gradFactor(std::sqrt(r2));
      // Eq. 13 against the sample, per unit volume of i: - V_b (p_i + p_b) grad W_ib, with p_b
      // carried from the base along the wall's momentum balance rho (g - a_b).
      Vec3 gb = in.gravity;
      if constexpr (Moving)
        if (in.wallAcceleration) gb -= ab[b];
      const Real pb = std::max(Real(0), pBase + rhoi * dot(gb, xb[b] - xBase));
      Real s = -Vb[b] * (pi + pb);
      if constexpr (!Moving && !Viscous) s -= pushed * Vb[b] * dot(in.gravity, x_ib);
      if constexpr (Push) s += rhoi * Vb[b] * dot(in.push, x_ib);
      if constexpr (Viscous) {
        // Eq. 14 against the sample with rho_j = rho_i and m_j = rho_m,i V_b, times rho_i for
        // "per unit volume": free slip (eta, normal relative velocity) and friction (eta_w).
        Vec3 u_ib = ui;
        if constexpr (Moving) u_ib -= vb[b];
        // The normal n = m / |m|, the free-slip term divided by |m|^2 with the rest.
        const Vec3 m = unpackDirection(nb[b]);
        const Real mm = squaredNorm(m);
        Real damping = eta * std::min(dot(u_ib, m) * dot(m, x_ib), Real(0));  // normal approach
        if constexpr (Friction) damping += etaW * std::min(dot(u_ib, x_ib), Real(0)) * mm;
        s += rhoMi * Vb[b] * damping / ((r2 + in.epsH2) * mm);
      }
      s *= w * g;
      fx[t] += s * x_ib.x;
      fy[t] += s * x_ib.y;
      fz[t] += s * x_ib.z;
    });
    f[i] += laneSum(fx, fy, fz);
  });
}

std::size_t ParticleWalls::allocatedBytes() const {
  return neighbors_.allocatedBytes() + particles_.size() * (4 * sizeof(Real) + sizeof(PackedNormal)) +
         particles_.cellsNearWalls().size() + particles_.cellStart().size() * sizeof(Index) +
         movingNeighbors_.allocatedBytes() + moving_.allocatedBytes();
}

}  // namespace mixsph
