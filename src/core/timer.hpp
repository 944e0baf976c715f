#pragma once
// Wall-clock timing of the solver's stages.

#include <chrono>

namespace mixsph {

class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  void restart() { start_ = Clock::now(); }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  double milliseconds() const { return seconds() * 1e3; }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

// Adds the lifetime of the scope to `ms`.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& ms) : ms_(ms) {}
  ~ScopedTimer() { ms_ += watch_.milliseconds(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& ms_;
  Stopwatch watch_;
};

}  // namespace mixsph
