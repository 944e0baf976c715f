#pragma once
// One writer per output folder: a run holds an advisory lock (flock) on OUT/.mixsph.lock while
// it writes, with who holds it (process, host, start, command) in the file. The system drops the
// lock when the process ends, however it ends, so a killed run never leaves the folder locked.

#include <string>

namespace mixsph {

class RunLock {
 public:
  // Creates `dir` if needed and locks it. A folder another run holds throws InputError naming
  // the holder, unless `force` (then this run writes beside it, unlocked). Throws WriteError for
  // a folder that cannot be created.
  RunLock(const std::string& dir, bool force);
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  ~RunLock();
  bool held() const { return held_; }

 private:
  int fd_ = -1;
  bool held_ = false;
};

}  // namespace mixsph
