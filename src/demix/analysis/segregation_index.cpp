#include "demix/analysis/segregation_index.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace demix {

ComSegregation com_segregation(std::span<const Vec3> x, std::span<const double> radius,
                               const SizeClasses& classes, double bed_height) {
  if (x.size() != radius.size())
    throw std::invalid_argument("com_segregation: " + std::to_string(x.size()) + " positions but " +
                                std::to_string(radius.size()) + " radii");
  ComSegregation s;
  if (!classes.defined() || !(bed_height > 0.0)) return s;
  double m_all = 0.0, m_small = 0.0, m_large = 0.0;
  Vec3 sum_small{}, sum_large{};
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = radius[i], m = r * r * r;
    m_all += m;
    if (classes.is_small(r)) {
      m_small += m;
      sum_small += x[i] * m;
    }
    if (classes.is_large(r)) {
      m_large += m;
      sum_large += x[i] * m;
    }
  }
  if (!(m_small > 0.0) || !(m_large > 0.0)) return s;
  s.com_small = sum_small * (1.0 / m_small);
  s.com_large = sum_large * (1.0 / m_large);
  s.length = bed_height * (1.0 - 0.5 * (m_small + m_large) / m_all);
  s.s_y = (s.com_large.y - s.com_small.y) / s.length;
  s.s_com = norm(s.com_large - s.com_small) / s.length;
  return s;
}

}  // namespace demix
