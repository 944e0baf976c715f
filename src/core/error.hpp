#pragma once
// The errors a user can cause, each carrying what the command line needs to report it.

#include <stdexcept>
#include <string>

namespace mixsph {

// Bad input: a scene that cannot be simulated. `where` names the file and, for scene
// values, the JSON path (e.g. "scenes/x.json: /model/drag/coefficient"). Exit status 2.
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

// A simulation that diverged (non-finite state or a speed beyond the CFL limit). Exit status 3.
class BlowUpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An output that could not be written (a folder that cannot be created, a full disk, a file
// in a folder's place): the path and the system's reason. Exit status 4.
class WriteError : public std::runtime_error {
 public:
  WriteError(const std::string& path, const std::string& reason)
      : std::runtime_error("cannot write " + path + ": " + reason), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace mixsph
