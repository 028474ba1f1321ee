#include "demix/particles/particles.hpp"

#include <algorithm>
#include <numbers>
#include <numeric>

#include <omp.h>

namespace demix {

void Particles::add(std::int64_t id_, double radius_, double density, const Vec3& x_,
                    const Vec3& v_, const Vec3& w_) {
  const double m = 4.0 / 3.0 * std::numbers::pi * radius_ * radius_ * radius_ * density;
  const double inertia = 0.4 * m * radius_ * radius_;
  id.push_back(id_);
  radius.push_back(radius_);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / inertia);
  x.push_back(x_);
  v.push_back(v_);
  w.push_back(w_);
  force.push_back({});
  torque.push_back({});
  // Gear derivatives (when allocated) start at zero: a particle added at rest.
  for (auto& d : x_deriv)
    if (!d.empty()) d.emplace_back();
  for (auto& d : w_deriv)
    if (!d.empty()) d.emplace_back();
}

void Particles::permute(const std::vector<std::uint32_t>& new_to_old) {
  for_each_field([&](std::string_view, auto& field) {
    if (field.empty()) return;
    using Field = std::remove_reference_t<decltype(field)>;
    Field reordered(field.size());
    for (std::size_t k = 0; k < new_to_old.size(); ++k)
      reordered[k] = field[new_to_old[k]];
    field.swap(reordered);
  });
}

void Particles::permute(const std::vector<std::uint32_t>& new_to_old, PermuteScratch& scratch) {
  // The non-empty fields, by element type.
  std::vector<std::vector<std::int64_t>*> i64;
  std::vector<std::vector<double>*> f64;
  std::vector<std::vector<Vec3>*> v3;
  for_each_field([&](std::string_view, auto& field) {
    using T = typename std::remove_reference_t<decltype(field)>::value_type;
    if (field.empty()) return;
    if constexpr (std::is_same_v<T, std::int64_t>)
      i64.push_back(&field);
    else if constexpr (std::is_same_v<T, double>)
      f64.push_back(&field);
    else
      v3.push_back(&field);
  });
  const std::size_t n = new_to_old.size();
  const auto reorder = [&](auto& field, auto& spare) {
    spare.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      spare[k] = field[new_to_old[k]];
    field.swap(spare);  // the spare now holds the old order, for the next field
  };
  const std::size_t fields = i64.size() + f64.size() + v3.size();
  scratch.threads.resize(std::size_t(omp_get_max_threads()));
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t f = 0; f < fields; ++f) {
    PermuteScratch::Spares& s = scratch.threads[std::size_t(omp_get_thread_num())];
    if (f < v3.size())
      reorder(*v3[f], s.v3);
    else if (f < v3.size() + f64.size())
      reorder(*f64[f - v3.size()], s.f64);
    else
      reorder(*i64[f - v3.size() - f64.size()], s.i64);
  }
}

std::size_t Particles::memory_bytes() {
  std::size_t bytes = 0;
  for_each_field([&](std::string_view, auto& field) {
    bytes +=
        field.capacity() * sizeof(typename std::remove_reference_t<decltype(field)>::value_type);
  });
  return bytes;
}

void Particles::set_gear_storage(bool enabled) {
  const std::size_t n = enabled ? size() : 0;
  for (auto& d : x_deriv)
    d.assign(n, Vec3{});
  for (auto& d : w_deriv)
    d.assign(n, Vec3{});
}

std::vector<std::uint32_t> Particles::order_by_id() const {
  std::vector<std::uint32_t> order(size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return id[a] < id[b]; });
  return order;
}

double Particles::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < size(); ++i)
    e += 0.5 * mass[i] * norm2(v[i]);
  return e;
}

double Particles::rotational_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < size(); ++i)
    e += 0.5 * norm2(w[i]) / inv_inertia[i];
  return e;
}

}  // namespace demix
