#pragma once
// The near field of shape control (SPEC section 5, after Thürey et al. 2009): control particles
// j sampling a target shape attract phase k of the fluid particles within h,
//
//   F_n(x_i) = - m_k,i sum_j k2 / (rho_j + k3) cos(pi r_ij / (4 h)) x_ij / r_ij,
//
// with the fake density rho_j = V0 sum_i alpha_k,i W_ji of phase k around control particle j, so
// that a control particle already surrounded by the phase pulls less (k3 = 0.1 keeps it finite).
//
// The targets follow one another in time: target i is the shape from its time until the next
// one's, the first also before its time; with a blend time b the next target fades in (and the
// last out) linearly over b seconds from its time, both pulling meanwhile, each with its
// weight. All targets move with one rigid motion (boundaries/wall_motion.hpp).
//
// Each step the control particles are posed and sorted into the solver's grid (still targets
// only when the set of targets pulling changes), and every pass is a gather, a cell at a time:
// the fake density over the fluid around each control particle, then the force over the
// control particles around each fluid particle (only those with phase k inside the control
// particles' bounding box grown by h). Each cell gathers its neighbourhood's candidates once
// (as the neighbour search does) and its particles sum over them in kLanes partial sums, so
// the loops vectorise. Nothing depends on the thread count.

#include <span>
#include <vector>

#include "boundaries/wall_motion.hpp"
#include "core/vec3_array.hpp"
#include "geometry/aabb.hpp"
#include "mixture/phase_control.hpp"
#include "neighbors/cell_sort.hpp"
#include "neighbors/neighbor_list.hpp"

namespace mixsph {

struct ControlTarget {
  double time = 0;             // s
  std::vector<Vec3d> points;   // the control particles of the shape, placed (m)
};

class ControlParticles {
 public:
  ControlParticles(std::vector<ControlTarget> targets, RigidMotion motion, double blend, Real k2, Real k3 = Real(0.1));

  // Adds weight times the near-field acceleration of `phase` (per unit phase mass, times
  // rho_i / rho_m,i) to accel (K per particle).
  void add(const ExecutionPolicy& policy, const ControlState& state, Index phase, Real weight, std::span<Vec3> accel);

  // After add(): the control particles of that step, their weights and fake densities.
  ConstVec3ArrayView positions() const { return sorted_.view(); }
  std::span<const Real> weights() const { return weight_; }
  std::span<const Real> fakeDensities() const { return density_; }
  // The weight of each target at t.
  std::vector<double> targetWeights(double t) const;
  void targetWeights(double t, std::vector<double>& weights) const;  // into `weights`, reusing it
  std::size_t allocatedBytes() const;

 private:
  void place(const ExecutionPolicy& policy, double t, const UniformGrid& grid);
  // The cells the passes visit, after each place(): those of the control particles and of the
  // fluid within h of their box.
  void findCells(const UniformGrid& grid, Real h);

  std::vector<ControlTarget> targets_;
  RigidMotion motion_;
  double blend_;
  Real k2_, k3_;
  bool still_;
  std::vector<double> weights_;        // of this step (scratch)
  std::vector<double> placedWeights_;  // the target weights the particles were last placed with
  Vec3Columns posed_, sorted_;
  std::vector<Index> posedTarget_, target_;  // the target of each control particle
  std::vector<Real> weight_, density_;
  std::vector<Real> coef_;                 // weight k2 / (rho_j + k3) of each control particle
  std::vector<CandidateBuffer> buffers_;   // one per thread
  CellSort sort_;
  Aabb reach_;  // the control particles' box
  std::vector<Index> controlCells_, reachCells_;
  bool cellsStale_ = true;
};

}  // namespace mixsph
