// Share::scatter and Share::gather: the whole system of rank 0 (a serial
// run's state: the particles in its order, its lists with their springs)
// cut into the ranks' shares, and put together again.
#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "demix/core/free_memory.hpp"
#include "demix/parallel/particle_pack.hpp"
#include "demix/parallel/share.hpp"

namespace demix::parallel {

namespace {

/// Rank r's share of the whole system, for scatter(): its particles (whole
/// order) with owned flag, place, state and reference position; the rows
/// of the pairs that touch an owned one (partners as local indices); the
/// wall rows of the owned ones.
template <class Out>
void put_share(Out& out, Particles& whole, const NeighborSearch& nb,
               const std::vector<std::uint32_t>& members, const std::vector<int>& owner, int r,
               std::vector<std::int32_t>& local_of, bool gear) {
  for (std::size_t k = 0; k < members.size(); ++k)
    local_of[members[k]] = std::int32_t(k);
  out.put(std::uint64_t(members.size()));
  for (std::uint32_t g : members) {
    out.put(std::uint64_t(g));
    out.put(std::uint8_t(owner[g] == r));
    put_particle(out, whole, g, gear);
    out.put(nb.reference_positions()[g]);
  }
  const PairList& pl = nb.pairs;
  for (std::uint32_t g : members) {
    std::uint32_t count = 0;
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) out.put(count);
      for (std::uint32_t e = pl.row_start[g]; e < pl.row_start[g + 1]; ++e) {
        const std::uint32_t j = pl.partner[e];
        if (local_of[j] < 0 || (owner[g] != r && owner[j] != r)) continue;
        if (pass == 0)
          ++count;
        else
          out.put(std::uint32_t(local_of[j])), out.put(pl.spring[e]);
      }
    }
  }
  const WallList& wl = nb.walls;
  for (std::uint32_t g : members) {
    const bool mine = owner[g] == r;
    out.put(std::uint32_t(mine ? wl.row_start[g + 1] - wl.row_start[g] : 0));
    for (std::uint32_t e = wl.row_start[g]; mine && e < wl.row_start[g + 1]; ++e)
      out.put(wl.element[e]), out.put(wl.spring[e]);
    out.put(std::uint32_t(mine ? wl.mesh_start[g + 1] - wl.mesh_start[g] : 0));
    for (std::uint32_t e = wl.mesh_start[g]; mine && e < wl.mesh_start[g + 1]; ++e)
      out.put(wl.mesh_triangle[e]);
  }
  out.put(std::uint64_t(nb.reference_body_offsets().size()));
  for (const Vec3& b : nb.reference_body_offsets())
    out.put(b);
  for (double a : nb.reference_body_angles())
    out.put(a);
  out.put(nb.rebuilds());
  for (std::uint32_t g : members)
    local_of[g] = -1;
}

/// The size of the pieces in which a gather's particles travel, bytes.
constexpr std::size_t kGatherPiece = std::size_t(16) << 20;

}  // namespace

