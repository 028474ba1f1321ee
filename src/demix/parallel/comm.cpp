#include "demix/parallel/comm.hpp"

#include <algorithm>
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

std::vector<PlannedRank> plan_decomposition(const std::vector<Vec3>& x,
                                            const std::vector<double>& radius, double r_max,
                                            double skin, int ranks) {
  start_alone();
  Decomposition dec(MPI_COMM_SELF, ranks);
  dec.balance(x);
  std::vector<PlannedRank> plan(static_cast<std::size_t>(ranks));
  std::vector<int> near;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int o = dec.owner(x[i]);
    ++plan[std::size_t(o)].particles;
    dec.near(x[i], ghost_reach(radius[i], r_max, skin), near);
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

namespace {

// Messages between two ranks with one tag do not overtake each other: the
// pieces of a buffer arrive in order.
constexpr int kBytesTag = 23;

template <class Post>
void in_pieces(std::size_t size, std::size_t piece, const Post& post) {
  for (std::size_t at = 0; at < size; at += piece)
    post(at, int(std::min(piece, size - at)));
}

}  // namespace

void send_bytes(const Bytes& b, int to, MPI_Comm comm, std::size_t piece_bytes) {
  const auto n = std::int64_t(b.size());
  MPI_Send(&n, 1, MPI_INT64_T, to, kBytesTag, comm);
  in_pieces(b.size(), piece_bytes, [&](std::size_t at, int len) {
    MPI_Send(b.data() + at, len, MPI_BYTE, to, kBytesTag, comm);
  });
}

Bytes recv_bytes(int from, MPI_Comm comm, std::size_t piece_bytes) {
  std::int64_t n = 0;
  MPI_Recv(&n, 1, MPI_INT64_T, from, kBytesTag, comm, MPI_STATUS_IGNORE);
  Bytes b(static_cast<std::size_t>(n));
  in_pieces(b.size(), piece_bytes, [&](std::size_t at, int len) {
    MPI_Recv(b.data() + at, len, MPI_BYTE, from, kBytesTag, comm, MPI_STATUS_IGNORE);
  });
  return b;
}

std::vector<Bytes> all_to_all(std::vector<Bytes> to, MPI_Comm comm, std::size_t piece_bytes) {
  int n = 0, me = 0;
  MPI_Comm_size(comm, &n);
  MPI_Comm_rank(comm, &me);
  const auto ranks = static_cast<std::size_t>(n);
  std::vector<std::int64_t> send_n(ranks), recv_n(ranks);
  for (std::size_t r = 0; r < ranks; ++r)
    send_n[r] = std::int64_t(to[r].size());
  MPI_Alltoall(send_n.data(), 1, MPI_INT64_T, recv_n.data(), 1, MPI_INT64_T, comm);
  std::vector<Bytes> from(ranks);
  from[std::size_t(me)] = std::move(to[std::size_t(me)]);
  std::vector<MPI_Request> req;
  for (int r = 0; r < n; ++r) {
    if (r == me) continue;
    Bytes& in = from[std::size_t(r)];
    in.resize(static_cast<std::size_t>(recv_n[std::size_t(r)]));
    in_pieces(in.size(), piece_bytes, [&](std::size_t at, int len) {
      req.emplace_back();
      MPI_Irecv(in.data() + at, len, MPI_BYTE, r, kBytesTag, comm, &req.back());
    });
  }
  for (int r = 0; r < n; ++r) {
    if (r == me) continue;
    const Bytes& out = to[std::size_t(r)];
    in_pieces(out.size(), piece_bytes, [&](std::size_t at, int len) {
      req.emplace_back();
      MPI_Isend(out.data() + at, len, MPI_BYTE, r, kBytesTag, comm, &req.back());
    });
  }
  MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);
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
