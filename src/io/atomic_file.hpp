#pragma once
// Files that appear whole or not at all: written beside their destination, then renamed.

#include <string>
#include <string_view>

namespace mixsph {

// Writes `bytes` to `path` atomically; throws std::runtime_error naming the path on failure.
void writeFileAtomically(const std::string& path, std::string_view bytes);

}  // namespace mixsph
