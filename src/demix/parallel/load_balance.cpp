#include "demix/parallel/load_balance.hpp"

#include <algorithm>

namespace demix::parallel {

LoadDecision decide_load(std::span<const RankLoad> loads, std::uint64_t n_global, int me,
                         const Rebalance& rebalance) {
  const double ranks = double(loads.size());
  double most = 0.0, cost_sum = 0.0;
  int costed = 0;
  for (const RankLoad& l : loads) {
    most = std::max(most, l.particles);
    if (l.cost_s > 0.0) cost_sum += l.cost_s, ++costed;
  }
  LoadDecision d;
  const double mean = double(n_global) / ranks;
  d.particles = mean > 0.0 ? most / mean : 1.0;
  const double mean_cost = costed ? cost_sum / costed : 0.0;
  d.by_time = rebalance.by_time && mean_cost > 0.0;
  if (d.by_time) {
    double load_most = 0.0, load_sum = 0.0;
    for (const RankLoad& l : loads) {
      const double load = l.particles * (l.cost_s > 0.0 ? l.cost_s : mean_cost);
      load_most = std::max(load_most, load), load_sum += load;
    }
    d.uneven = load_sum > 0.0 ? load_most * ranks / load_sum : 1.0;
    const double mine = loads[std::size_t(me)].cost_s;
    d.weight = float((mine > 0.0 ? mine : mean_cost) / mean_cost);
  } else {
    d.uneven = d.particles;
  }
  d.cut = d.uneven > rebalance.above;
  return d;
}

}  // namespace demix::parallel
