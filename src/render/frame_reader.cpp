#include "render/frame_reader.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "scene/scene_builder.hpp"
#include "scene/scene_loader.hpp"
#include "scene/schema.hpp"

namespace fs = std::filesystem;

namespace mixsph {

static_assert(std::endian::native == std::endian::little, "the PLY reader assumes a little-endian machine");

namespace {

// What an error says without the place it names first (the one-wall scene's walls[0]).
std::string reasonOf(const std::exception& e) {
  const std::string what = e.what();
  const auto* input = dynamic_cast<const InputError*>(&e);
  if (input && !input->where().empty() && what.rfind(input->where() + ": ", 0) == 0)
    return what.substr(input->where().size() + 2);
  return what;
}

// The layer of boundary particles of a shaped wall nearest its fluid, where the scene places
// the shape: sampled as the solver samples it (scene_builder.hpp), alone in a scene of nothing
// else, so that one wall failing leaves the others, and without its motion.
std::vector<Vec3T<float>> shellOf(const Scene& scene, const WallSpec& wall) {
  Scene alone;
  alone.solver = scene.solver;
  alone.domain = scene.domain;
  alone.walls = {wall};
  alone.walls[0].layers = 1;
  alone.walls[0].motion = MotionSpec{};
  const SampledScene sampled = sampleScene(alone, "");
  return {sampled.walls.x.begin(), sampled.walls.x.end()};
}

}  // namespace

RenderScene renderSceneOf(const Scene& scene, const std::string& where) {
  RenderScene r;
  r.particleRadius = 0.5 * scene.solver.spacing;
  for (const Phase& p : scene.phases) {
    r.phaseNames.push_back(p.name);
    r.phaseColors.push_back(p.color);
  }
  r.domain = scene.domain;
  for (std::size_t w = 0; w < scene.walls.size(); ++w) {
    const WallSpec& wall = scene.walls[w];
    const RigidMotion motion = wallMotion(wall.motion);
    if (wall.isBox()) {
      r.boxWalls.push_back({Box{wall.min, wall.max}, motion});
      continue;
    }
    // A preview is worth more than a wall: one that cannot be built is left out, not fatal.
    try {
      r.shapedWalls.push_back({shellOf(scene, wall), motion});
    } catch (const std::exception& e) {
      r.warnings.push_back(where + ": " + schema::elementPath("walls", w) + " (" + wall.type +
                           "): not drawn: " + reasonOf(e));
    }
  }
  r.frameRate = scene.time.frameRate;
  return r;
}

RenderScene loadRenderScene(const std::string& runDir) {
  const fs::path file = fs::path(runDir) / "scene.json";
  if (!fs::is_regular_file(file))
    throw InputError(file.string(), "not found (expected the output folder of `mixsph run`)");
  RenderScene scene = renderSceneOf(loadScene(file.string()), file.string());
  for (const std::string& line : scene.warnings) std::fprintf(stderr, "mixsph: warning: %s\n", line.c_str());
  return scene;
}

std::vector<FrameFile> listFrames(const std::string& runDir) {
  if (!fs::is_directory(runDir)) throw InputError(runDir, "no such folder");
  const fs::path dir = fs::path(runDir) / "frames";
  std::vector<FrameFile> frames;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const std::string prefix = "frame_", suffix = ".ply";
    if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 18) continue;
    frames.push_back({std::stoull(digits), entry.path().string()});
  }
  if (frames.empty())
    throw InputError(dir.string(), "no frame_NNNNN.ply files (expected the output folder of `mixsph run`)");
  std::sort(frames.begin(), frames.end(), [](const FrameFile& a, const FrameFile& b) { return a.number < b.number; });
  return frames;
}

