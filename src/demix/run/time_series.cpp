#include "demix/run/time_series.hpp"

#include <fmt/format.h>

namespace demix {

Sampler::Sampler(const WallSet& walls, PaperAnalysis* analysis) : analysis_(analysis) {
  for (std::size_t b = 0; b < walls.bodies().size(); ++b)
    if (walls.bodies()[b].motion.type != Motion::Type::kStatic) moving_.push_back(int(b));
}

std::string Sampler::header(const WallSet& walls) const {
  std::string h = "t,kinetic_energy,rotational_energy,contacts,max_relative_overlap";
  for (int b : moving_)
    h += fmt::format(",{}_displacement", walls.bodies()[std::size_t(b)].name);
  if (analysis_) h += ",Pi_x,Pi_y,Pi_z,Pi,y_small,y_large,y_all,H_PB,Y_small,Y_large,Y_all";
  return h + "\n";
}

std::string Sampler::row(const Simulation& sim, double max_overlap) {
  const Particles& p = sim.particles();
  std::string r = fmt::format("{:.12g},{:.17g},{:.17g},{},{:.17g}", sim.time(), p.kinetic_energy(),
                              p.rotational_energy(), sim.last_forces().contacts(), max_overlap);
  for (int b : moving_) {
    const Body& body = sim.walls().bodies()[std::size_t(b)];
    r += fmt::format(",{:.17g}", dot(sim.walls().body_offset(b), body.motion.direction));
  }
  if (analysis_) {
    const PaperSample s = analysis_->sample(sim.time(), p.id, p.x, p.v, p.radius);
    const auto& m = s.mixing;
    const auto& g = s.segregation;
    r += fmt::format(
        ",{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:."
        "17g}",
        m.pi_x, m.pi_y, m.pi_z, m.pi, g.y_small, g.y_large, g.y_all, g.h_pb, g.Y_small, g.Y_large,
        g.Y_all);
  }
  return r + "\n";
}

PaperAnalysisParams analysis_params(const Scenario& sc, const Derived& d) {
  PaperAnalysisParams a;
  a.box = sc.domain.size;
  const bool from_file = !sc.particles.file.empty();
  a.r_min = from_file ? d.radius_min : sc.particles.radius_min;
  a.r_max = from_file ? d.radius_max : sc.particles.radius_max;
  a.r_v = sc.analysis.averaging_radius;
  a.velocity_cell = sc.analysis.field_cell;
  a.trajectory_count = std::size_t(sc.analysis.trajectories);
  a.trajectory_seed = sc.simulation.seed;
  a.histogram_bins = std::size_t(sc.analysis.histogram_bins);
  return a;
}

}  // namespace demix
