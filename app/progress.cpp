#include "app/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace mixsph {

namespace {

void printWarning(const std::string& message) {
  std::fprintf(stderr, "mixsph: warning: %s\n", message.c_str());
  std::fflush(stderr);
}

std::string line(double t, double end, std::uint64_t step, std::uint64_t total, double wall) {
  const double rate = wall > 0 ? double(step) / wall : 0.0;
  const double eta = rate > 0 ? double(total - step) / rate : 0.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "t = %.4f / %.4f s  step %llu / %llu  %.0f steps/s  ETA %.0f s", t, end,
                static_cast<unsigned long long>(step), static_cast<unsigned long long>(total), rate, eta);
  return buf;
}

class TerminalProgress final : public ProgressSink {
 public:
  void update(double t, double end, std::uint64_t step, std::uint64_t total, double wall) override {
    if (wall - last_ < 0.2 && step != total) return;
    last_ = wall;
    std::fprintf(stderr, "\r%-100s", line(t, end, step, total, wall).c_str());
    std::fflush(stderr);
    shown_ = true;
  }
  void finish() override {
    if (shown_) std::fprintf(stderr, "\n");
  }
  // Over the progress line, which the next update draws again below it.
  void warn(const std::string& message) override {
    if (shown_) std::fprintf(stderr, "\r%-100s\r", "");
    printWarning(message);
    shown_ = false;
    last_ = -1;
  }

 private:
  double last_ = -1;
  bool shown_ = false;
};

class PlainProgress final : public ProgressSink {
 public:
  void update(double t, double end, std::uint64_t step, std::uint64_t total, double wall) override {
    if (wall - last_ < 5.0 && step != total) return;
    last_ = wall;
    std::fprintf(stderr, "%s\n", line(t, end, step, total, wall).c_str());
  }
  void finish() override {}
  void warn(const std::string& message) override { printWarning(message); }

 private:
  double last_ = 0;
};

class NoProgress final : public ProgressSink {
 public:
  void update(double, double, std::uint64_t, std::uint64_t, double) override {}
  void finish() override {}
  void warn(const std::string& message) override { printWarning(message); }  // quiet is no progress, not silence
};

}  // namespace

std::unique_ptr<ProgressSink> makeProgress(bool quiet) {
  if (quiet) return std::make_unique<NoProgress>();
  if (isatty(STDERR_FILENO)) return std::make_unique<TerminalProgress>();
  return std::make_unique<PlainProgress>();
}

}  // namespace mixsph
