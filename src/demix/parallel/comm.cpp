#include "demix/parallel/comm.hpp"

#include <cstdlib>

#include "demix/parallel/decomposition.hpp"

namespace demix::parallel {

bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr;
}

namespace {
bool g_active = false;  ///< under mpirun
bool g_alone = false;   ///< a singleton
}  // namespace

void start_alone() {
  int started = 0;
  MPI_Initialized(&started);
  if (started) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  g_alone = true;
}

std::vector<PlannedRank> plan_decomposition(const std::vector<Vec3>& x, double reach, int ranks) {
  start_alone();
  Decomposition dec(MPI_COMM_SELF, ranks);
  dec.balance(x);
  std::vector<PlannedRank> plan(static_cast<std::size_t>(ranks));
  std::vector<int> near;
  for (const Vec3& p : x) {
    const int o = dec.owner(p);
    ++plan[std::size_t(o)].particles;
    dec.near(p, reach, near);
    for (int r : near)
      if (r != o) ++plan[std::size_t(r)].ghosts;
  }
  for (int r = 0; r < ranks; ++r)
    dec.box(r, plan[std::size_t(r)].lo, plan[std::size_t(r)].hi);
  return plan;
}

Session::Session(int& argc, char**& argv) {
  if (!launched_by_mpirun()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  g_active = true;
}

Session::~Session() {
  if (g_active || g_alone) MPI_Finalize();
  g_active = g_alone = false;
}

bool active() {
  return g_active;
}

int rank() {
  int r = 0;
  if (g_active) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int ranks() {
  int n = 1;
  if (g_active) MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

std::vector<Bytes> all_to_all(const std::vector<Bytes>& to, MPI_Comm comm) {
  int n = 0;
  MPI_Comm_size(comm, &n);
  std::vector<int> send_counts(static_cast<std::size_t>(n)),
      recv_counts(static_cast<std::size_t>(n));
  std::vector<int> send_at(static_cast<std::size_t>(n)), recv_at(static_cast<std::size_t>(n));
  Bytes send;
  for (int r = 0; r < n; ++r) {
    send_at[std::size_t(r)] = int(send.size());
    send_counts[std::size_t(r)] = int(to[std::size_t(r)].size());
    send.insert(send.end(), to[std::size_t(r)].begin(), to[std::size_t(r)].end());
  }
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm);
  int total = 0;
  for (int r = 0; r < n; ++r)
    recv_at[std::size_t(r)] = total, total += recv_counts[std::size_t(r)];
  Bytes recv(static_cast<std::size_t>(total) + 1);
  send.push_back(0);  // data() of an empty buffer may be null
  MPI_Alltoallv(send.data(), send_counts.data(), send_at.data(), MPI_BYTE, recv.data(),
                recv_counts.data(), recv_at.data(), MPI_BYTE, comm);
  std::vector<Bytes> from(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    const char* b = recv.data() + recv_at[std::size_t(r)];
    from[std::size_t(r)].assign(b, b + recv_counts[std::size_t(r)]);
  }
  return from;
}

std::optional<Bytes> from_rank0(const std::optional<Bytes>& bytes) {
  std::int64_t n = bytes ? std::int64_t(bytes->size()) : -1;
  MPI_Bcast(&n, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
  if (n < 0) return std::nullopt;
  Bytes b = bytes ? *bytes : Bytes(std::size_t(n));
  b.push_back(0);  // data() of an empty buffer may be null
  MPI_Bcast(b.data(), int(n), MPI_BYTE, 0, MPI_COMM_WORLD);
  b.pop_back();
  return b;
}

void max_all(double* values, int n, MPI_Comm comm) {
  MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_MAX, comm);
}

void sum_all(std::uint64_t* values, int n, MPI_Comm comm) {
  MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_UINT64_T, MPI_SUM, comm);
}

}  // namespace demix::parallel
