#include "demix/parallel/share.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include "demix/core/free_memory.hpp"
#include "demix/parallel/particle_pack.hpp"

namespace demix::parallel {

namespace {

/// Whether a spring must travel: any bit set (a -0.0 component too, which
/// a serial run carries over and a missing spring would turn into +0.0).
bool nonzero(const Vec3& v) {
  return v.x != 0.0 || v.y != 0.0 || v.z != 0.0 || std::signbit(v.x) || std::signbit(v.y) ||
         std::signbit(v.z);
}

/// A pair of global ids, the lower first.
struct PairKey {
  std::int64_t lo, hi;
  bool operator==(const PairKey&) const = default;
};
struct PairHash {
  std::size_t operator()(const PairKey& k) const {
    return std::hash<std::int64_t>()(k.lo * 0x9E3779B97F4A7C15LL ^ k.hi);
  }
};
using PairSprings = std::unordered_map<PairKey, Vec3, PairHash>;

/// Visits the springs of owned particle i's contacts that are not zero:
/// pair(key, spring seen from the lower id), then wall(element, spring).
template <class Pair, class Wall>
void each_spring(const Particles& p, const NeighborSearch& nb, std::uint32_t i, const Pair& pair,
                 const Wall& wall) {
  const PairList& pl = nb.pairs;
  const auto& rows = nb.entry_rows();
  const auto visit = [&](std::uint32_t a, std::uint32_t b, const Vec3& s) {
    if (!nonzero(s)) return;
    const bool a_low = p.id[a] < p.id[b];
    pair(PairKey{std::min(p.id[a], p.id[b]), std::max(p.id[a], p.id[b])}, a_low ? s : -s);
  };
  for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e)
    visit(i, pl.partner[e], pl.spring[e]);
  for (std::uint32_t c = pl.col_start[i]; c < pl.col_start[i + 1]; ++c) {
    const std::uint32_t e = pl.col_entry[c];
    visit(rows[e], i, pl.spring[e]);
  }
  const WallList& wl = nb.walls;
  for (std::uint32_t e = wl.row_start[i]; e < wl.row_start[i + 1]; ++e)
    if (nonzero(wl.spring[e])) wall(wl.element[e], wl.spring[e]);
}

/// The springs of owned particle i's contacts, each as (lower id, higher id,
/// spring seen from the lower id), then its wall contacts' (element, spring),
/// each list after its count.
template <class Out>
void put_springs(Out& out, const Particles& p, const NeighborSearch& nb, std::uint32_t i) {
  const auto none = [](auto, const Vec3&) {};
  std::uint32_t pairs = 0, walls = 0;
  each_spring(
      p, nb, i, [&](const PairKey&, const Vec3&) { ++pairs; },
      [&](std::uint32_t, const Vec3&) { ++walls; });
  out.put(pairs);
  each_spring(
      p, nb, i, [&](const PairKey& k, const Vec3& s) { out.put(k), out.put(s); }, none);
  out.put(walls);
  each_spring(p, nb, i, none, [&](std::uint32_t el, const Vec3& s) { out.put(el), out.put(s); });
}

/// The particles of messages that each start with their count (an empty
/// message has none).
std::size_t counted(const std::vector<Bytes>& messages) {
  std::size_t n = 0;
  for (const Bytes& b : messages)
    if (!b.empty()) n += std::size_t(Unpacker(b).get<std::uint64_t>());
  return n;
}

/// The reduction of the force pass's statistics: counts summed (exact in
/// doubles below 2^53), the largest overlap.
void reduce_stats(void* in, void* inout, int* len, MPI_Datatype*) {
  const auto* a = static_cast<const double*>(in);
  auto* b = static_cast<double*>(inout);
  for (int k = 0; k < *len; ++k, a += 3, b += 3)
    b[0] += a[0], b[1] += a[1], b[2] = std::max(a[2], b[2]);
}

}  // namespace

