#include "demix/geometry/motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace demix {

namespace {
// Phase within a triangle period, in [0, period).
double triangle_phase(const Motion& m, double t) {
  const double period = 2.0 * m.travel / m.speed;
  double ph = std::fmod(t, period);
  if (ph < 0) ph += period;
  return ph;
}
}  // namespace

double Motion::displacement(double t) const {
  switch (type) {
    case Type::kStatic:
    case Type::kRotate:
      return 0.0;
    case Type::kTriangle: {
      const double half = travel / speed;
      const double ph = triangle_phase(*this, t);
      return ph < half ? speed * ph : travel - speed * (ph - half);
    }
    case Type::kSine:
      return amplitude * std::sin(2.0 * std::numbers::pi * frequency * t + phase);
  }
  return 0.0;
}

double Motion::speed_at(double t) const {
  switch (type) {
    case Type::kStatic:
    case Type::kRotate:
      return 0.0;
    case Type::kTriangle:
      return triangle_phase(*this, t) < travel / speed ? speed : -speed;
    case Type::kSine: {
      const double omega = 2.0 * std::numbers::pi * frequency;
      return amplitude * omega * std::cos(omega * t + phase);
    }
  }
  return 0.0;
}

double Motion::max_displacement() const {
  switch (type) {
    case Type::kStatic:
    case Type::kRotate:
      return 0.0;
    case Type::kTriangle:
      return travel;
    case Type::kSine:
      return std::abs(amplitude);
  }
  return 0.0;
}

double Motion::angle(double t) const {
  if (type != Type::kRotate) return 0.0;
  if (!(spin_up > 0.0)) return angular_velocity * t;
  if (t <= 0.0) return 0.0;
  if (t < spin_up) return angular_velocity * t * t / (2.0 * spin_up);
  return angular_velocity * (t - 0.5 * spin_up);
}

double Motion::angular_speed(double t) const {
  if (type != Type::kRotate) return 0.0;
  if (!(spin_up > 0.0)) return angular_velocity;
  if (t <= 0.0) return 0.0;
  if (t < spin_up) return angular_velocity * t / spin_up;
  return angular_velocity;
}

Pose Motion::pose(double t) const {
  Pose p;
  if (type != Type::kRotate) {
    p.shift = offset(t);
    return p;
  }
  p.rotated = true;
  p.rotation = Mat3::rotation(axis, angle(t));
  p.pivot = center;
  return p;
}

Twist Motion::twist(double t) const {
  Twist w;
  if (type != Type::kRotate) {
    w.velocity = velocity(t);
    return w;
  }
  w.rotating = true;
  w.omega = axis * angular_speed(t);
  w.point = center;  // on the axis: it does not move
  return w;
}

const char* Motion::type_name(Type t) {
  switch (t) {
    case Type::kStatic:
      return "static";
    case Type::kTriangle:
      return "triangle";
    case Type::kSine:
      return "sine";
    case Type::kRotate:
      return "rotate";
  }
  return "?";
}

double max_pose_distance(const Pose& a, const Pose& b, const Vec3& lo, const Vec3& hi) {
  double d = 0.0;
  for (int k = 0; k < 8; ++k) {
    const Vec3 x{k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z};
    d = std::max(d, norm(a.to_world(x) - b.to_world(x)));
  }
  return d;
}

}  // namespace demix
