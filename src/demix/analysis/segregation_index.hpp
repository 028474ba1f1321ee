// A segregation index from the centres of mass of the "small" and "large"
// classes: their distance, normalised by the distance that full vertical
// segregation would give. See docs/analysis.md ("Segregation index").
//
//   R_c  = Σ_{i in c} m_i x_i / Σ_{i in c} m_i   for c = small, large (m ∝ r³)
//   f_c  = Σ_{i in c} m_i / Σ_i m_i               the class's share of the mass
//   L    = H (1 − (f_small + f_large) / 2)        the distance of the two centres
//                                                 when the small class fills the
//                                                 bottom of a bed of height H and
//                                                 the large class its top
//   S_y  = (Y_large − Y_small) / L                vertical, signed: 1 the large
//                                                 on top, −1 the reverse, 0 mixed
//   S_com = |R_large − R_small| / L               the whole distance, ≥ 0
//
// Read-only over the particle arrays; one density (m ∝ r³, as in every demix
// scenario).
#pragma once

#include <limits>
#include <span>

#include "demix/analysis/size_classes.hpp"
#include "demix/core/vec3.hpp"

namespace demix {

struct ComSegregation {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double s_y = kNaN;    ///< S_y; NaN without two non-empty classes or a bed height
  double s_com = kNaN;  ///< S_com; NaN likewise
  Vec3 com_small{kNaN, kNaN, kNaN}, com_large{kNaN, kNaN, kNaN};  ///< R_small, R_large, m
  double length = kNaN;                                           ///< L, m
};

/// The index of particles at x with these radii (same length, else
/// std::invalid_argument); bed_height H in m (the run's H_PB).
ComSegregation com_segregation(std::span<const Vec3> x, std::span<const double> radius,
                               const SizeClasses& classes, double bed_height);

}  // namespace demix