Share::Share(MPI_Comm comm, double skin, bool gear, Rebalance rebalance)
    : comm_(comm), skin_(skin), gear_(gear), rebalance_(rebalance), dec_(comm, [&] {
        int n = 1;
        MPI_Comm_size(comm, &n);
        return n;
      }()) {
  MPI_Comm_rank(comm_, &me_);
  MPI_Comm_size(comm_, &size_);
  MPI_Type_contiguous(3, MPI_DOUBLE, &stats_type_);
  MPI_Type_commit(&stats_type_);
  MPI_Op_create(reduce_stats, 1, &stats_op_);
}

Share::~Share() {
  MPI_Op_free(&stats_op_);
  MPI_Type_free(&stats_type_);
}

template <class F>
decltype(auto) Share::waiting(F&& f) {
  struct Count {
    double& waited;
    double start = MPI_Wtime();
    ~Count() { waited += MPI_Wtime() - start; }
  } count{waited_};
  return f();
}

void Share::begin_step() {
  step_start_ = MPI_Wtime();
  if (last_step_end_ >= 0.0) between_total_ += step_start_ - last_step_end_;
  waited_ = 0.0;
}

void Share::end_step() {
  last_step_end_ = MPI_Wtime();
  const double busy = last_step_end_ - step_start_ - waited_;
  busy_ += busy;
  ++busy_steps_;
  compute_total_ += busy;
  waited_total_ += waited_;
}

ForceStats Share::sum_over_ranks(const ForceStats& mine) {
  double in[3] = {double(mine.pair_contacts), double(mine.wall_contacts),
                  mine.max_relative_overlap};
  double out[3] = {0.0, 0.0, 0.0};
  waiting([&] { MPI_Reduce(in, out, 1, stats_type_, stats_op_, 0, comm_); });
  if (me_ != 0) return mine;
  ForceStats all;
  all.pair_contacts = std::uint64_t(out[0]);
  all.wall_contacts = std::uint64_t(out[1]);
  all.max_relative_overlap = out[2];
  return all;
}

std::size_t Share::owned_count() const {
  return std::size_t(std::count(owned_.begin(), owned_.end(), std::uint8_t(1)));
}

void Share::check_balance(const Particles& p) {
  std::uint64_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    n += owned_[i];
  // This rank's time per owned particle and step over the interval that
  // ends, averaged with the estimate before (the time of one interval is
  // noisy: a time slice lost to another process counts in it).
  if (n > 0 && busy_steps_ > 0) {
    const double c = busy_ / (double(n) * double(busy_steps_));
    cost_ = cost_ > 0.0 ? 0.5 * (cost_ + c) : c;
  }
  busy_ = 0.0, busy_steps_ = 0;
  // Every rank decides from the same gathered numbers: all take the same
  // decision.
  static_assert(sizeof(RankLoad) == 2 * sizeof(double), "gathered as two doubles");
  const RankLoad mine_in{double(n), cost_};
  std::vector<RankLoad> all(static_cast<std::size_t>(size_));
  waiting([&] { MPI_Allgather(&mine_in, 2, MPI_DOUBLE, all.data(), 2, MPI_DOUBLE, comm_); });
  const LoadDecision d = decide_load(all, n_global_, me_, rebalance_);
  imbalance_.add(d.particles);
  if (!d.cut) return;
  std::vector<Vec3> mine;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (owned_[i]) mine.push_back(p.x[i]);
  // Each particle weighs its rank's time per particle (relative to the mean).
  const std::vector<float> weights(d.by_time ? mine.size() : 0, d.weight);
  dec_.balance(mine, d.by_time ? &weights : nullptr);
  ++imbalance_.rebalances;
}

