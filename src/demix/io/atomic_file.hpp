// Files that are either complete or absent: written under a temporary name,
// flushed to disk (fsync) and renamed over the final name. A failure (disk
// full, folder not writable) throws RunError naming the file; a truncated
// file is never left under the final name.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace demix {

/// Writes `content` to `path` atomically.
void write_file_atomically(const std::string& path, std::string_view content);

/// The same for content made piece by piece: produce(put) calls put(piece)
/// for each piece in order, so that a large file is never whole in memory.
using PieceSink = std::function<void(std::string_view)>;
void write_file_atomically(const std::string& path,
                           const std::function<void(const PieceSink&)>& produce);

/// A file written piece by piece (e.g. a time series during a run) under
/// `path + ".part"`, renamed to `path` by commit().
class StreamingFile {
 public:
  StreamingFile() = default;
  /// Opens for writing; truncate = false keeps existing content and appends
  /// after `keep_bytes` bytes (used when a run resumes).
  void open(const std::string& path, bool truncate = true, long long keep_bytes = 0);
  void write(std::string_view text);
  /// Pushes written data to the OS (not necessarily to disk).
  void flush();
  /// Bytes written so far (the file's size).
  long long size() const { return size_; }
  /// fsync, close, rename to the final name.
  void commit();
  /// fsync without closing (for checkpoints).
  void sync();

  ~StreamingFile();
  StreamingFile(const StreamingFile&) = delete;
  StreamingFile& operator=(const StreamingFile&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  long long size_ = 0;
  std::string buffer_;
};

}  // namespace demix
