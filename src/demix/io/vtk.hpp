// ParaView output: VTK XML files, binary appended data (raw encoding).
//
//   particles  .vtu  unstructured grid, one vertex cell per sphere; point data
//                    radius (m), id, velocity (m/s), angular_velocity (rad/s),
//                    force (N); field data TimeValue (s). Rows sorted by id.
//   bodies     .vtp  poly data, one quad per body rectangle and one triangle
//                    per mesh triangle, at the body's current pose; cell data
//                    body (index) and velocity (m/s, the body's at the
//                    polygon's centroid). When a body is a mesh or rotates,
//                    field data also give each body's pose: body_rotation
//                    (R by rows), body_pivot, body_shift (m), with
//                    x_world = R (x_body - pivot) + pivot + shift.
//   collection .pvd  every moment written so far, particles as part 0 and
//                    bodies as part 1, so ParaView opens the time series at once
//                    (render the particles with a Sphere glyph scaled by radius,
//                    scale factor 2, or the Point Gaussian representation).
//
// Writers are read-only operations on the state; every file is written
// atomically, and the collection is rewritten as the run goes, so that an
// interrupted run leaves a collection that opens (missing at most its last
// 63 moments).
#pragma once

#include <string>
#include <vector>

#include "demix/geometry/walls.hpp"
#include "demix/particles/particles.hpp"

namespace demix {

/// The bytes of a .vtu file of the particles at time t (s).
std::string particles_vtu(const Particles& p, double time);

/// The bytes of a .vtp file of the bodies' rectangles at the walls' current
/// time (WallSet::set_time), labelled with time t (s).
std::string bodies_vtp(const WallSet& walls, double time);

/// One moment of a collection: its time (s) and its files, relative to the
/// collection's folder.
struct VtkMoment {
  double time = 0;
  std::string particles_file;
  std::string bodies_file;  ///< "" when there are no bodies
};

/// The text of a .pvd collection of these moments.
std::string vtk_collection(const std::vector<VtkMoment>& moments);

/// A run's ParaView series: dir/vtk/particles_<k>.vtu, dir/vtk/bodies_<k>.vtp
/// and the collection dir/paraview.pvd.
class VtkSeries {
 public:
  explicit VtkSeries(std::string dir);
  /// Writes the particles and bodies as they are now, at time t (s). The
  /// collection is rewritten for each of the first 64 moments, then every
  /// 64th (its cost grows with its length), and by finish().
  /// Throws RunError if a file cannot be written.
  void write(const Particles& p, const WallSet& walls, double time);
  /// Writes the complete collection.
  void finish();
  const std::vector<VtkMoment>& moments() const { return moments_; }
  /// For checkpoints: continues the series of a resumed run.
  void restore(std::vector<VtkMoment> moments) { moments_ = std::move(moments); }
  std::string collection_path() const;

 private:
  std::string dir_;
  std::vector<VtkMoment> moments_;
};

}  // namespace demix
