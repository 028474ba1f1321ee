// CSV files of the analysis (the Fig. 2 b, 3 and 4 data). Each file is written
// to "<name>.tmp" and renamed over the final name only when complete, so a
// crash never leaves a truncated file under the final name. Any I/O failure
// throws demix::RunError naming the file. Column layouts: docs/analysis.md.
#pragma once

#include <filesystem>
#include <string_view>

#include "demix/analysis/histogram.hpp"
#include "demix/analysis/trajectories.hpp"
#include "demix/analysis/velocity_field.hpp"

namespace demix {

/// One plane's field: columns `a,b,va,vb,count,va_cg,vb_cg,va_t,vb_t,occupancy`
/// named after the plane (e.g. `x,y,vx,vy,count,vx_cg,vy_cg,vx_t,vy_t,occupancy`),
/// one row per cell, the first axis varying slowest. Cell centres in m; the
/// conditional mean velocity, m/s (0 for an empty cell); count = number of
/// particle-samples in the cell; the coarse-grained velocity Σ m v / Σ m (0
/// for an empty cell) and the time mean (an empty cell at rest), m/s; the
/// fraction of the samples in which the cell held a centre.
void write_velocity_field_csv(const VelocityFieldAccumulator& acc, FieldPlane plane,
                              const std::filesystem::path& path);

/// The three planes into `dir`: velocity_field_xy.csv, velocity_field_xz.csv,
/// velocity_field_yz.csv.
void write_velocity_fields_csv(const VelocityFieldAccumulator& acc,
                               const std::filesystem::path& dir);

/// `t,id,x,y,z` (s, -, m, m, m), one row per recorded position.
void write_trajectories_csv(const TrajectoryRecorder& rec, const std::filesystem::path& path);

/// `r_lo,r_hi,count` (m, m, -), one row per bin.
void write_radius_histogram_csv(const RadiusHistogram& hist, const std::filesystem::path& path);

}  // namespace demix
