#include "demix/run/blow_up.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "demix/core/error.hpp"

namespace demix {

void BlowUpGuard::fail(const std::string& what) const {
  throw RunError(
      fmt::format("blow-up at t = {:.6g} s: {}. Likely causes: a time step too large for the "
                  "stiffness (try dt = \"auto\"), or a particle trapped by a moving body.{}",
                  sim_.time(), what, checkpoints_.kept_note()),
      kExitBlowUp);
}

void BlowUpGuard::check() const {
  const Particles& p = sim_.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!is_finite(p.x[i]) || !is_finite(p.v[i]) || !is_finite(p.w[i]))
      fail(fmt::format("particle {} has a non-finite position or velocity", p.id[i]));
  const double seen = sim_.last_forces().max_relative_overlap;
  if (seen > max_overlap_)
    fail(
        fmt::format("a contact overlapped by {:.0f} % of a radius (limit {:g} %, "
                    "simulation.max_overlap); now {}",
                    100.0 * seen, 100.0 * max_overlap_, culprit()));
}

std::string BlowUpGuard::culprit() const {
  // Rare path: serial scans. The force pass saw the state before the
  // integrator's correction: report the deepest contact now, or the fastest
  // particle when nothing touches any more.
  const Particles& p = sim_.particles();
  double deepest = 0.0;
  std::string who;
  const PairList& pl = sim_.neighbors().pairs;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e) {
      const std::uint32_t j = pl.partner[e];
      const double r = std::min(p.radius[i], p.radius[j]);
      const double h = (p.radius[i] + p.radius[j] - norm(p.x[i] - p.x[j])) / r;
      if (h > deepest)
        deepest = h,
        who = fmt::format("particles {} and {} overlap by {:.0f} % of the smaller radius", p.id[i],
                          p.id[j], 100.0 * h);
    }
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for_each_wall_entry(p, i, sim_.neighbors().walls, sim_.walls(),
                        [&](std::uint32_t, const WallHit&, double h, bool accepted) {
                          if (accepted && h / p.radius[i] > deepest)
                            deepest = h / p.radius[i],
                            who =
                                fmt::format("particle {} overlaps a wall by {:.0f} % of its radius",
                                            p.id[i], 100.0 * h / p.radius[i]);
                        });
  if (!who.empty()) return who;
  std::size_t fastest = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (norm2(p.v[i]) > norm2(p.v[fastest])) fastest = i;
  return fmt::format("particle {} moves at {:.3g} m/s", p.id[fastest], norm(p.v[fastest]));
}

}  // namespace demix
