// Prescribed rigid motions of bodies. Translations (static, triangle, sine):
// displacement s(t) along a direction and its exact time derivative.
// Rotation (rotate): an angle theta(t) about an axis through a centre, with an
// optional constant angular acceleration from rest. Every motion gives the
// body's pose at t and its exact velocity field (the contact law uses the
// body's true velocity at the contact point, never a finite difference).
#pragma once

#include "demix/core/vec3.hpp"
#include "demix/geometry/pose.hpp"

namespace demix {

struct Motion {
  enum class Type { kStatic, kTriangle, kSine, kRotate };
  Type type = Type::kStatic;
  Vec3 direction{1, 0, 0};  ///< unit vector (translations)
  // triangle: from s = 0 move +direction at `speed` (m/s) for `travel` (m),
  // come back at the same speed, repeat. Period 2 travel / speed.
  double speed = 0;
  double travel = 0;
  // sine: s = amplitude sin(2 pi frequency t + phase).
  double amplitude = 0;  ///< m
  double frequency = 0;  ///< Hz
  double phase = 0;      ///< rad
  // rotate: about the unit vector `axis` through `center`, right-handed, at
  // `angular_velocity`; with spin_up > 0 the body starts at rest at t = 0 and
  // accelerates uniformly to angular_velocity at t = spin_up.
  Vec3 axis{0, 0, 1};           ///< unit vector
  Vec3 center;                  ///< a point of the axis, m
  double angular_velocity = 0;  ///< rad/s
  double spin_up = 0;           ///< s

  /// Displacement along `direction` at time t (s), m; 0 for a rotation.
  double displacement(double t) const;
  /// d(displacement)/dt at time t, m/s. At a triangle's turning points the
  /// velocity of the half-period starting there is returned.
  double speed_at(double t) const;

  Vec3 offset(double t) const { return direction * displacement(t); }
  Vec3 velocity(double t) const { return direction * speed_at(t); }
  /// Largest |displacement| a translation reaches, m (0 for a rotation).
  double max_displacement() const;

  /// Rotation angle at t (rad), from the closed form: omega t without
  /// spin-up; with it, omega t^2 / (2 spin_up) until spin_up, then
  /// omega (t - spin_up / 2). Zero before t = 0 when spinning up.
  double angle(double t) const;
  /// d(angle)/dt at t, rad/s.
  double angular_speed(double t) const;

  /// Where the body is at t: a translation by offset(t), or the rotation by
  /// angle(t) about the axis. Exact at every t (no integration).
  Pose pose(double t) const;
  /// The body's velocity field at t: velocity(t) everywhere for a
  /// translation, omega(t) axis x (x - center) for a rotation.
  Twist twist(double t) const;
  /// The rigid-body velocity of the world point x at t, m/s.
  Vec3 velocity_at(double t, const Vec3& x) const { return twist(t).at(x); }

  static const char* type_name(Type t);
};

/// The largest distance any point of the box [lo, hi] (body frame) lies
/// apart when placed by `a` and by `b`, m. The difference of two poses is an
/// affine map, whose norm is convex, so the largest is at a corner.
double max_pose_distance(const Pose& a, const Pose& b, const Vec3& lo, const Vec3& hi);

}  // namespace demix
