#pragma once
// Where fluid enters and leaves a scene: emitters insert layers of particles, sinks take them
// out (the scene's `emitters` and `sinks`).
//
// An emitter is a disc or a rectangle with a centre, a unit direction (its normal, the way the
// fluid goes), a speed U and the fractions of what it pours, between a start and an end time.
// A layer is the square lattice of the spacing s over the opening, n points; a layer is emitted
// every n s^3 / (A U) seconds, so that the volume rate is exactly the opening's area A times U
// (the layers lie n s^3 / A apart along the direction, about s). Each layer starts where the
// fluid emitted at its due time would be by now, moving at U along the direction. A point closer
// than 0.9 s to fluid already there is skipped (fluid backing up into the nozzle), and only what
// is emitted is counted.

#include <vector>

#include "core/vec3.hpp"
#include "neighbors/cell_sort.hpp"

namespace mixsph {

struct EmitterParams {
  Vec3d center, direction{0, -1, 0};  // direction: unit
  bool disc = true;
  double radius = 0;           // disc (m)
  double width = 0, height = 0;  // rectangle (m): height along `up` projected into the opening
  Vec3d up{0, 1, 0};
  double speed = 0;            // U (m/s)
  std::vector<Real> fractions;  // alpha_k of the emitted fluid
  double start = 0, end = 0;   // s
};

class Emitter {
 public:
  Emitter(const EmitterParams& params, double spacing);

  const EmitterParams& params() const { return p_; }
  // The opening's area A and the number of points of a layer.
  double area() const { return area_; }
  Index layerSize() const { return Index(layer_.size()); }
  // The points of the layers due by time t (each placed where it has travelled to since its due
  // time), appended to `points`; the emitter moves on past them.
  void due(double t, std::vector<Vec3>& points);
  // When the next layer is due.
  double nextDue() const { return next_; }
  // Goes on from a checkpoint: the next layer is due at `t`.
  void resumeAt(double t) { next_ = t; }

 private:
  EmitterParams p_;
  std::vector<Vec3d> layer_;  // points of a layer, centred on the opening
  double area_ = 0, interval_ = 0, next_ = 0;
};

// Sinks: boxes whose fluid is removed.
struct FluidSources {
  std::vector<EmitterParams> emitters;
  std::vector<Box> sinks;
  bool empty() const { return emitters.empty() && sinks.empty(); }
};

}  // namespace mixsph
