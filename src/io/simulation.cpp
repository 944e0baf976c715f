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

Simulation::Simulation(Scene scene, std::string source, ExecutionPolicy policy, Start start)
    : scene_(std::move(scene)), source_(std::move(source)) {
  solver_ = makeSolver(scene_, source_, policy, start == Start::Settled);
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
                               double corrected, double clamped, double parts) {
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
  r.parts = parts;
  return r;
}

RunResult Simulation::run(const RunLimits& limits, RunOutput* output, ProgressSink* progress,
                          const std::function<void(const FrameRecord&)>& onFrame, const RunControl& control) {
  const Index K = solver_->phases().count();
  const bool resumed = loop_.has_value();
  if (!resumed) {
    loop_.emplace();
    loop_->total = totalSteps(limits);
    loop_->maxVolumeError.assign(K, 0.0);
    loop_->minAlpha.assign(K, std::numeric_limits<double>::max());
  }
  RunLoop& loop = *loop_;
  const std::uint64_t total = loop.total;
  const std::uint64_t perFrame = stepsPerFrame(scene_);
  const double endTime = solver_->time() + double(total - loop.done) * solver_->params().timeStep;
  RunResult result;
  Stopwatch wall;

  auto emit = [&](const FrameRecord& r) {
    for (Index k = 0; k < K; ++k)
      loop.maxVolumeError[k] = std::max(loop.maxVolumeError[k], std::abs(r.volumeRelError[k]));
    const std::optional<std::string> warning =
        loop.energy->observe(r.frame, r.time, r.kineticEnergy + r.potentialEnergy);
    if (warning && !energyInput_) {
      loop.warnings.push_back(*warning);
      if (progress) progress->warn(*warning);
    }
    if (output) output->writeFrame(*solver_, r);
    if (onFrame) onFrame(r);
    ++loop.frames;
  };
  if (!resumed) {
    const FrameRecord first = record(0, {}, {}, 0, 0, 1);
    const SolverParams& params = solver_->params();
    loop.energy.emplace(
        first.kineticEnergy + first.potentialEnergy,
        EnergyWatch::referenceFloor(diagnose(*solver_).mass, norm(params.gravity), params.supportRadius()));
    emit(first);
  }
  try {
    while (loop.done < total) {
      solver_->step();
      ++loop.done;
      const StageTimes& t = solver_->lastStepTimes();
      loop.frameSum += t;
      loop.runSum += t;
      ++loop.frameSteps;
      const TransportReport& tr = solver_->lastTransport();
      for (Index k = 0; k < K; ++k) loop.minAlpha[k] = std::min(loop.minAlpha[k], double(tr.minPredicted[k]));
      loop.corrected += tr.correctedParticles;
      loop.clamped += tr.negativeParticles;
      loop.parts += solver_->lastPressure().substeps;
      const bool last = loop.done == total;
      if (loop.done % perFrame == 0 || last) {
        StageTimes mean = loop.frameSum;
        const double inv = 1.0 / double(loop.frameSteps);
        mean *= inv;
        emit(record(loop.frames, mean, loop.minAlpha, loop.corrected * inv, loop.clamped * inv, loop.parts * inv));
        loop.corrected = loop.clamped = loop.parts = 0;
        loop.frameSum = {};
        loop.frameSteps = 0;
        std::fill(loop.minAlpha.begin(), loop.minAlpha.end(), std::numeric_limits<double>::max());
      }
      if (progress) progress->update(solver_->time(), endTime, loop.done, total, loop.wallBefore + wall.seconds());
      if (!last && control.stop && control.stop()) {
        if (output) writeCheckpoint(*output, wall.seconds());
        result.interrupted = true;
        break;
      }
      if (!last && output && control.checkpointSteps > 0 && loop.done % control.checkpointSteps == 0)
        writeCheckpoint(*output, wall.seconds());
    }
    result.completed = !result.interrupted;
  } catch (const BlowUpError& e) {
    result.failure = e.what();
  }
  if (progress) progress->finish();
  const EnergyWatch& energy = *loop.energy;
  result.energy = {.initial = energy.initial(),
                   .final = energy.last(),
                   .reference = energy.reference(),
                   .largestGrowth = energy.largestGrowth(),
                   .checked = !energyInput_};
  result.steps = solver_->stepCount();
  result.frames = loop.frames;
  result.maxVolumeError = loop.maxVolumeError;
  result.warnings = loop.warnings;
  result.wallSeconds = loop.wallBefore + wall.seconds();
  if (loop.done > 0) {
    result.meanMs = loop.runSum;
    result.meanMs *= 1.0 / double(loop.done);
  }
  if (output) output->writeSummary(summary(result));
  return result;
}

