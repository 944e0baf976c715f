// Loads a scene, steps it and reads the particle fields: how a program of one's own drives the
// solver through the installed library (examples/CMakeLists.txt). For each phase it prints the
// volume sum_i alpha_k,i V0, the volume-weighted centre and the mean phase velocity; with --ply
// it writes the last state as the program's own frames are written.
//
//   step_scene SCENE.json [STEPS] [--set key=value]... [--threads N] [--ply FILE]

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/ply_writer.hpp"
#include "io/simulation.hpp"
#include "scene/scene_loader.hpp"

namespace {

constexpr const char* kUsage = "usage: step_scene SCENE.json [STEPS] [--set key=value]... [--threads N] [--ply FILE]";

struct Options {
  std::string scene, ply;
  unsigned long steps = 100;
  std::vector<std::string> overrides;
  int threads = 0;  // 0: OpenMP's default
};

Options parse(int argc, char** argv) {
  Options o;
  bool haveSteps = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const bool hasValue = a + 1 < argc;
    if (arg == "--set" && hasValue) {
      o.overrides.push_back(argv[++a]);
    } else if (arg == "--threads" && hasValue) {
      o.threads = std::atoi(argv[++a]);
    } else if (arg == "--ply" && hasValue) {
      o.ply = argv[++a];
    } else if (o.scene.empty() && arg[0] != '-') {
      o.scene = arg;
    } else if (!haveSteps && arg[0] != '-') {
      o.steps = std::stoul(arg);
      haveSteps = true;
    } else {
      throw mixsph::InputError("", kUsage);
    }
  }
  if (o.scene.empty()) throw mixsph::InputError("", kUsage);
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mixsph;
  try {
    const Options options = parse(argc, argv);
    // The scene as `mixsph run` reads it: the file, then each --set in turn; the constructor
    // samples the fluid and walls and settles it as the program does.
    Simulation simulation(loadScene(options.scene, options.overrides), options.scene, {.threads = options.threads});
    MixtureSolver& solver = simulation.solver();
    for (unsigned long s = 0; s < options.steps; ++s) solver.step();

    // The fields live in the solver's store as columns, in the order of the last spatial sort;
    // the id field gives each particle's stable number.
    const FieldStore& store = solver.store();
    const FluidFields& f = solver.fields();
    const auto x = store.get(f.x);
    const auto alpha = store.get(f.alpha);
    const auto uk = store.get(f.uk);
    const Index n = solver.particleCount();
    const Index K = solver.phases().count();
    const double V0 = solver.params().restVolume();

    std::printf("particles %u\nstep %llu\ntime %.9g\n", unsigned(n), (unsigned long long)solver.stepCount(),
                solver.time());
    for (Index k = 0; k < K; ++k) {
      double volume = 0;
      Vec3d centre{}, velocity{};
      for (Index i = 0; i < n; ++i) {
        const double a = alpha[std::size_t(i) * K + k];
        const Vec3 u = uk[std::size_t(i) * K + k];
        volume += a * V0;
        centre += a * V0 * Vec3d{x.x[i], x.y[i], x.z[i]};
        velocity += a * V0 * Vec3d{u.x, u.y, u.z};
      }
      if (volume > 0) {
        centre /= volume;
        velocity /= volume;
      }
      std::printf("phase %u %s volume %.12e centre %.6f %.6f %.6f velocity %.6f %.6f %.6f\n", unsigned(k),
                  solver.phases()[k].name.c_str(), volume, centre.x, centre.y, centre.z, velocity.x, velocity.y,
                  velocity.z);
    }
    if (!options.ply.empty()) writePly(solver, options.ply);
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "step_scene: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "step_scene: %s\n", e.what());
    return 1;
  }
}
