#include "demix/scenario/scenario_json.hpp"

#include <fmt/format.h>

namespace demix {

namespace {

using schema::Key;

/// Writes the keys a description shows it, under the section being written.
class Echo : public schema::IgnoreChecks {
 public:
  explicit Echo(Json& out) : out_(&out) {}

  void key(const double& f, const Key& k) { put(k, f); }
  void key(const std::optional<double>& f, const Key& k) {
    if (f) put(k, *f);
  }
  void key(const std::int64_t& f, const Key& k) { put(k, f); }
  void key(const int& f, const Key& k) { put(k, f); }
  void key(const std::uint64_t& f, const Key& k) { put(k, f); }
  void key(const bool& f, const Key& k) { put(k, f); }
  void key(const std::string& f, const Key& k) { put(k, f); }
  void key(const Vec3& f, const Key& k) { put(k, f); }
  void key(const std::array<Vec3, 2>& f, const Key& k) {
    Json a = Json::array();
    a.push_back(f[0]);
    a.push_back(f[1]);
    put(k, std::move(a));
  }
  void key(const std::vector<double>& f, const Key& k) {
    Json a = Json::array();
    for (double x : f)
      a.push_back(x);
    put(k, std::move(a));
  }
  void path(const std::string& f, const Key& k) { put(k, f); }
  template <class E, class Options>
  void choice(const E& f, const Key& k, const Options& options) {
    for (const auto& o : options)
      if (o.value == f) put(k, std::string(o.name));
  }
  void number_or_auto(const std::optional<double>& f, const Key& k) {
    put(k, f ? Json(*f) : Json("auto"));
  }
  void faces(const std::array<bool, 6>& f, const Key& k) {
    static constexpr const char* kFaces[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
    Json a = Json::array();
    for (std::size_t i = 0; i < 6; ++i)
      if (f[i]) a.push_back(kFaces[i]);
    put(k, std::move(a));
  }
  template <class F>
  void table(const Key& k, F&& describe) {
    if (!k.used) return;
    Json sub = Json::object();
    Echo e(sub);
    describe(e);
    put(k, std::move(sub));
  }
  template <class T, class F>
  void tables(const std::vector<T>& items, const schema::TableArray& a, F&& describe) {
    if (!a.key.used) return;
    Json arr = Json::array();
    for (std::size_t k = 0; k < items.size(); ++k) {
      Json sub = Json::object();
      Echo e(sub);
      describe(e, items[k], k);
      arr.push_back(std::move(sub));
    }
    if (!items.empty() || a.key.required) put(a.key, std::move(arr));
  }
  void law(const contact::LawSettings& law, const Key& k) { put(k, contact::law_name(law)); }
  void law_keys(const contact::LawSettings& law, std::string_view section) {
    section_ = section;
    std::visit([&](const auto& s) { std::decay_t<decltype(s)>::describe(*this, s); }, law);
    section_ = {};
  }
  template <class F>
  void section(std::string_view name, F&& describe) {
    if (name == section_) describe(*this);
  }

 private:
  void put(const Key& k, Json value) {
    if (k.used) (*out_)[std::string(k.name)] = std::move(value);
  }

  Json* out_;
  std::string_view section_;
};

}  // namespace

Json scenario_json(const Scenario& sc) {
  Json j = Json::object();
  Echo e(j);
  Scenario::describe(e, sc);
  return j;
}

Json derived_json(const Derived& d) {
  Json j = Json::object();
  j["contact_time"] = d.contact_time;
  j["dt"] = d.dt;
  j["steps"] = d.steps;
  j["sample_every"] = d.sample_every;
  j["restitution"] = d.restitution;
  j["damping_rate"] = d.damping_rate;
  j["damping_limit"] = d.damping_limit;
  j["reference_radius"] = d.reference_radius;
  j["particle_count"] = std::uint64_t(d.particle_count);
  j["radius_min"] = d.radius_min;
  j["radius_max"] = d.radius_max;
  j["memory_bytes_estimate"] = std::uint64_t(d.memory_bytes);
  Json& law = j["law"];
  law["model"] = contact::law_name(d.law);
  for (const LawValue& v : d.law_values)
    law[v.name] = v.value;
  Json& units = j["law_units"];
  units = Json::object();
  for (const LawValue& v : d.law_values)
    units[v.name] = v.unit;
  j["time_scale"] = d.time_scale;
  j["time_scale_name"] = d.time_scale_name;
  j["time_scale_auto_steps"] = d.auto_steps;
  return j;
}

}  // namespace demix
