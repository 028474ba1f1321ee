// Binary encoding for checkpoints: a byte buffer written and read field by
// field, in the machine's byte order (a checkpoint records the order and is
// refused on a machine of the other one), plus the FNV-1a 64-bit hash used as
// its checksum.
//
// The reader never reads past its end: every read is bounds-checked and a
// short or malformed buffer throws ByteReader::Truncated, so a damaged file is
// refused, never trusted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace demix {

/// FNV-1a, 64 bits (Fowler, Noll, Vo): h = (h xor byte) * 0x100000001b3 from
/// the offset basis 0xcbf29ce484222325. Detects any single-byte change and
/// truncation (the length is checked separately); not cryptographic.
constexpr std::uint64_t fnv1a64(std::string_view data, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (unsigned char c : data) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

class ByteWriter {
 public:
  /// kStore keeps the bytes (or streams them, stream_to); kMeasure keeps
  /// none, only their count (size()) and their FNV-1a 64 (hash()), so that a
  /// large output's length and checksum are known before it is written.
  enum class Mode { kStore, kMeasure };
  explicit ByteWriter(Mode mode = Mode::kStore) : mode_(mode) {}

  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "only plain values are written as bytes");
    append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void put_bool(bool b) { put<std::uint8_t>(b ? 1 : 0); }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    append(s.data(), s.size());
  }
  /// Count, element size, then the elements' bytes.
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "only plain values are written as bytes");
    put<std::uint64_t>(v.size());
    put<std::uint32_t>(sizeof(T));
    if (!v.empty()) append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_strings(const std::vector<std::string>& v) {
    put<std::uint64_t>(v.size());
    for (const auto& s : v)
      put_string(s);
  }

  /// From now on the bytes go to `sink` in pieces of about `chunk` bytes
  /// (the rest at flush()): a large output never sits whole in memory.
  void stream_to(std::function<void(std::string_view)> sink, std::size_t chunk = 1u << 20) {
    sink_ = std::move(sink);
    chunk_ = chunk;
  }
  void flush() {
    if (!sink_ || buf_.empty()) return;
    sink_(buf_);
    streamed_ += buf_.size();
    buf_.clear();
  }
  void reserve(std::size_t bytes) { buf_.reserve(bytes); }

  /// Bytes put so far (kept, streamed or measured).
  std::size_t size() const { return mode_ == Mode::kMeasure ? measured_ : streamed_ + buf_.size(); }
  /// FNV-1a 64 of the bytes put (kMeasure).
  std::uint64_t hash() const { return hash_; }
  const std::string& bytes() const { return buf_; }
  std::string take() { return std::move(buf_); }

 private:
  void append(const char* p, std::size_t n) {
    if (mode_ == Mode::kMeasure) {
      measured_ += n;
      hash_ = fnv1a64(std::string_view(p, n), hash_);
      return;
    }
    if (sink_ && buf_.size() + n >= chunk_) {
      flush();
      if (n >= chunk_) {  // a large piece (a field) goes straight to the sink
        sink_(std::string_view(p, n));
        streamed_ += n;
        return;
      }
    }
    buf_.append(p, n);
  }

  Mode mode_;
  std::string buf_;
  std::function<void(std::string_view)> sink_;
  std::size_t chunk_ = 0;
  std::size_t streamed_ = 0;
  std::size_t measured_ = 0;
  std::uint64_t hash_ = fnv1a64({});
};

class ByteReader {
 public:
  /// Thrown when the data ends early or a length is impossible.
  struct Truncated : std::runtime_error {
    using std::runtime_error::runtime_error;
  };

  explicit ByteReader(std::string_view data) : data_(data) {}

  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T> && !std::is_same_v<T, bool>,
                  "plain values only; bools with get_bool()");
    T value;
    std::memcpy(&value, take(sizeof(T)), sizeof(T));
    return value;
  }
  /// A bool is one byte, 0 or 1 (anything else is damage, and copying it
  /// into a bool would be undefined behaviour).
  bool get_bool() {
    const auto b = get<std::uint8_t>();
    if (b > 1) throw Truncated("a flag is neither 0 nor 1");
    return b == 1;
  }
  std::string get_string() {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > remaining()) throw Truncated("a string runs past the end");
    return std::string(take(std::size_t(n)), std::size_t(n));
  }
  template <class T>
  std::vector<T> get_vector() {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::uint64_t n = get<std::uint64_t>();
    const std::uint32_t size = get<std::uint32_t>();
    if (size != sizeof(T)) throw Truncated("an array has elements of an unexpected size");
    if (n > remaining() / sizeof(T)) throw Truncated("an array runs past the end");
    std::vector<T> v(static_cast<std::size_t>(n));
    if (n) std::memcpy(v.data(), take(std::size_t(n) * sizeof(T)), std::size_t(n) * sizeof(T));
    return v;
  }
  std::vector<std::string> get_strings() {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > remaining() / sizeof(std::uint64_t)) throw Truncated("a list runs past the end");
    std::vector<std::string> v;
    for (std::uint64_t k = 0; k < n; ++k)
      v.push_back(get_string());
    return v;
  }
  /// A length-prefixed block (as put_string writes it), as a view into the
  /// data: valid as long as the data is.
  std::string_view get_view() {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > remaining()) throw Truncated("a block runs past the end");
    return {take(std::size_t(n)), std::size_t(n)};
  }

  std::size_t remaining() const { return data_.size() - pos_; }
  bool done() const { return pos_ == data_.size(); }

 private:
  const char* take(std::size_t n) {
    if (n > remaining()) throw Truncated("the data ends early");
    const char* p = data_.data() + pos_;
    pos_ += n;
    return p;
  }
  std::string_view data_;
  std::size_t pos_ = 0;
};

}  // namespace demix
