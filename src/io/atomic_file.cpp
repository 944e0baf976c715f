#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"

namespace mixsph {

namespace {

void syncFolder(const std::string& path) {
  const std::string folder = std::filesystem::path(path).parent_path().string();
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;  // the file itself is on disk; its entry follows with the folder's next sync
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void writeFileAtomically(const std::string& path, std::span<const std::string_view> pieces, Durability durability) {
  const std::string tmp = path + ".part";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw WriteError(path, std::strerror(errno));
  int error = 0;
  for (std::string_view bytes : pieces) {
    for (std::size_t done = 0; done < bytes.size() && error == 0;) {
      const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) error = n < 0 ? errno : ENOSPC;
      else done += std::size_t(n);
    }
  }
  if (error == 0 && durability == Durability::Durable && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && std::rename(tmp.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(tmp.c_str());
    throw WriteError(path, std::strerror(error));
  }
  if (durability == Durability::Durable) syncFolder(path);
}

void writeFileAtomically(const std::string& path, std::string_view bytes, Durability durability) {
  writeFileAtomically(path, std::span<const std::string_view>(&bytes, 1), durability);
}

}  // namespace mixsph
