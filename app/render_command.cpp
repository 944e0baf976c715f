// `render`: the frames of a run folder as PNG images, and optionally a video of them.

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "core/timer.hpp"
#include "render/render_run.hpp"

namespace fs = std::filesystem;

namespace mixsph {

namespace {

struct RenderArgs {
  std::string dir;
  std::string camera, size = "960x540";
  std::uint64_t every = 1;
  std::string video;
  int threads = 0;
  std::vector<std::string> surfaces;
  bool surfaceOption = false;  // --surface given (without names: every phase)
};

// The full path of `program` in a folder of PATH; empty when it is in none.
std::string findOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream folders(path ? path : "");
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    const fs::path candidate = fs::path(folder.empty() ? "." : folder) / program;
    if (fs::is_regular_file(candidate) && access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return {};
}

// `text` as one word of a POSIX shell command line.
std::string shellQuoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// Streams the images, in order, to ffmpeg. A pipe rather than ffmpeg's file pattern: with
// --every the numbers have gaps, and the folder may hold images of an earlier render.
void assembleVideo(const std::string& ffmpeg, const std::vector<std::string>& images, double frameRate,
                   const std::string& file) {
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", frameRate);
  // Even sides, as yuv420p (the pixel format every player reads) needs.
  const std::string command = shellQuoted(ffmpeg) + " -y -loglevel error -f image2pipe -framerate " + rate +
                              " -c:v png -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -pix_fmt yuv420p " +
                              shellQuoted(file);
  FILE* pipe = popen(command.c_str(), "w");
  if (!pipe) throw std::runtime_error("cannot start " + ffmpeg);
  // An ffmpeg that stops early must give an error below, not kill this process.
  const auto previous = std::signal(SIGPIPE, SIG_IGN);
  bool written = true;
  for (const std::string& image : images) {
    std::ifstream in(image, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string png = bytes.str();
    if (std::fwrite(png.data(), 1, png.size(), pipe) != png.size()) {
      written = false;
      break;
    }
  }
  const int status = pclose(pipe);
  std::signal(SIGPIPE, previous);
  if (!written || status != 0)
    throw std::runtime_error("ffmpeg could not make " + file + " (command: " + command + ")");
}

int renderCommand(const RenderArgs& args) {
  // Every option is checked before anything is written.
  RenderSettings settings;
  parseImageSize(args.size, settings, "--size");
  if (!args.camera.empty()) settings.camera = parseCamera(args.camera, "--camera");
  settings.policy = ExecutionPolicy{args.threads};
  const std::vector<FrameFile> all = listFrames(args.dir);
  std::vector<FrameFile> frames;
  for (std::size_t f = 0; f < all.size(); f += args.every) frames.push_back(all[f]);
  SurfaceChoice surfaces{args.surfaceOption, {}};
  for (const std::string& name : args.surfaces)  // `--surface` alone gives one empty name
    if (!name.empty()) surfaces.phases.push_back(name);
  const RunRenderer renderer(args.dir, settings, surfaces, frames);

  std::vector<std::string> images;
  const Stopwatch watch;
  for (const FrameFile& frame : frames) images.push_back(renderer.renderToPng(frame));
  std::fprintf(stderr, "mixsph: %zu frames rendered to %s in %.2f s (%.1f ms per frame, %dx%d)\n", images.size(),
               (fs::path(args.dir) / "images").c_str(), watch.seconds(), watch.milliseconds() / images.size(),
               settings.width, settings.height);

  if (args.video.empty()) return 0;
  const std::string ffmpeg = findOnPath("ffmpeg");
  if (ffmpeg.empty()) {
    std::fprintf(stderr,
                 "mixsph: error: --video needs ffmpeg, which is not on PATH. Install it (Debian/Ubuntu: "
                 "apt-get install ffmpeg) and run this again; the images are in %s\n",
                 (fs::path(args.dir) / "images").c_str());
    return 1;
  }
  assembleVideo(ffmpeg, images, renderer.scene().frameRate / double(args.every), args.video);
  std::fprintf(stderr, "mixsph: video written to %s\n", args.video.c_str());
  return 0;
}

}  // namespace

Command addRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render", "Render the frames of a run folder to DIR/images/frame_NNNNN.png");
  cmd->add_option("dir", args->dir, "Output folder of `mixsph run` (scene.json, frames/)")->required();
  cmd->add_option("--camera", args->camera,
                  "Camera as ex,ey,ez,tx,ty,tz,ux,uy,uz,fov: eye, target, up, vertical field of view in degrees "
                  "(default: a view of the whole domain from the front, slightly above)");
  cmd->add_option("--size", args->size, "Image size WIDTHxHEIGHT in pixels")->capture_default_str();
  cmd->add_option("--every", args->every, "Render every N-th frame")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--video", args->video, "Also assemble the images into this video (e.g. run.mp4) with ffmpeg");
  cmd->add_option("--threads", args->threads, "Threads (default: all cores)")->check(CLI::NonNegativeNumber);
  auto* surface = cmd->add_option("--surface", args->surfaces,
                                  "Draw these phases (comma-separated; none named: every phase) as their surfaces from "
                                  "DIR/surfaces (`mixsph surface`), the particles as the other phases")
                      ->delimiter(',')
                      ->expected(0, -1);
  return {cmd, [args, surface] {
            args->surfaceOption = surface->count() > 0;
            return renderCommand(*args);
          }};
}

}  // namespace mixsph
