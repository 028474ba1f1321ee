// The decomposition of space into subdomains, one per rank: Zoltan's
// recursive coordinate bisection (RCB) over the particles' positions, so
// that each subdomain holds about as many particles (or as much of their
// weight) whatever part of the box the material fills. Subdomains are boxes
// (the cuts are planes); a point belongs to exactly one.
#pragma once

#include <mpi.h>

#include <vector>

#include "demix/core/vec3.hpp"

struct Zoltan_Struct;

namespace demix::parallel {

/// How near a subdomain a particle of radius r is one of its rank's ghosts
/// (m): an owned particle i lists it within r_i + r + skin, r_i <= r_max.
inline double ghost_reach(double r, double r_max, double skin) {
  return r + r_max + skin;
}

class Decomposition {
 public:
  /// `parts` subdomains over the processes of comm (all call balance()).
  Decomposition(MPI_Comm comm, int parts);
  ~Decomposition();
  Decomposition(const Decomposition&) = delete;
  Decomposition& operator=(const Decomposition&) = delete;

  /// New cuts that balance the number of points (each process passes its
  /// own; collective), or their total weight if `weights` (one per point,
  /// > 0) is given: by every process or by none.
  void balance(const std::vector<Vec3>& points, const std::vector<float>* weights = nullptr);
  /// The subdomain (rank) holding x.
  int owner(const Vec3& x) const;
  /// The subdomains within `reach` (m) of x along each axis (the box of
  /// half-width reach around x), its own included; into `out`.
  void near(const Vec3& x, double reach, std::vector<int>& out) const;
  int parts() const { return parts_; }
  /// The box of subdomain `part` (unbounded sides at +-DBL_MAX).
  void box(int part, Vec3& lo, Vec3& hi) const;

 private:
  Zoltan_Struct* zz_ = nullptr;
  int parts_;
  mutable std::vector<int> procs_, found_;
};

}  // namespace demix::parallel