void Share::scatter(const Particles* whole_in, const NeighborSearch* whole_nb, Particles& p,
                    NeighborSearch& nb) {
  Particles* whole = const_cast<Particles*>(whole_in);  // for_each_field only reads
  double head[2] = {0.0, 0.0};
  if (whole) {
    head[0] = double(whole->size());
    for (double r : whole->radius)
      head[1] = std::max(head[1], r);
  }
  max_all(head, 2, comm_);
  n_global_ = std::uint64_t(head[0]), r_max_ = head[1];
  dec_.balance(whole ? whole_nb->reference_positions() : std::vector<Vec3>{});
  Bytes mine;
  if (whole) {
    const std::vector<Vec3>& x = whole_nb->reference_positions();
    std::vector<int> owner(whole->size()), near;
    std::vector<std::vector<std::uint32_t>> members(static_cast<std::size_t>(size_));
    for (std::uint32_t g = 0; g < whole->size(); ++g) {
      owner[g] = dec_.owner(x[g]);
      dec_.near(x[g], reach(whole->radius[g]), near);
      if (std::find(near.begin(), near.end(), owner[g]) == near.end()) near.push_back(owner[g]);
      for (int r : near)
        members[std::size_t(r)].push_back(g);
    }
    std::vector<std::int32_t> local_of(whole->size(), -1);
    // One share at a time, the other ranks' first: beside the whole system,
    // rank 0 holds one packed share, not all of them.
    for (int k = 1; k <= size_; ++k) {
      const int r = k % size_;
      Bytes share;
      pack_measured(share, [&](auto& out) {
        put_share(out, *whole, *whole_nb, members[std::size_t(r)], owner, r, local_of, gear_);
      });
      free_memory(members[std::size_t(r)]);
      if (r == me_)
        mine = std::move(share);
      else
        send_bytes(share, r, comm_);
    }
  } else {
    mine = recv_bytes(0, comm_);
  }
  Unpacker in(mine);
  p = Particles{};
  const auto n = in.get<std::uint64_t>();
  reserve_particles(p, n, gear_);
  owned_.resize(n), key_.resize(n);
  std::vector<Vec3> x_ref(n);
  for (std::uint64_t k = 0; k < n; ++k) {
    key_[k] = in.get<std::uint64_t>();
    owned_[k] = in.get<std::uint8_t>();
    get_particle(in, p, gear_);
    x_ref[k] = in.get<Vec3>();
  }
  PairList pl;
  WallList wl;
  pl.row_start.assign(n + 1, 0);
  wl.row_start.assign(n + 1, 0);
  wl.mesh_start.assign(n + 1, 0);
  for (std::uint64_t k = 0; k < n; ++k) {
    for (auto c = in.get<std::uint32_t>(); c > 0; --c)
      pl.partner.push_back(in.get<std::uint32_t>()), pl.spring.push_back(in.get<Vec3>());
    pl.row_start[k + 1] = std::uint32_t(pl.partner.size());
  }
  for (std::uint64_t k = 0; k < n; ++k) {
    for (auto c = in.get<std::uint32_t>(); c > 0; --c)
      wl.element.push_back(in.get<std::uint32_t>()), wl.spring.push_back(in.get<Vec3>());
    wl.row_start[k + 1] = std::uint32_t(wl.element.size());
    for (auto c = in.get<std::uint32_t>(); c > 0; --c)
      wl.mesh_triangle.push_back(in.get<std::uint32_t>());
    wl.mesh_start[k + 1] = std::uint32_t(wl.mesh_triangle.size());
  }
  std::vector<Vec3> body_ref(in.get<std::uint64_t>());
  for (Vec3& b : body_ref)
    b = in.get<Vec3>();
  std::vector<double> angle_ref(body_ref.size());
  for (double& a : angle_ref)
    a = in.get<double>();
  const auto rebuilds = in.get<std::uint64_t>();
  nb.adopt(std::move(pl), std::move(wl), std::move(x_ref), std::move(body_ref),
           std::move(angle_ref), rebuilds);
  plan_links(p, nb);
}

