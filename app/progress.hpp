#pragma once
// Progress while a run goes: one line refreshed in place on a terminal, plain lines
// (at most one every few seconds) when the output goes to a file or a pipe, or none (quiet);
// warnings go to stderr in every case.

#include <memory>

#include "io/simulation.hpp"

namespace mixsph {

std::unique_ptr<ProgressSink> makeProgress(bool quiet);

}  // namespace mixsph