CheckpointHeader Simulation::checkpointHeader() const {
  CheckpointHeader h;
  h.phases = std::uint32_t(solver_->phases().count());
  h.sceneHash = sceneHash(scene_);
  h.step = solver_->stepCount();
  h.time = solver_->time();
  return h;
}

void Simulation::saveState(ByteWriter& out, double wallSeconds) const {
  if (!loop_) throw std::logic_error("Simulation::saveState: the run has not started");
  const RunLoop& l = *loop_;
  for (std::uint64_t v : {l.total, l.done, l.frames, l.frameSteps}) out.put(v);
  out.put(l.frameSum);
  out.put(l.runSum);
  out.putVector(l.minAlpha);
  out.put(l.corrected);
  out.put(l.clamped);
  out.put(l.parts);
  out.putVector(l.maxVolumeError);
  out.put<std::uint64_t>(l.warnings.size());
  for (const std::string& w : l.warnings) out.putString(w);
  l.energy->save(out);
  out.put(l.wallBefore + wallSeconds);
  out.putVector(volume0_);
  solver_->saveState(out);
}

void Simulation::writeCheckpoint(RunOutput& output, double wallSeconds) {
  ByteWriter out;
  // Once, the size it will take (the fields and the sort's cells, and a margin for the rest):
  // a buffer grown by doubling would hold up to twice the state at its peak.
  const MixtureSolver::MemoryUse m = solver_->memoryUse();
  out.reserve(m.fields + m.sort + (std::size_t(1) << 16));
  saveState(out, wallSeconds);
  output.saveState(out);
  output.writeCheckpoint(checkpointHeader(), out.bytes());
}

void Simulation::restore(ByteReader& in) {
  const Index K = solver_->phases().count();
  RunLoop l;
  l.total = in.get<std::uint64_t>();
  l.done = in.get<std::uint64_t>();
  l.frames = in.get<std::uint64_t>();
  l.frameSteps = in.get<std::uint64_t>();
  l.frameSum = in.get<StageTimes>();
  l.runSum = in.get<StageTimes>();
  l.minAlpha.resize(K);
  in.getInto(std::span<double>(l.minAlpha), "minimum fractions");
  l.corrected = in.get<double>();
  l.clamped = in.get<double>();
  l.parts = in.get<double>();
  l.maxVolumeError.resize(K);
  in.getInto(std::span<double>(l.maxVolumeError), "volume errors");
  l.warnings.resize(in.getLength(8));
  for (std::string& w : l.warnings) w = in.getString();
  l.energy.emplace(EnergyWatch::load(in));
  l.wallBefore = in.get<double>();
  in.getInto(std::span<double>(volume0_), "initial volumes");
  if (l.done > l.total || l.frames == 0) throw StreamError("the run's counters do not fit");
  solver_->loadState(in);
  loop_ = std::move(l);
}

schema::Json Simulation::summary(const RunResult& result) const {
  using schema::Json;
  const MixtureSolver& s = *solver_;
  Json errors = Json::object();
  for (Index k = 0; k < s.phases().count(); ++k) errors[s.phases()[k].name] = result.maxVolumeError[k];
  Json j = Json::object();
  j["scene"] = scene_.name;
  j["source"] = source_;
  j["status"] = result.completed ? "completed" : result.interrupted ? "interrupted" : "blew up";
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
