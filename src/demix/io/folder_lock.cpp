#include "demix/io/folder_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "demix/core/error.hpp"

namespace demix {

FolderLock::FolderLock(const std::string& dir, const std::string& who) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0)
    throw RunError(fmt::format("cannot open the folder {}: {}", dir, std::strerror(errno)));
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
    fd_ = fd;
    return;
  }
  const int err = errno;
  ::close(fd);
  if (err == EWOULDBLOCK)
    throw RunError(
        fmt::format("{}: another demix process is working in this folder ({})", dir, who),
        kExitBadInput);
  // No flock here (EBADF, ENOLCK, EOPNOTSUPP on some network file systems):
  // the folder is written unclaimed.
}

FolderLock& FolderLock::operator=(FolderLock&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace demix
