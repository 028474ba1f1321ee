// MPI for demix: the session (MPI is started only under mpirun, so that the
// same binary runs serially without it), this process's rank, and the few
// collectives the decomposition uses, over byte buffers.
#pragma once

#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <type_traits>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix::parallel {

/// True when mpirun (Open MPI) started this process.
bool launched_by_mpirun();

/// MPI_Init_thread (funneled: only the main thread calls MPI) when launched
/// by mpirun, MPI_Finalize at the end; nothing otherwise.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

/// Whether a run is under mpirun (a Session there).
bool active();
/// Starts MPI in this process alone (a singleton, for `demix validate
/// --ranks`) unless it runs; the Session finalises it.
void start_alone();
/// This process's rank and the number of ranks (0 and 1 without MPI).
int rank();
int ranks();

using Bytes = std::vector<char>;

/// Appends plain values to a byte buffer.
class Packer {
 public:
  explicit Packer(Bytes& out) : out_(out) {}
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &v, sizeof(T));
  }

 private:
  Bytes& out_;
};

/// Counts the bytes a Packer would append (a first pass that stores
/// nothing, so that a buffer is reserved at its size and never grows past it).
class ByteCounter {
 public:
  template <class T>
  void put(const T&) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_ += sizeof(T);
  }
  std::size_t bytes() const { return bytes_; }

 private:
  std::size_t bytes_ = 0;
};

/// Packs into `out` what `pack(writer)` puts, `out` reserved first at the
/// size a counting pass finds.
template <class Pack>
void pack_measured(Bytes& out, const Pack& pack) {
  ByteCounter count;
  pack(count);
  out.reserve(out.size() + count.bytes());
  Packer put(out);
  pack(put);
}

/// Reads them back in the same order.
class Unpacker {
 public:
  Unpacker(const char* data, std::size_t size) : p_(data), end_(data + size) {}
  explicit Unpacker(const Bytes& b) : Unpacker(b.data(), b.size()) {}
  template <class T>
  T get() {
    T v;
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  bool done() const { return p_ >= end_; }

 private:
  const char* p_;
  const char* end_;
};

/// The largest message the byte transfers below send: MPI's counts are
/// ints, so a larger buffer goes in pieces of this size (bytes), which
/// arrive in order. Sender and receiver must use the same (tests use small
/// ones).
inline constexpr std::size_t kMaxPieceBytes = std::size_t(1) << 30;

/// All-to-all: to[r] goes to rank r; returns what each rank sent here.
/// Point to point, only where there is something to send; the buffers are
/// moved in and out, never copied (this rank's own one is handed back), and
/// may be larger than MPI's int counts.
std::vector<Bytes> all_to_all(std::vector<Bytes> to, MPI_Comm comm,
                              std::size_t piece_bytes = kMaxPieceBytes);
/// One buffer, of any size, to rank `to` (blocking), and its receipt.
void send_bytes(const Bytes& b, int to, MPI_Comm comm, std::size_t piece_bytes = kMaxPieceBytes);
Bytes recv_bytes(int from, MPI_Comm comm, std::size_t piece_bytes = kMaxPieceBytes);
/// The decomposition N ranks would use for these particles (Zoltan RCB on
/// their positions, as a run's start): per rank its particles, ghosts
/// (within ghost_reach of its subdomain) and box; max/mean particles.
struct PlannedRank {
  std::size_t particles = 0, ghosts = 0;
  Vec3 lo, hi;
};
std::vector<PlannedRank> plan_decomposition(const std::vector<Vec3>& x,
                                            const std::vector<double>& radius, double r_max,
                                            double skin, int ranks);

/// Rank 0 hands `bytes` to every rank of MPI_COMM_WORLD, or (nullopt) word
/// that it has nothing for them (it failed, and says why); on every rank,
/// returns what rank 0 sent. Collective: every rank calls it, the others
/// with nullopt.
std::optional<Bytes> from_rank0(const std::optional<Bytes>& bytes);

/// Element-wise largest value over the ranks.
void max_all(double* values, int n, MPI_Comm comm);
void sum_all(std::uint64_t* values, int n, MPI_Comm comm);

}  // namespace demix::parallel
