#include "demix/geometry/motion.hpp"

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
      return 0.0;
    case Type::kTriangle:
      return travel;
    case Type::kSine:
      return std::abs(amplitude);
  }
  return 0.0;
}

const char* Motion::type_name(Type t) {
  switch (t) {
    case Type::kStatic:
      return "static";
    case Type::kTriangle:
      return "triangle";
    case Type::kSine:
      return "sine";
  }
  return "?";
}

}  // namespace demix
