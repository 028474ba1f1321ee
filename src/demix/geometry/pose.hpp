// Rigid-body placement of a body: its pose (rotation and translation) and its
// velocity field (a twist). A body's shapes are stored once, in the body
// frame; the pose maps them into the world at the current time.
#pragma once

#include <cmath>

#include "demix/core/vec3.hpp"

namespace demix {

/// A 3x3 matrix by rows.
struct Mat3 {
  Vec3 r0{1, 0, 0}, r1{0, 1, 0}, r2{0, 0, 1};

  constexpr Vec3 operator*(const Vec3& v) const { return {dot(r0, v), dot(r1, v), dot(r2, v)}; }
  /// The transpose times v (the inverse of a rotation).
  constexpr Vec3 transposed_times(const Vec3& v) const { return r0 * v.x + r1 * v.y + r2 * v.z; }

  /// The rotation by `angle` (rad, right-handed) about the unit vector k
  /// (Rodrigues): R = cos a I + sin a [k]x + (1 - cos a) k k^T, with
  /// 1 - cos a written 2 sin^2(a/2), accurate for small angles.
  static Mat3 rotation(const Vec3& k, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    const double h = std::sin(0.5 * angle), C = 2.0 * h * h;
    Mat3 m;
    m.r0 = {c + k.x * k.x * C, k.x * k.y * C - k.z * s, k.x * k.z * C + k.y * s};
    m.r1 = {k.y * k.x * C + k.z * s, c + k.y * k.y * C, k.y * k.z * C - k.x * s};
    m.r2 = {k.z * k.x * C - k.y * s, k.z * k.y * C + k.x * s, c + k.z * k.z * C};
    return m;
  }
};

/// Where a body is: a body-frame point x is at
///     R (x - pivot) + pivot + shift
/// in the world. A pure translation (R = I) never touches R, so that
/// translated shapes are computed exactly as before rotations existed
/// (x + shift), bit for bit.
struct Pose {
  bool rotated = false;  ///< false: R is the identity and is not applied
  Mat3 rotation;
  Vec3 pivot;  ///< a point of the rotation axis, body frame, m
  Vec3 shift;  ///< translation, m

  Vec3 to_world(const Vec3& x) const {
    return rotated ? rotation * (x - pivot) + pivot + shift : x + shift;
  }
  Vec3 to_body(const Vec3& x) const {
    return rotated ? rotation.transposed_times(x - shift - pivot) + pivot : x - shift;
  }
  /// A direction (normal) from the body frame into the world.
  Vec3 direction_to_world(const Vec3& d) const { return rotated ? rotation * d : d; }
  Vec3 direction_to_body(const Vec3& d) const { return rotated ? rotation.transposed_times(d) : d; }
};

/// The velocity field of a rigid body: v(x) = velocity + omega x (x - point)
/// at a world point x, exactly (never a difference of poses).
struct Twist {
  Vec3 velocity;  ///< velocity of `point`, m/s
  Vec3 omega;     ///< angular velocity, rad/s
  Vec3 point;     ///< world position of the point moving with `velocity`, m
  bool rotating = false;

  Vec3 at(const Vec3& x) const { return rotating ? velocity + cross(omega, x - point) : velocity; }
};

}  // namespace demix
