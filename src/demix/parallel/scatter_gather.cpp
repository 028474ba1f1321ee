// Share::scatter and Share::gather: the whole system of rank 0 (a serial
// run's state: the particles in its order, its lists with their springs)
// cut into the ranks' shares, and put together again.
#include <algorithm>
#include <numeric>
#include <string_view>
#include <type_traits>
#include <unordered_map>

#include "demix/parallel/particle_pack.hpp"
#include "demix/parallel/share.hpp"

namespace demix::parallel {

namespace {

/// Rank r's share of the whole system, for scatter(): its particles (whole
/// order) with owned flag, place, state and reference position; the rows
/// of the pairs that touch an owned one (partners as local indices); the
/// wall rows of the owned ones.
void put_share(Packer& out, Particles& whole, const NeighborSearch& nb,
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
  std::vector<Bytes> to(static_cast<std::size_t>(size_));
  if (whole) {
    const std::vector<Vec3>& x = whole_nb->reference_positions();
    std::vector<int> owner(whole->size()), near;
    std::vector<std::vector<std::uint32_t>> members(static_cast<std::size_t>(size_));
    for (std::uint32_t g = 0; g < whole->size(); ++g) {
      owner[g] = dec_.owner(x[g]);
      dec_.near(x[g], cutoff(), near);
      if (std::find(near.begin(), near.end(), owner[g]) == near.end()) near.push_back(owner[g]);
      for (int r : near)
        members[std::size_t(r)].push_back(g);
    }
    std::vector<std::int32_t> local_of(whole->size(), -1);
    for (int r = 0; r < size_; ++r) {
      Packer out(to[std::size_t(r)]);
      put_share(out, *whole, *whole_nb, members[std::size_t(r)], owner, r, local_of, gear_);
    }
  }
  const Bytes mine = std::move(all_to_all(to, comm_)[0]);
  Unpacker in(mine);
  p = Particles{};
  const auto n = in.get<std::uint64_t>();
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
  std::vector<Bytes> to(static_cast<std::size_t>(size_));
  Packer out(to[0]);
  const PairList& pl = nb.pairs;
  const WallList& wl = nb.walls;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    if (!owned_[i]) continue;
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
  }
  const std::vector<Bytes> from = all_to_all(to, comm_);
  if (!whole) return;
  // In arrival order, then sorted into the serial order.
  Particles all;
  std::vector<std::uint64_t> key;
  std::vector<Vec3> x_ref;
  std::vector<std::vector<std::pair<std::int64_t, Vec3>>> rows;
  std::vector<std::vector<std::pair<std::uint32_t, Vec3>>> wall_rows;
  std::vector<std::vector<std::uint32_t>> triangle_rows;
  for (const Bytes& b : from) {
    Unpacker in(b);
    while (!in.done()) {
      key.push_back(in.get<std::uint64_t>());
      get_particle(in, all, gear_);
      x_ref.push_back(in.get<Vec3>());
      auto& row = rows.emplace_back(in.get<std::uint32_t>());
      for (auto& [id, s] : row)
        id = in.get<std::int64_t>(), s = in.get<Vec3>();
      auto& wrow = wall_rows.emplace_back(in.get<std::uint32_t>());
      for (auto& [el, s] : wrow)
        el = in.get<std::uint32_t>(), s = in.get<Vec3>();
      auto& trow = triangle_rows.emplace_back(in.get<std::uint32_t>());
      for (std::uint32_t& t : trow)
        t = in.get<std::uint32_t>();
    }
  }
  std::vector<std::uint32_t> order(all.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key[a] != key[b] ? key[a] < key[b] : all.id[a] < all.id[b];
  });
  all.permute(order);
  std::unordered_map<std::int64_t, std::uint32_t> index;
  for (std::uint32_t k = 0; k < all.size(); ++k)
    index.emplace(all.id[k], k);
  PairList gp;
  WallList gw;
  std::vector<Vec3> gx(all.size());
  gp.row_start.assign(all.size() + 1, 0);
  gw.row_start.assign(all.size() + 1, 0);
  gw.mesh_start.assign(all.size() + 1, 0);
  for (std::uint32_t k = 0; k < all.size(); ++k) {
    gx[k] = x_ref[order[k]];
    for (const auto& [id, s] : rows[order[k]])
      gp.partner.push_back(index.at(id)), gp.spring.push_back(s);
    gp.row_start[k + 1] = std::uint32_t(gp.partner.size());
    for (const auto& [el, s] : wall_rows[order[k]])
      gw.element.push_back(el), gw.spring.push_back(s);
    gw.row_start[k + 1] = std::uint32_t(gw.element.size());
    for (std::uint32_t t : triangle_rows[order[k]])
      gw.mesh_triangle.push_back(t);
    gw.mesh_start[k + 1] = std::uint32_t(gw.mesh_triangle.size());
  }
  *whole = std::move(all);
  whole_nb->adopt(std::move(gp), std::move(gw), std::move(gx), nb.reference_body_offsets(),
                  nb.reference_body_angles(), nb.rebuilds());
}

}  // namespace demix::parallel
