#include "demix/io/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "demix/core/error.hpp"

namespace demix {

namespace {

[[noreturn]] void io_fail(const std::string& what, const std::string& path) {
  throw RunError(fmt::format("cannot {} {}: {}", what, path, std::strerror(errno)));
}

void write_all(int fd, std::string_view data, const std::string& path) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      io_fail("write", path);
    }
    data.remove_prefix(std::size_t(n));
  }
}

/// fsync of the folder holding path, so that a rename survives a crash.
void sync_parent(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

void write_file_atomically(const std::string& path, std::string_view content) {
  write_file_atomically(path, [&](const PieceSink& put) { put(content); });
}

void write_file_atomically(const std::string& path,
                           const std::function<void(const PieceSink&)>& produce) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) io_fail("create", tmp);
  try {
    produce([&](std::string_view piece) { write_all(fd, piece, tmp); });
    if (::fsync(fd) != 0 && errno != EINVAL) io_fail("flush", tmp);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    io_fail("close", tmp);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    io_fail("rename to", path);
  }
  sync_parent(path);
}

void StreamingFile::open(const std::string& path, bool truncate, long long keep_bytes) {
  path_ = path;
  const std::string part = path + ".part";
  fd_ = ::open(part.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (truncate ? O_TRUNC : 0), 0644);
  if (fd_ < 0) io_fail("create", part);
  size_ = 0;
  if (!truncate) {
    if (::ftruncate(fd_, keep_bytes) != 0) io_fail("truncate", part);
    if (::lseek(fd_, keep_bytes, SEEK_SET) < 0) io_fail("seek in", part);
    size_ = keep_bytes;
  }
}

void StreamingFile::write(std::string_view text) {
  buffer_.append(text);
  size_ += static_cast<long long>(text.size());
  if (buffer_.size() > (1u << 16)) flush();
}

void StreamingFile::flush() {
  if (fd_ < 0 || buffer_.empty()) return;
  write_all(fd_, buffer_, path_ + ".part");
  buffer_.clear();
}

void StreamingFile::sync() {
  flush();
  if (fd_ >= 0 && ::fsync(fd_) != 0 && errno != EINVAL) io_fail("flush", path_ + ".part");
}

void StreamingFile::commit() {
  sync();
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) io_fail("close", path_ + ".part");
  const std::string part = path_ + ".part";
  if (::rename(part.c_str(), path_.c_str()) != 0) io_fail("rename to", path_);
  sync_parent(path_);
}

StreamingFile::~StreamingFile() {
  if (fd_ >= 0) {
    try {
      flush();
    } catch (...) {
    }
    ::close(fd_);
  }
}

}  // namespace demix
