#pragma once
// Helpers shared by the tests: scenes from JSON text, solvers of a few hand-placed particles,
// whole-run measures.

#include <memory>
#include <string>
#include <vector>

#include "boundaries/akinci_boundary.hpp"
#include "mixture/diagnostics.hpp"
#include "mixture/mixture_solver.hpp"
#include "scene/scene_builder.hpp"
#include "scene/scene_loader.hpp"

namespace mixsph::test {

inline std::string sourceDir() {
  return MIXSPH_SOURCE_DIR;
}
inline std::string binary() {
  return MIXSPH_BINARY;
}

inline Scene sceneFromJson(const std::string& text) {
  return readScene(schema::Json::parse(text), "test scene");
}

inline Scene sceneFile(const std::string& relative, const std::vector<std::string>& overrides = {}) {
  return loadScene(sourceDir() + "/" + relative, overrides);
}

// A solver of the given particles with no walls, in a domain reaching 0.5 m around them.
inline std::unique_ptr<MixtureSolver> freeParticles(SolverParams p, const std::vector<Phase>& phases,
                                                    const InitialFluid& fluid, ExecutionPolicy policy = {}) {
  Vec3d lo(1e30, 1e30, 1e30), hi(-1e30, -1e30, -1e30);
  for (const Vec3& x : fluid.x) {
    lo = cwiseMin(lo, Vec3d(x));
    hi = cwiseMax(hi, Vec3d(x));
  }
  p.domain = Box{lo - Vec3d(0.5, 0.5, 0.5), hi + Vec3d(0.5, 0.5, 0.5)};
  return std::make_unique<MixtureSolver>(p, PhaseTable(phases), fluid,
                                         std::make_unique<AkinciBoundary>(BoundaryParticles()), policy);
}

// sum_k alpha_k rho_k u_k over all particles, per unit rest volume.
inline Vec3d phaseMomentum(const MixtureSolver& s) {
  return diagnose(s).momentum;
}

}  // namespace mixsph::test
