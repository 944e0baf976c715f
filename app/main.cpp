// mixsph: the command line of the simulator.

#include <malloc.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <vector>

#include "app/commands.hpp"
#include "core/build_info.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  using namespace mixsph;
  // Buffers of a megabyte and more (fields, neighbour lists) are mapped on their own and
  // returned to the system when freed. glibc would otherwise raise this threshold to the size
  // of the largest block freed, and a list that grows would leave its old block in the heap.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  // A file past the size limit (ulimit -f) fails its write (EFBIG), reported like a full disk,
  // instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"mixsph: multiphase fluids with the dynamic non-equilibrium mixture model (Jiang & Lan 2021)"};
  app.set_version_flag("--version",
                       std::string(build::version()) + " (" + build::commit() + ", " + build::precision() + ")");
  app.require_subcommand(1);

  // One line per subcommand.
  const std::vector<Command> commands{
      addRunCommand(app),
      addBenchCommand(app),
      addCheckCommand(app),
      addSceneReferenceCommand(app),
      addRenderCommand(app),
      addSurfaceCommand(app),
      addPlotCommand(app),
      addExperimentCommand(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    for (const Command& c : commands)
      if (c.cli->parsed()) return c.run();
  } catch (const InputError& e) {
    std::fprintf(stderr, "mixsph: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const BlowUpError& e) {
    std::fprintf(stderr, "mixsph: error: %s\n", e.what());
    return kExitBlowUp;
  } catch (const WriteError& e) {
    std::fprintf(stderr, "mixsph: error: %s\n", e.what());
    return kExitWriteFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mixsph: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
