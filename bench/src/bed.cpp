#include "bed.hpp"

#include "demix/io/particle_csv.hpp"
#include "demix/scenario/setup.hpp"
#include "demix/scenario/toml_reader.hpp"

namespace demix::bench {

std::string bench_dir() {
  return DEMIX_BENCH_DIR;
}

Scenario peers_scenario(int tiles_x, int tiles_z) {
  Scenario sc = read_scenario_file(bench_dir() + "/paper_peers.toml");
  sc.domain.size.x *= tiles_x;
  sc.domain.size.z *= tiles_z;
  // The bar spans the whole box in z.
  for (Body& b : sc.bodies)
    for (Rectangle& r : b.rectangles)
      r.v.z *= double(tiles_z);
  return sc;
}

Particles settled_bed(int tiles_x, int tiles_z) {
  const Scenario sc = peers_scenario();
  const Particles one =
      read_particle_csv(bench_dir() + "/data/settled_peers.csv", sc.material.density);
  const double lx = sc.domain.size.x, lz = sc.domain.size.z;
  Particles p;
  std::int64_t id = 0;
  for (int a = 0; a < tiles_x; ++a)
    for (int b = 0; b < tiles_z; ++b)
      for (std::size_t i = 0; i < one.size(); ++i) {
        Vec3 x = one.x[i], v = one.v[i], w = one.w[i];
        if (a % 2) x.x = lx - x.x, v.x = -v.x, w.y = -w.y, w.z = -w.z;
        if (b % 2) x.z = lz - x.z, v.z = -v.z, w.x = -w.x, w.y = -w.y;
        x.x += a * lx;
        x.z += b * lz;
        p.add(++id, one.radius[i], sc.material.density, x, v, w);
      }
  return p;
}

Simulation settled_simulation(int tiles_x, int tiles_z) {
  const Scenario sc = peers_scenario(tiles_x, tiles_z);
  Particles p = settled_bed(tiles_x, tiles_z);
  const Derived d = derive(sc, p);
  Simulation sim(std::move(p), make_walls(sc), make_config(sc, d));
  sim.freeze_bodies(false);
  sim.reset_clock(0.0);
  return sim;
}

}  // namespace demix::bench
