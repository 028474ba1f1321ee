// Text formatted with fmt and handed on in pieces of about a megabyte (to
// write_file_atomically's PieceSink), so that a large output (a bed's
// particles, a fine velocity field, many trajectories) is never whole in
// memory.
#pragma once

#include <fmt/format.h>

#include <cstddef>
#include <iterator>
#include <string_view>
#include <utility>

#include "demix/io/atomic_file.hpp"

namespace demix {

class PieceWriter {
 public:
  explicit PieceWriter(const PieceSink& put, std::size_t piece_bytes = std::size_t(1) << 20)
      : put_(put), piece_bytes_(piece_bytes) {}

  template <class... Args>
  void print(fmt::format_string<Args...> format, Args&&... args) {
    fmt::format_to(std::back_inserter(buf_), format, std::forward<Args>(args)...);
    if (buf_.size() >= piece_bytes_) flush();
  }
  /// Hands on what is buffered: call it once more at the end.
  void flush() {
    if (buf_.size() == 0) return;
    put_(std::string_view(buf_.data(), buf_.size()));
    buf_.clear();
  }

 private:
  const PieceSink& put_;
  std::size_t piece_bytes_;
  fmt::memory_buffer buf_;
};

}  // namespace demix
