// An exclusive claim on an output folder: one demix process at a time
// writes a run's or a study's folder. A second one (another run with
// --overwrite, a resume while the run still goes, two studies in one
// folder, the ranks of a killed mpirun that are still running) is refused
// instead of interleaving its files with the first one's.
//
// flock(2) on the folder itself: nothing is written into it, and the claim
// ends with the process however it ends, a SIGKILL included. On a file
// system that has no flock for folders the claim is not taken and the
// folder is written unclaimed, as before.
#pragma once

#include <string>

namespace demix {

class FolderLock {
 public:
  FolderLock() = default;
  /// Claims the existing folder `dir`. Throws RunError with exit code 2
  /// ("DIR: another demix process is working in this folder (who)") when
  /// another process holds it; `who` says what that may be.
  FolderLock(const std::string& dir, const std::string& who);
  ~FolderLock();
  FolderLock(FolderLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  FolderLock& operator=(FolderLock&& o) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  /// Whether the claim is held (false if the file system has no flock).
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace demix