void Share::rebuild(Particles& p, NeighborSearch& nb, const WallSet& walls) {
  check_balance(p);
  // Migration: each owned particle, with its springs, to the rank that owns
  // its position now (directly, however many boundaries it crossed). A
  // message (none where nothing goes) is its count, then the particles in
  // this rank's order; each buffer is reserved at its size. The particles
  // that stay are not packed: they stay in place (below).
  std::vector<std::vector<std::uint32_t>> leaving(static_cast<std::size_t>(size_));
  for (std::uint32_t i = 0; i < p.size(); ++i)
    if (owned_[i]) leaving[std::size_t(dec_.owner(p.x[i]))].push_back(i);
  std::vector<Bytes> to(static_cast<std::size_t>(size_));
  for (std::size_t r = 0; r < to.size(); ++r) {
    if (leaving[r].empty() || int(r) == me_) continue;
    pack_measured(to[r], [&](auto& out) {
      out.put(std::uint64_t(leaving[r].size()));
      for (std::uint32_t i : leaving[r]) {
        put_particle(out, p, i, gear_);
        put_springs(out, p, nb, i);
      }
    });
    free_memory(leaving[r]);
  }
  PairSprings pair_springs;
  std::unordered_map<PairKey, Vec3, PairHash> wall_springs;  // (id, element)
  std::vector<Bytes> from = waiting([&] { return all_to_all(std::move(to), comm_); });
  // The particles that stay keep their place in p, which is compacted to
  // them (their springs taken first, from the old lists); those that arrive
  // follow. The order does not matter: the lists' rebuild sorts the share
  // by cell and id.
  std::vector<std::uint32_t>& staying = leaving[std::size_t(me_)];
  for (const std::uint32_t i : staying)
    each_spring(
        p, nb, i, [&](const PairKey& k, const Vec3& s) { pair_springs[k] = s; },
        [&](std::uint32_t el, const Vec3& s) {
          wall_springs[PairKey{p.id[i], el}] = s;
        });
  Particles local = std::move(p);
  keep_particles(local, staying);
  free_memory(staying);
  reserve_particles(local, counted(from), gear_);
  for (int r = 0; r < size_; ++r) {
    Bytes& b = from[std::size_t(r)];
    if (r == me_ || b.empty()) continue;
    Unpacker in(b);
    in.get<std::uint64_t>();
    while (!in.done()) {
      get_particle(in, local, gear_);
      for (auto k = in.get<std::uint32_t>(); k > 0; --k) {
        const auto key = in.get<PairKey>();
        pair_springs[key] = in.get<Vec3>();
      }
      for (auto k = in.get<std::uint32_t>(); k > 0; --k) {
        const auto el = in.get<std::uint32_t>();
        wall_springs[PairKey{local.id.back(), el}] = in.get<Vec3>();
      }
    }
    free_memory(b);
  }
  // Ghosts: copies of the owned particles to every rank within their reach.
  const std::size_t n_owned = local.size();
  std::vector<std::vector<std::uint32_t>> copies(static_cast<std::size_t>(size_));
  std::vector<int> near;
  double box[6] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY, -INFINITY, -INFINITY};
  for (std::uint32_t i = 0; i < n_owned; ++i) {
    const Vec3& x = local.x[i];
    box[0] = std::max(box[0], -x.x), box[1] = std::max(box[1], -x.y);
    box[2] = std::max(box[2], -x.z), box[3] = std::max(box[3], x.x);
    box[4] = std::max(box[4], x.y), box[5] = std::max(box[5], x.z);
    dec_.near(x, reach(local.radius[i]), near);
    for (int r : near)
      if (r != me_) copies[std::size_t(r)].push_back(i);
  }
  to = std::vector<Bytes>(static_cast<std::size_t>(size_));
  for (std::size_t r = 0; r < to.size(); ++r) {
    if (copies[r].empty()) continue;
    pack_measured(to[r], [&](auto& out) {
      out.put(std::uint64_t(copies[r].size()));
      for (std::uint32_t i : copies[r])
        put_particle(out, local, i, gear_);
    });
    free_memory(copies[r]);
  }
  from = waiting([&] { return all_to_all(std::move(to), comm_); });
  reserve_particles(local, counted(from), gear_);
  for (Bytes& b : from) {
    if (b.empty()) continue;
    Unpacker in(b);
    in.get<std::uint64_t>();
    while (!in.done())
      get_particle(in, local, gear_);
    free_memory(b);
  }
  waiting([&] { max_all(box, 6, comm_); });
  RankShare share;
  share.lo = {-box[0], -box[1], -box[2]};
  share.hi = {box[3], box[4], box[5]};
  share.particles = n_global_;
  share.r_max = r_max_;
  share.owned.assign(local.size(), 0);
  std::fill(share.owned.begin(), share.owned.begin() + std::ptrdiff_t(n_owned), 1);
  share.pair_spring = [&](std::int64_t a, std::int64_t b) {
    const auto it = pair_springs.find(PairKey{std::min(a, b), std::max(a, b)});
    if (it == pair_springs.end()) return Vec3{};
    return a < b ? it->second : -it->second;
  };
  share.wall_spring = [&](std::int64_t id, std::uint32_t el) {
    const auto it = wall_springs.find(PairKey{id, el});
    return it == wall_springs.end() ? Vec3{} : it->second;
  };
  nb.rebuild(local, walls, &share);
  owned_ = std::move(share.owned_sorted);
  key_.assign(nb.cells().begin(), nb.cells().end());
  p = std::move(local);
  plan_links(p, nb);
}

