#include "demix/scenario/scenario_json.hpp"

namespace demix {

namespace {
Json numbers(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v)
    a.push_back(x);
  return a;
}
}  // namespace

Json scenario_json(const Scenario& sc) {
  Json j = Json::object();
  j["file"] = sc.file;
  {
    Json& s = j["simulation"];
    s["duration"] = sc.simulation.duration;
    s["dt"] = sc.simulation.dt ? Json(*sc.simulation.dt) : Json("auto");
    s["force_dt"] = sc.simulation.force_dt;
    s["max_overlap"] = sc.simulation.max_overlap;
    s["integrator"] = sc.simulation.integrator == IntegratorKind::kGear6 ? "gear6" : "verlet";
    s["seed"] = sc.simulation.seed;
    s["gravity"] = sc.simulation.gravity;
  }
  {
    Json& s = j["domain"];
    s["size"] = sc.domain.size;
    Json walls = Json::array();
    static constexpr const char* kFaces[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
    for (int f = 0; f < 6; ++f)
      if (sc.domain.walls[f]) walls.push_back(kFaces[f]);
    s["walls"] = walls;
  }
  {
    Json& s = j["material"];
    const auto& m = sc.material;
    s["density"] = m.density;
    s["youngs_modulus"] = m.youngs_modulus;
    s["poisson_ratio"] = m.poisson_ratio;
    s["friction"] = m.friction;
    s["restitution"] = m.restitution ? Json(*m.restitution) : Json();
    s["gamma_n"] = m.gamma_n ? Json(*m.gamma_n) : Json();
    s["gamma_t"] = m.gamma_t ? Json(*m.gamma_t) : Json();
  }
  {
    Json& s = j["contact"];
    const auto& c = sc.contact;
    s["model"] = c.model;
    if (c.model == "hertz_mindlin") {
      s["impact_velocity"] = c.impact_velocity ? Json(*c.impact_velocity) : Json();
      s["tangential_damping"] = c.tangential_damping;
    } else if (c.model == "hooke") {
      s["k_n"] = c.k_n;
      s["k_t"] = c.k_t;
      s["gamma_n"] = c.gamma_n;
      s["gamma_t"] = c.gamma_t;
    }
  }
  j["neighbor"]["skin"] = sc.neighbor.skin;
  {
    Json& s = j["particles"];
    const auto& p = sc.particles;
    if (p.file.empty()) {
      s["count"] = p.count;
      s["distribution"] = p.distribution;
      s["radius_min"] = p.radius_min;
      s["radius_max"] = p.radius_max;
    } else {
      s["file"] = p.file;
    }
  }
  {
    Json bodies = Json::array();
    for (const Body& b : sc.bodies) {
      Json jb = Json::object();
      jb["name"] = b.name;
      Json rects = Json::array();
      for (const Rectangle& r : b.rectangles) {
        Json jr = Json::object();
        jr["origin"] = r.origin;
        jr["u"] = r.u;
        jr["v"] = r.v;
        rects.push_back(jr);
      }
      jb["rectangles"] = rects;
      Json& m = jb["motion"];
      m["type"] = Motion::type_name(b.motion.type);
      if (b.motion.type != Motion::Type::kStatic) m["direction"] = b.motion.direction;
      if (b.motion.type == Motion::Type::kTriangle) {
        m["speed"] = b.motion.speed;
        m["travel"] = b.motion.travel;
      } else if (b.motion.type == Motion::Type::kSine) {
        m["amplitude"] = b.motion.amplitude;
        m["frequency"] = b.motion.frequency;
        m["phase"] = b.motion.phase;
      }
      bodies.push_back(jb);
    }
    j["bodies"] = bodies;
  }
  {
    Json& s = j["preparation"];
    const auto& p = sc.preparation;
    s["settle"] = p.settle;
    s["min_time"] = p.min_time;
    s["max_time"] = p.max_time;
    s["kinetic_energy"] = p.kinetic_energy;
    s["check_interval"] = p.check_interval;
  }
  {
    Json& s = j["analysis"];
    const auto& a = sc.analysis;
    s["enabled"] = a.enabled;
    s["averaging_radius"] = a.averaging_radius;
    s["field_cell"] = a.field_cell;
    s["histogram_bins"] = a.histogram_bins;
    s["trajectories"] = a.trajectories;
    s["lacey_cell"] = a.lacey_cell ? Json(*a.lacey_cell) : Json("auto");
    s["lacey_min_particles"] = a.lacey_min_particles;
  }
  {
    Json& s = j["output"];
    s["dir"] = sc.output.dir;
    s["sample_interval"] = sc.output.sample_interval;
    s["snapshots"] = numbers(sc.output.snapshots);
    s["vtk_interval"] = sc.output.vtk_interval;
    s["checkpoint_interval"] = sc.output.checkpoint_interval;
  }
  return j;
}

Json derived_json(const Derived& d) {
  Json j = Json::object();
  j["contact_time"] = d.contact_time;
  j["dt"] = d.dt;
  j["steps"] = d.steps;
  j["sample_every"] = d.sample_every;
  j["k_n"] = d.k_n;
  j["k_t"] = d.k_t;
  j["gamma_n"] = d.gamma_n;
  j["gamma_t"] = d.gamma_t;
  j["restitution"] = d.restitution;
  j["damping_rate"] = d.damping_rate;
  j["damping_limit"] = d.damping_limit;
  j["reference_radius"] = d.reference_radius;
  j["particle_count"] = std::uint64_t(d.particle_count);
  j["radius_min"] = d.radius_min;
  j["radius_max"] = d.radius_max;
  j["memory_bytes_estimate"] = std::uint64_t(d.memory_bytes);
  Json& law = j["law"];
  law["model"] = contact::law_name(d.law);
  for (const LawValue& v : d.law_values)
    law[v.name] = v.value;
  j["time_scale"] = d.time_scale;
  j["time_scale_name"] = d.time_scale_name;
  j["time_scale_auto_steps"] = d.auto_steps;
  return j;
}

}  // namespace demix
