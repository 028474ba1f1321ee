// When the ranks' subdomains are cut anew, and how heavy each rank's
// particles are in the new cuts: a pure function of what every rank gathers
// at a list rebuild, so that all ranks take the same decision (share.cpp).
#pragma once

#include <cstdint>
#include <span>

namespace demix::parallel {

/// When the subdomains are cut anew, at a list rebuild: where the ranks'
/// loads are uneven, max/mean above `above`. A rank's load is either its
/// measured compute time since the last rebuild (its steps' time without its
/// waits for the others, averaged over the rebuilds with the previous
/// estimate), which the new cuts then balance, each particle weighing its
/// rank's time per particle; or the particles it owns. The results are the
/// same bits for any cuts.
struct Rebalance {
  double above = 1.03;
  bool by_time = true;
};

/// One rank's part of the gathered numbers.
struct RankLoad {
  double particles = 0.0;  ///< owned
  double cost_s = 0.0;     ///< time per owned particle and step, s; 0: no estimate yet
};

struct LoadDecision {
  double particles = 1.0;  ///< max/mean owned particles
  double uneven = 1.0;     ///< max/mean load, the figure compared with Rebalance::above
  bool by_time = false;    ///< the loads (and the new cuts' weights) are times
  bool cut = false;        ///< uneven > Rebalance::above: cut anew
  float weight = 1.0f;     ///< by time: rank `me`'s time per particle / the mean
};

/// The decision from every rank's load (`loads[r]` for rank r) and the
/// number of particles in all. A rank without a time estimate yet (it owned
/// nothing) counts at the mean time per particle; before any rank has one,
/// the particles decide.
LoadDecision decide_load(std::span<const RankLoad> loads, std::uint64_t n_global, int me,
                         const Rebalance& rebalance);

}  // namespace demix::parallel