void Share::plan_links(const Particles& p, const NeighborSearch& nb) {
  const std::vector<Vec3>& x = nb.reference_positions();
  std::vector<std::vector<std::uint32_t>> send(static_cast<std::size_t>(size_)),
      recv(static_cast<std::size_t>(size_));
  std::vector<int> near;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    if (!owned_[i]) {
      recv[std::size_t(dec_.owner(x[i]))].push_back(i);
      continue;
    }
    dec_.near(x[i], reach(p.radius[i]), near);
    for (int r : near)
      if (r != me_) send[std::size_t(r)].push_back(i);
  }
  links_.clear();
  const auto by_id = [&](std::uint32_t a, std::uint32_t b) { return p.id[a] < p.id[b]; };
  for (int r = 0; r < size_; ++r) {
    auto& s = send[std::size_t(r)];
    auto& v = recv[std::size_t(r)];
    if (s.empty() && v.empty()) continue;
    std::sort(s.begin(), s.end(), by_id);
    std::sort(v.begin(), v.end(), by_id);
    Link l;
    l.rank = r;
    l.send = std::move(s);
    l.recv = std::move(v);
    l.out.resize(9 * l.send.size());
    l.in.resize(9 * l.recv.size());
    links_.push_back(std::move(l));
  }
}

double Share::refresh_ghosts(Particles& p, double moved) {
  // The rebuild decision's reduction runs while the ghosts travel.
  std::vector<MPI_Request>& req = requests_;
  req.clear();
  req.reserve(2 * links_.size() + 1);
  double most = 0.0;
  req.emplace_back();
  MPI_Iallreduce(&moved, &most, 1, MPI_DOUBLE, MPI_MAX, comm_, &req.back());
  constexpr int kTag = 17;
  for (Link& l : links_) {
    if (l.recv.empty()) continue;
    req.emplace_back();
    MPI_Irecv(l.in.data(), int(l.in.size()), MPI_DOUBLE, l.rank, kTag, comm_, &req.back());
  }
  for (Link& l : links_) {
    if (l.send.empty()) continue;
    double* o = l.out.data();
    for (std::uint32_t i : l.send)
      for (const Vec3* v : {&p.x[i], &p.v[i], &p.w[i]})
        *o++ = v->x, *o++ = v->y, *o++ = v->z;
    req.emplace_back();
    MPI_Isend(l.out.data(), int(l.out.size()), MPI_DOUBLE, l.rank, kTag, comm_, &req.back());
  }
  waiting([&] { MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE); });
  for (Link& l : links_) {
    const double* in = l.in.data();
    for (std::uint32_t i : l.recv)
      for (Vec3* v : {&p.x[i], &p.v[i], &p.w[i]})
        v->x = in[0], v->y = in[1], v->z = in[2], in += 3;
  }
  return most;
}

}  // namespace demix::parallel
