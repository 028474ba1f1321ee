// The tangential step shared by the laws with a Cundall-Strack spring
// (paper, hertz_mindlin): a trial force from the spring and the tangential
// damping, capped by Coulomb's limit, the spring shortened while sliding.
#pragma once

#include <cmath>

#include "demix/core/vec3.hpp"

namespace demix::contact {

/// Tangential force on i (N) for the trial force `trial` = damping + spring
/// force (N, pointing against the force), spring stiffness k_spring (N/m) and
/// Coulomb limit `limit` = mu |F_n| (N). While sliding the spring is shortened
/// so that its force alone equals the limit (Cundall & Strack 1979).
inline Vec3 coulomb_cap(const Vec3& trial, double k_spring, double limit, Vec3& spring,
                        bool& sliding) {
  const double trial_len = norm(trial);
  if (trial_len <= limit) return -trial;
  sliding = true;
  const double spring_force = k_spring * norm(spring);
  if (spring_force > limit) spring *= limit / spring_force;
  return trial_len > 0.0 ? trial * (-limit / trial_len) : Vec3{};
}

}  // namespace demix::contact
