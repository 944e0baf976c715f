#include "io/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/build_info.hpp"
#include "core/error.hpp"
#include "core/timer.hpp"
#include "mixture/diagnostics.hpp"
#include "scene/scene_builder.hpp"
#include "scene/scene_loader.hpp"

namespace mixsph {

Simulation::Simulation(Scene scene, std::string source, ExecutionPolicy policy)
    : scene_(std::move(scene)), source_(std::move(source)) {
  solver_ = makeSolver(scene_, source_, policy);
  volume0_ = diagnose(*solver_).volume;
  energyInput_ = solver_->walls().moves() || !solver_->emitters().empty() || !solver_->controls().empty();
}

std::uint64_t Simulation::totalSteps(const RunLimits& limits) const {
  if (limits.steps) return *limits.steps;
  Scene s = scene_;
  if (limits.endTime) s.time.end = *limits.endTime;
  return mixsph::totalSteps(s);
}

FrameRecord Simulation::record(std::uint64_t frame, const StageTimes& msPerStep, const std::vector<double>& minAlpha,
                               double corrected, double clamped) {
  const MixtureDiagnostics d = diagnose(*solver_);
  FrameRecord r;
  r.frame = frame;
  r.step = solver_->stepCount();
  r.time = solver_->time();
  r.dt = solver_->params().timeStep;
  r.fluidCount = d.fluidCount;
  r.maxSpeed = d.maxSpeed;
  r.meanDensityError = d.meanDensityError;
  r.maxDensityError = d.maxDensityError;
  r.kineticEnergy = d.kineticEnergy;
  r.potentialEnergy = d.potentialEnergy;
  r.volume = d.volume;
  r.minAlpha = minAlpha.empty() ? d.minAlpha : minAlpha;
  // What the numerics lost: the volume now, with what sinks and the domain's faces took, less
  // what emitters brought, against all the volume the scene has had.
  const auto& in = solver_->emittedVolume();
  const auto& out = solver_->removedVolume();
  for (std::size_t k = 0; k < d.volume.size(); ++k) {
    const double had = volume0_[k] + in[k];
    r.volumeRelError.push_back(had > 0 ? (d.volume[k] + out[k] - in[k] - volume0_[k]) / had : 0.0);
  }
  r.emitted = solver_->emittedParticles();
  r.removed = solver_->sunkParticles() + solver_->removedParticles();
  r.msPerStep = msPerStep;
  r.correctedParticles = corrected;
  r.clampedParticles = clamped;
  return r;
}

RunResult Simulation::run(const RunLimits& limits, RunOutput* output, ProgressSink* progress,
                          const std::function<void(const FrameRecord&)>& onFrame) {
  const std::uint64_t total = totalSteps(limits);
  const std::uint64_t perFrame = stepsPerFrame(scene_);
  const Index K = solver_->phases().count();
  const double endTime = double(total) * solver_->params().timeStep;
  RunResult result;
  result.maxVolumeError.assign(K, 0.0);
  Stopwatch wall;
  StageTimes frameSum, runSum;
  std::uint64_t frameSteps = 0;
  std::vector<double> minAlpha(K, std::numeric_limits<double>::max());

  const FrameRecord first = record(0, {}, {}, 0, 0);
  const SolverParams& params = solver_->params();
  EnergyWatch energy(
      first.kineticEnergy + first.potentialEnergy,
      EnergyWatch::referenceFloor(diagnose(*solver_).mass, norm(params.gravity), params.supportRadius()));
  auto emit = [&](const FrameRecord& r) {
    for (Index k = 0; k < K; ++k)
      result.maxVolumeError[k] = std::max(result.maxVolumeError[k], std::abs(r.volumeRelError[k]));
    const std::optional<std::string> warning = energy.observe(r.frame, r.time, r.kineticEnergy + r.potentialEnergy);
    if (warning && !energyInput_) {
      result.warnings.push_back(*warning);
      if (progress) progress->warn(*warning);
    }
    if (output) output->writeFrame(*solver_, r);
    if (onFrame) onFrame(r);
    ++result.frames;
  };
  emit(first);
  double corrected = 0, clamped = 0;
  std::uint64_t frame = 0;
  try {
    for (std::uint64_t s = 0; s < total; ++s) {
      solver_->step();
      const StageTimes& t = solver_->lastStepTimes();
      frameSum += t;
      runSum += t;
      ++frameSteps;
      const TransportReport& tr = solver_->lastTransport();
      for (Index k = 0; k < K; ++k) minAlpha[k] = std::min(minAlpha[k], double(tr.minPredicted[k]));
      corrected += tr.correctedParticles;
      clamped += tr.negativeParticles;
      const bool last = s + 1 == total;
      if ((s + 1) % perFrame == 0 || last) {
        StageTimes mean = frameSum;
        const double inv = 1.0 / double(frameSteps);
        mean *= inv;
        emit(record(++frame, mean, minAlpha, corrected * inv, clamped * inv));
        corrected = clamped = 0;
        frameSum = {};
        frameSteps = 0;
        std::fill(minAlpha.begin(), minAlpha.end(), std::numeric_limits<double>::max());
      }
      if (progress) progress->update(solver_->time(), endTime, s + 1, total, wall.seconds());
    }
    result.completed = true;
  } catch (const BlowUpError& e) {
    result.failure = e.what();
  }
  if (progress) progress->finish();
  result.energy = {.initial = energy.initial(),
                   .final = energy.last(),
                   .reference = energy.reference(),
                   .largestGrowth = energy.largestGrowth(),
                   .checked = !energyInput_};
  result.steps = solver_->stepCount();
  result.wallSeconds = wall.seconds();
  if (result.steps > 0) {
    const double inv = 1.0 / double(result.steps);
    result.meanMs = runSum;
    result.meanMs *= inv;
  }
  if (output) output->writeSummary(summary(result));
  return result;
}

schema::Json Simulation::summary(const RunResult& result) const {
  using schema::Json;
  const MixtureSolver& s = *solver_;
  Json errors = Json::object();
  for (Index k = 0; k < s.phases().count(); ++k) errors[s.phases()[k].name] = result.maxVolumeError[k];
  Json j = Json::object();
  j["scene"] = scene_.name;
  j["source"] = source_;
  j["status"] = result.completed ? "completed" : "blew up";
  if (!result.completed) j["failure"] = result.failure;
  j["mixsph"] = {{"version", build::version()},
                 {"commit", build::commit()},
                 {"precision", build::precision()},
                 {"build_type", build::buildType()},
                 {"native_tuning", build::nativeTuning()},
                 {"compiler", build::compiler()}};
  j["threads"] = resolvedThreadCount(s.policy());
  j["particles"] = {{"fluid_initial", s.initialParticleCount()},
                    {"fluid_final", s.particleCount()},
                    {"emitted", s.emittedParticles()},
                    {"removed_by_sinks", s.sunkParticles()},
                    {"removed_leaving_domain", s.removedParticles()},
                    {"boundary", s.walls().particleCount()}};
  j["steps"] = result.steps;
  j["frames"] = result.frames;
  j["simulated_time_s"] = s.time();
  j["wall_time_s"] = result.wallSeconds;
  j["ms_per_step"] = {{"neighbors", result.meanMs.neighbors},
                      {"density", result.meanMs.density},
                      {"momentum", result.meanMs.momentum},
                      {"transport", result.meanMs.transport},
                      {"step", result.meanMs.step},
                      {"control", result.meanMs.control}};
  j["max_volume_rel_error"] = errors;
  // Kinetic + potential (J, stats.csv's columns): the first and last frame's, and the largest
  // growth over the first in % of the reference energy (io/energy_watch.hpp).
  j["energy"] = {{"initial_J", result.energy.initial},
                 {"final_J", result.energy.final},
                 {"reference_J", result.energy.reference},
                 {"largest_growth_percent", 100 * result.energy.largestGrowth},
                 {"growth_checked", result.energy.checked}};
  j["warnings"] = result.warnings;
  j["derived"] = derivedValues(scene_);
  j["parameters"] = resolvedScene(scene_);
  return j;
}

}  // namespace mixsph
