#pragma once
// Files that appear whole or not at all: written beside their destination (PATH.part), then
// renamed over it. A write that fails (a full disk, a folder that is not there) removes the
// part file and throws WriteError with the path and the system's reason: nothing partial is
// ever left under the destination's name.

#include <span>
#include <string>
#include <string_view>

namespace mixsph {

// Durable: the file's data and its folder's entry reach the disk (fsync) before this returns,
// so the file survives a crash of the machine (checkpoints). Frames need not pay for it.
enum class Durability { Normal, Durable };

void writeFileAtomically(const std::string& path, std::string_view bytes, Durability durability = Durability::Normal);
void writeFileAtomically(const std::string& path, std::span<const std::string_view> pieces,
                         Durability durability = Durability::Normal);

}  // namespace mixsph
