// Prescribed rigid motions of bodies: displacement s(t) along a direction and
// its exact time derivative (the contact law uses the body's true velocity,
// never a finite difference of positions).
#pragma once

#include <string>

#include "demix/core/vec3.hpp"

namespace demix {

struct Motion {
  enum class Type { kStatic, kTriangle, kSine };
  Type type = Type::kStatic;
  Vec3 direction{1, 0, 0};  ///< unit vector
  // triangle: from s = 0 move +direction at `speed` (m/s) for `travel` (m),
  // come back at the same speed, repeat. Period 2 travel / speed.
  double speed = 0;
  double travel = 0;
  // sine: s = amplitude sin(2 pi frequency t + phase).
  double amplitude = 0;  ///< m
  double frequency = 0;  ///< Hz
  double phase = 0;      ///< rad

  /// Displacement along `direction` at time t (s), m.
  double displacement(double t) const;
  /// d(displacement)/dt at time t, m/s. At a triangle's turning points the
  /// velocity of the half-period starting there is returned.
  double speed_at(double t) const;

  Vec3 offset(double t) const { return direction * displacement(t); }
  Vec3 velocity(double t) const { return direction * speed_at(t); }
  /// Largest |displacement| the motion reaches, m.
  double max_displacement() const;
  static const char* type_name(Type t);
};

}  // namespace demix
