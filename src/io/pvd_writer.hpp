#pragma once
// A time series for ParaView: the VTK Collection file (.pvd) that lists every frame written
// so far with its simulated time and file. It is rewritten whole, atomically, after each
// frame, so a run stopped midway (or still running) opens and plays the frames it wrote.

#include <string>
#include <vector>

namespace mixsph {

class PvdWriter {
 public:
  struct Entry {
    double time = 0;   // simulated time, s
    std::string file;  // relative to the folder of the .pvd, e.g. "frames/frame_00003.vtu"
  };

  // Writes an empty collection to `path` (e.g. OUT/frames.pvd), replacing one left by an
  // earlier run. Throws WriteError naming the path on failure.
  explicit PvdWriter(std::string path);
  // A collection that goes on from `entries` (a resumed run), written at once.
  PvdWriter(std::string path, std::vector<Entry> entries);

  // Adds a frame and rewrites the collection. `file` is relative to the .pvd's folder, with
  // '/' separators, and is written after the frame itself, so that every listed file exists.
  void add(double time, const std::string& file);

  const std::string& path() const { return path_; }
  const std::vector<Entry>& entries() const { return entries_; }

  // The text of a collection of `entries`; times are written so that they read back exactly.
  static std::string encode(const std::vector<Entry>& entries);

 private:
  std::string path_;
  std::vector<Entry> entries_;
};

}  // namespace mixsph
