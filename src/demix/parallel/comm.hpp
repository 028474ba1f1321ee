// MPI for demix: the session (MPI is started only under mpirun, so that the
// same binary runs serially without it), this process's rank, and the few
// collectives the decomposition uses, over byte buffers.
#pragma once

#include <mpi.h>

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

/// All-to-all: to[r] goes to rank r; returns what each rank sent here.
std::vector<Bytes> all_to_all(const std::vector<Bytes>& to, MPI_Comm comm);
/// The decomposition N ranks would use for these particles (Zoltan RCB on
/// their positions, as a run's start): per rank its particles, ghosts
/// (within 2 r_max + skin of its subdomain) and box; max/mean particles.
struct PlannedRank {
  std::size_t particles = 0, ghosts = 0;
  Vec3 lo, hi;
};
std::vector<PlannedRank> plan_decomposition(const std::vector<Vec3>& x, double reach, int ranks);

/// Rank 0 hands `bytes` to every rank of MPI_COMM_WORLD, or (nullopt) word
/// that it has nothing for them (it failed, and says why); on every rank,
/// returns what rank 0 sent. Collective: every rank calls it, the others
/// with nullopt.
std::optional<Bytes> from_rank0(const std::optional<Bytes>& bytes);

/// Element-wise largest value over the ranks.
void max_all(double* values, int n, MPI_Comm comm);
void sum_all(std::uint64_t* values, int n, MPI_Comm comm);

}  // namespace demix::parallel
