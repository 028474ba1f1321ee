#include "demix/analysis/csv_output.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>

#include "demix/core/error.hpp"
#include "demix/io/atomic_file.hpp"
#include "demix/io/piece_writer.hpp"

namespace demix {

void write_velocity_field_csv(const VelocityFieldAccumulator& acc, FieldPlane plane,
                              const std::filesystem::path& path) {
  static constexpr const char* kAxis[3] = {"x", "y", "z"};
  const auto axes = plane_axes(plane);
  const PlaneField& f = acc.field(plane);
  write_file_atomically(path.string(), [&](const PieceSink& put) {
    PieceWriter out(put);
    out.print("{0},{1},v{0},v{1},count,v{0}_cg,v{1}_cg,v{0}_t,v{1}_t,occupancy\n", kAxis[axes[0]],
              kAxis[axes[1]]);
    const double samples = static_cast<double>(acc.samples);
    for (std::size_t a = 0; a < f.n_a; ++a) {
      for (std::size_t b = 0; b < f.n_b; ++b) {
        const std::size_t k = f.index(a, b);
        const auto m = f.mean(a, b);
        const auto cg = f.coarse_grained(a, b);
        const auto tm = f.time_mean(a, b, acc.samples);
        const double occupancy =
            acc.samples > 0 ? static_cast<double>(f.occupied[k]) / samples : 0.0;
        out.print("{:.17g},{:.17g},{:.17g},{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n",
                  acc.cell_centre(a), acc.cell_centre(b), m[0], m[1], f.count[k], cg[0], cg[1],
                  tm[0], tm[1], occupancy);
      }
    }
    out.flush();
  });
}

void write_velocity_fields_csv(const VelocityFieldAccumulator& acc,
                               const std::filesystem::path& dir) {
  write_velocity_field_csv(acc, FieldPlane::kXY, dir / "velocity_field_xy.csv");
  write_velocity_field_csv(acc, FieldPlane::kXZ, dir / "velocity_field_xz.csv");
  write_velocity_field_csv(acc, FieldPlane::kYZ, dir / "velocity_field_yz.csv");
}

void write_trajectories_csv(const TrajectoryRecorder& rec, const std::filesystem::path& path) {
  write_file_atomically(path.string(), [&](const PieceSink& put) {
    PieceWriter out(put);
    out.print("t,id,x,y,z\n");
    for (const TrajectoryRow& r : rec.rows)
      out.print("{:.17g},{},{:.17g},{:.17g},{:.17g}\n", r.t, r.id, r.x.x, r.x.y, r.x.z);
    out.flush();
  });
}

void write_radius_histogram_csv(const RadiusHistogram& hist, const std::filesystem::path& path) {
  fmt::memory_buffer buf;
  auto out = std::back_inserter(buf);
  fmt::format_to(out, "r_lo,r_hi,count\n");
  for (std::size_t k = 0; k < hist.counts.size(); ++k)
    fmt::format_to(out, "{:.17g},{:.17g},{}\n", hist.edge(k), hist.edge(k + 1), hist.counts[k]);
  write_file_atomically(path.string(), std::string_view(buf.data(), buf.size()));
}

}  // namespace demix