void Share::gather(Particles& p, const NeighborSearch& nb, Particles* whole,
                   NeighborSearch* whole_nb) {
  const PairList& pl = nb.pairs;
  const WallList& wl = nb.walls;
  // What travels: the owned particles, each with its rows, in pieces of
  // about kGatherPiece bytes (a whole number of particles each), so that no
  // rank holds its share packed whole, and rank 0 reads each piece as it
  // comes.
  std::uint64_t counts[4] = {0, 0, 0, 0};  // particles, pair, wall, triangle entries
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    if (!owned_[i]) continue;
    counts[0] += 1;
    counts[1] += pl.row_start[i + 1] - pl.row_start[i];
    counts[2] += wl.row_start[i + 1] - wl.row_start[i];
    counts[3] += wl.mesh_start[i + 1] - wl.mesh_start[i];
  }
  std::uint64_t totals[4] = {0, 0, 0, 0};
  MPI_Reduce(counts, totals, 4, MPI_UINT64_T, MPI_SUM, 0, comm_);
  const double times[3] = {compute_total_, waited_total_, between_total_};
  std::vector<double> every(whole ? 3 * std::size_t(size_) : 0);
  MPI_Gather(times, 3, MPI_DOUBLE, every.data(), 3, MPI_DOUBLE, 0, comm_);
  if (whole) {
    times_ = {};
    for (std::size_t r = 0; r < std::size_t(size_); ++r) {
      times_.compute_s.push_back(every[3 * r]);
      times_.waiting_s.push_back(every[3 * r + 1]);
      times_.between_steps_s.push_back(every[3 * r + 2]);
    }
  }
  const auto for_each_piece = [&](const auto& hand_on) {
    Bytes piece;
    piece.reserve(kGatherPiece + (kGatherPiece >> 4));
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      if (!owned_[i]) continue;
      Packer out(piece);
      out.put(key_[i]);
      put_particle(out, p, i, gear_);
      out.put(nb.reference_positions()[i]);
      out.put(pl.row_start[i + 1] - pl.row_start[i]);
      for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e)
        out.put(p.id[pl.partner[e]]), out.put(pl.spring[e]);
      out.put(wl.row_start[i + 1] - wl.row_start[i]);
      for (std::uint32_t e = wl.row_start[i]; e < wl.row_start[i + 1]; ++e)
        out.put(wl.element[e]), out.put(wl.spring[e]);
      out.put(wl.mesh_start[i + 1] - wl.mesh_start[i]);
      for (std::uint32_t e = wl.mesh_start[i]; e < wl.mesh_start[i + 1]; ++e)
        out.put(wl.mesh_triangle[e]);
      if (piece.size() >= kGatherPiece) hand_on(piece), piece.clear();
    }
    if (!piece.empty()) hand_on(piece);
  };
  if (!whole) {
    for_each_piece([&](const Bytes& b) { send_bytes(b, 0, comm_); });
    send_bytes(Bytes{}, 0, comm_);  // the end
    return;
  }
  // The whole system is stale (the ranks stepped it): freed before it is put
  // together again, so that rank 0 never holds two of it.
  *whole = Particles{};
  whole_nb->pairs = {};
  whole_nb->walls = {};
  // In arrival order, each particle's rows flat (offsets into one array per
  // kind), then sorted into the serial order.
  const auto total = std::size_t(totals[0]);
  Particles all;
  reserve_particles(all, total, gear_);
  std::vector<std::uint64_t> key;
  std::vector<Vec3> x_ref;
  std::vector<std::size_t> pair_at{0}, wall_at{0}, triangle_at{0};
  for (auto* v : {&pair_at, &wall_at, &triangle_at})
    v->reserve(total + 1);
  key.reserve(total), x_ref.reserve(total);
  std::vector<std::int64_t> pair_id;
  std::vector<Vec3> pair_spring, wall_spring;
  std::vector<std::uint32_t> wall_element, triangle;
  pair_id.reserve(std::size_t(totals[1])), pair_spring.reserve(std::size_t(totals[1]));
  wall_element.reserve(std::size_t(totals[2])), wall_spring.reserve(std::size_t(totals[2]));
  triangle.reserve(std::size_t(totals[3]));
  const auto read = [&](const Bytes& b) {
    Unpacker in(b);
    while (!in.done()) {
      key.push_back(in.get<std::uint64_t>());
      get_particle(in, all, gear_);
      x_ref.push_back(in.get<Vec3>());
      for (auto c = in.get<std::uint32_t>(); c > 0; --c)
        pair_id.push_back(in.get<std::int64_t>()), pair_spring.push_back(in.get<Vec3>());
      pair_at.push_back(pair_id.size());
      for (auto c = in.get<std::uint32_t>(); c > 0; --c)
        wall_element.push_back(in.get<std::uint32_t>()), wall_spring.push_back(in.get<Vec3>());
      wall_at.push_back(wall_element.size());
      for (auto c = in.get<std::uint32_t>(); c > 0; --c)
        triangle.push_back(in.get<std::uint32_t>());
      triangle_at.push_back(triangle.size());
    }
  };
  for_each_piece(read);
  for (int r = 1; r < size_; ++r)
    for (;;) {  // one piece at a time: freed before the next comes
      const Bytes b = recv_bytes(r, comm_);
      if (b.empty()) break;
      read(b);
    }
  std::vector<std::uint32_t> order(all.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key[a] != key[b] ? key[a] < key[b] : all.id[a] < all.id[b];
  });
  all.permute(order);
  free_memory(key);
  // The serial index of each id, by binary search over the ids sorted.
  std::vector<std::pair<std::int64_t, std::uint32_t>> by_id(all.size());
  for (std::uint32_t k = 0; k < all.size(); ++k)
    by_id[k] = {all.id[k], k};
  std::sort(by_id.begin(), by_id.end());
  const auto index_of = [&](std::int64_t id) {
    const auto it = std::lower_bound(by_id.begin(), by_id.end(), std::pair{id, std::uint32_t(0)});
    if (it == by_id.end() || it->first != id)
      throw std::runtime_error("gather: a contact names particle " + std::to_string(id) +
                               ", which no rank holds");
    return it->second;
  };
  PairList gp;
  WallList gw;
  std::vector<Vec3> gx(all.size());
  gp.row_start.assign(all.size() + 1, 0);
  gw.row_start.assign(all.size() + 1, 0);
  gw.mesh_start.assign(all.size() + 1, 0);
  gp.partner.reserve(pair_id.size()), gp.spring.reserve(pair_id.size());
  gw.element.reserve(wall_element.size()), gw.spring.reserve(wall_element.size());
  gw.mesh_triangle.reserve(triangle.size());
  for (std::uint32_t k = 0; k < all.size(); ++k) {
    const std::uint32_t a = order[k];
    gx[k] = x_ref[a];
    for (std::size_t e = pair_at[a]; e < pair_at[a + 1]; ++e)
      gp.partner.push_back(index_of(pair_id[e])), gp.spring.push_back(pair_spring[e]);
    gp.row_start[k + 1] = std::uint32_t(gp.partner.size());
    for (std::size_t e = wall_at[a]; e < wall_at[a + 1]; ++e)
      gw.element.push_back(wall_element[e]), gw.spring.push_back(wall_spring[e]);
    gw.row_start[k + 1] = std::uint32_t(gw.element.size());
    for (std::size_t e = triangle_at[a]; e < triangle_at[a + 1]; ++e)
      gw.mesh_triangle.push_back(triangle[e]);
    gw.mesh_start[k + 1] = std::uint32_t(gw.mesh_triangle.size());
  }
  *whole = std::move(all);
  whole_nb->adopt(std::move(gp), std::move(gw), std::move(gx), nb.reference_body_offsets(),
                  nb.reference_body_angles(), nb.rebuilds());
}

}  // namespace demix::parallel