namespace {

// Byte size of a PLY scalar type; 0 for a name PLY does not define.
std::size_t typeSize(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

// Where a property sits in a vertex record, and whether it is a double (else a float).
struct Field {
  std::size_t offset = 0;
  bool isDouble = false;
};

float readReal(const char* record, const Field& f) {
  if (f.isDouble) {
    double v;
    std::memcpy(&v, record + f.offset, 8);
    return float(v);
  }
  float v;
  std::memcpy(&v, record + f.offset, 4);
  return v;
}

}  // namespace

FrameData decodePlyFrame(std::string_view bytes, const std::string& where) {
  const std::string_view endHeader = "end_header\n";
  const std::size_t headerEnd = bytes.find(endHeader);
  if (bytes.substr(0, 4) != "ply\n" || headerEnd == std::string_view::npos)
    throw InputError(where, "not a PLY file (no 'ply' ... 'end_header' header)");
  std::istringstream header{std::string(bytes.substr(0, headerEnd))};

  std::string line;
  bool vertexElement = false, sawFormat = false;
  std::uint64_t count = 0;
  std::size_t stride = 0;
  std::vector<std::pair<std::string, Field>> properties;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      std::string format;
      words >> format;
      if (format != "binary_little_endian")
        throw InputError(where, "PLY format '" + format + "' (expected binary_little_endian)");
      sawFormat = true;
    } else if (keyword == "element") {
      std::string name;
      words >> name >> count;
      // The vertex element must come first: skipping an element of lists before it would
      // need its whole body parsed.
      if (name != "vertex" || vertexElement) {
        if (!vertexElement) throw InputError(where, "PLY element '" + name + "' before the vertices");
        break;
      }
      vertexElement = true;
    } else if (keyword == "property" && vertexElement) {
      std::string type, name;
      words >> type >> name;
      const std::size_t size = typeSize(type);
      if (size == 0) throw InputError(where, "PLY vertex property '" + name + "' has unsupported type '" + type + "'");
      const bool real = type == "float" || type == "float32" || type == "double" || type == "float64";
      properties.push_back({real ? name : std::string(), Field{stride, size == 8}});
      stride += size;
    }
  }
  if (!sawFormat || !vertexElement) throw InputError(where, "PLY header without format or vertex element");

  auto field = [&](const std::string& name) -> const Field* {
    for (const auto& [n, f] : properties)
      if (n == name) return &f;
    return nullptr;
  };
  const Field *fx = field("x"), *fy = field("y"), *fz = field("z");
  if (!fx || !fy || !fz) throw InputError(where, "PLY vertices without float x, y, z");
  std::vector<Field> alpha;
  while (const Field* f = field("alpha_" + std::to_string(alpha.size()))) alpha.push_back(*f);
  if (alpha.empty()) throw InputError(where, "PLY vertices without phase fractions alpha_0, alpha_1, ...");

  const std::size_t body = headerEnd + endHeader.size();
  if (stride == 0 || (bytes.size() - body) / stride < count)
    throw InputError(where, "truncated: the header announces " + std::to_string(count) + " vertices of " +
                                std::to_string(stride) + " bytes, the file holds " +
                                std::to_string(bytes.size() - body) + " bytes after it");

  FrameData frame;
  frame.phases = Index(alpha.size());
  frame.x.resize(count);
  frame.alpha.resize(count * alpha.size());
  for (std::uint64_t i = 0; i < count; ++i) {
    const char* record = bytes.data() + body + i * stride;
    frame.x[i] = {readReal(record, *fx), readReal(record, *fy), readReal(record, *fz)};
    for (std::size_t k = 0; k < alpha.size(); ++k) frame.alpha[i * alpha.size() + k] = readReal(record, alpha[k]);
  }
  return frame;
}

FrameData readPlyFrame(const std::string& path) {
  // One read into a buffer of the file's size: a frame of 100K particles is several MB, and
  // growing a stream buffer to that copies it many times.
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(path, "cannot open");
  std::string bytes(std::size_t(in.tellg()), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), std::streamsize(bytes.size()))) throw InputError(path, "cannot read");
  return decodePlyFrame(bytes, path);
}

}  // namespace mixsph
