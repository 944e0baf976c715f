// libFuzzer target of the scene loader (docs/fuzzing.md). An input is a scene file's text,
// optionally followed by a NUL byte and --set assignments, one a line:
//
//   { "name": ... }\0phases[0].density=800\ntime.end=-1
//
// The scene text is written to a file and loaded with loadScene(file, assignments), as
// `mixsph run SCENE --set ...` loads it. It must load or throw an InputError; any other
// exception escapes and libFuzzer reports it (as it does crashes, sanitizer reports and, with
// -timeout, hangs). A scene that loads must read back from its resolved scene unchanged.
//
// Build (Clang): cmake -S . -B build-libfuzzer -DCMAKE_CXX_COMPILER=clang++ -DMIXSPH_FUZZ=ON
//                      -DMIXSPH_SANITIZE=ON -DMIXSPH_BUILD_TESTS=OFF -DMIXSPH_BUILD_BENCH=OFF
//                cmake --build build-libfuzzer --target scene_fuzzer
// Run:           build-libfuzzer/scene_fuzzer -max_len=65536 -timeout=2 fuzz-corpus/ scenes/

#include <unistd.h>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "scene/scene_loader.hpp"

namespace {

const std::string& sceneFile() {
  static const std::string file =
      (std::filesystem::temp_directory_path() / ("mixsph-scene-fuzzer-" + std::to_string(::getpid()) + ".json"))
          .string();
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string text = input.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string::npos) {
    std::size_t start = nul + 1;
    while (start <= input.size()) {
      const std::size_t end = std::min(input.find('\n', start), input.size());
      if (end > start) overrides.push_back(input.substr(start, end - start));
      start = end + 1;
    }
  }
  // A new file each time: ext4 writes a file truncated and rewritten back to disk as it closes.
  std::remove(sceneFile().c_str());
  std::ofstream(sceneFile(), std::ios::binary) << text;
  mixsph::Scene scene;
  try {
    scene = mixsph::loadScene(sceneFile(), overrides);
  } catch (const mixsph::InputError&) {
    return 0;  // a scene that cannot be simulated, reported as such: the expected outcome
  }
  // The round trip: the resolved scene, as the text a run writes, reads back to itself (an
  // InputError here escapes: the resolved scene of a loaded scene must load).
  const mixsph::schema::Json resolved = mixsph::resolvedScene(scene);
  const mixsph::Scene again = mixsph::readScene(mixsph::schema::Json::parse(resolved.dump(2)), "resolved");
  if (mixsph::resolvedScene(again) != resolved) std::abort();
  (void)mixsph::derivedValues(scene);
  return 0;
}
