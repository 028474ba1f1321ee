#include "demix/scenario/toml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "demix/core/error.hpp"
#include "demix/scenario/toml_prescan.hpp"

namespace demix {

namespace {

namespace fs = std::filesystem;

/// What messages refer to: the file, and the keys that a --set override
/// replaced (key path as in messages, e.g. "body[0].motion.speed" -> the
/// override's text).
struct Origins {
  std::string file;
  std::map<std::string, std::string> overrides;
};

/// A number node's value as a double. An integer becomes the nearest double
/// (toml++'s value<double>() refuses integers it cannot represent exactly,
/// such as 7777777777777777770).
double as_double(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return n.as_floating_point()->get();
}

/// Where a node came from, for messages: "file:line" or "--set ...".
std::string where(const toml::node* n, const Origins& o, const std::string& key) {
  for (const auto& [k, text] : o.overrides)
    if (key == k || key.rfind(k + ".", 0) == 0 || key.rfind(k + "[", 0) == 0) return text;
  if (n && n->source().begin.line > 0) return fmt::format("{}:{}", o.file, n->source().begin.line);
  return o.file;
}

[[noreturn]] void fail_at(const toml::node* n, const Origins& o, const std::string& key,
                          const std::string& msg) {
  throw InputError(fmt::format("{}: {}: {}", where(n, o, key), key, msg));
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

/// One TOML table being read: typed accessors that remember which keys were
/// used, so that every key left over can be reported as unknown.
class Section {
 public:
  Section(const toml::table* table, std::string path, const Origins& origins,
          const toml::node* anchor = nullptr)
      : table_(table), path_(std::move(path)), file_(origins), anchor_(anchor ? anchor : table) {}

  bool present() const { return table_ != nullptr; }
  bool has(std::string_view key) const { return table_ && table_->get(key); }
  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
  }

  const toml::node* node(std::string_view key) {
    used_.insert(std::string(key));
    return table_ ? table_->get(key) : nullptr;
  }

  [[noreturn]] void fail(std::string_view key, const std::string& msg) {
    const toml::node* n = table_ ? table_->get(key) : nullptr;
    fail_at(n ? n : anchor_, file_, key_path(key), msg);
  }

  std::optional<double> optional_number(std::string_view key) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (!n->is_number()) fail(key, fmt::format("must be a number, got {}", type_name(*n)));
    const double v = as_double(*n);
    if (!std::isfinite(v)) fail(key, "must be a finite number");
    return v;
  }
  double number(std::string_view key, double def) { return optional_number(key).value_or(def); }

  double positive(std::string_view key, double def) {
    const double v = number(key, def);
    if (!(v > 0.0)) fail(key, fmt::format("must be > 0, got {}", v));
    return v;
  }
  /// A key the context requires, > 0.
  double required_positive(std::string_view key, std::string_view context) {
    if (!has(key)) fail(key, fmt::format("missing (required {})", context));
    return positive(key, 0.0);
  }
  double non_negative(std::string_view key, double def) {
    const double v = number(key, def);
    if (!(v >= 0.0)) fail(key, fmt::format("must be >= 0, got {}", v));
    return v;
  }

  std::int64_t integer(std::string_view key, std::int64_t def) {
    const toml::node* n = node(key);
    if (!n) return def;
    if (!n->is_integer()) fail(key, fmt::format("must be an integer, got {}", type_name(*n)));
    return n->value<std::int64_t>().value();
  }

  bool boolean(std::string_view key, bool def) {
    const toml::node* n = node(key);
    if (!n) return def;
    if (!n->is_boolean()) fail(key, fmt::format("must be true or false, got {}", type_name(*n)));
    return n->value<bool>().value();
  }

  std::optional<std::string> optional_string(std::string_view key) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) fail(key, fmt::format("must be a string, got {}", type_name(*n)));
    return n->value<std::string>().value();
  }
  std::string string(std::string_view key, const std::string& def) {
    return optional_string(key).value_or(def);
  }

  /// A string that must be one of `choices`.
  std::string choice(std::string_view key, const std::string& def,
                     std::initializer_list<std::string_view> choices) {
    const std::string v = string(key, def);
    if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
      std::string list;
      for (auto c : choices)
        list += fmt::format("{}\"{}\"", list.empty() ? "" : ", ", c);
      fail(key, fmt::format("unknown value \"{}\"; expected one of {}", v, list));
    }
    return v;
  }

  std::vector<double> numbers(std::string_view key, std::vector<double> def) {
    const toml::node* n = node(key);
    if (!n) return def;
    const toml::array* a = n->as_array();
    if (!a) fail(key, fmt::format("must be an array of numbers, got {}", type_name(*n)));
    std::vector<double> out;
    for (const toml::node& e : *a) {
      if (!e.is_number())
        fail(key, fmt::format("must be an array of numbers, has {}", type_name(e)));
      const double v = as_double(e);
      if (!std::isfinite(v)) fail(key, "must hold finite numbers");
      out.push_back(v);
    }
    return out;
  }

  Vec3 vec3(std::string_view key, const Vec3& def) {
    if (!has(key)) {
      node(key);
      return def;
    }
    const auto v = numbers(key, {});
    if (v.size() != 3)
      fail(key, fmt::format("must be an array of 3 numbers [x, y, z], got {}", v.size()));
    return {v[0], v[1], v[2]};
  }

  /// A sub-table (standard or inline); absent gives an empty section.
  Section table(std::string_view key) {
    const toml::node* n = node(key);
    if (n && !n->is_table()) fail(key, fmt::format("must be a table, got {}", type_name(*n)));
    return Section(n ? n->as_table() : nullptr, key_path(key), file_, n ? n : anchor_);
  }

  /// Reports the first key that nobody asked for.
  void check_unknown() const {
    if (!table_) return;
    for (auto&& [k, v] : *table_) {
      if (used_.count(std::string(k.str()))) continue;
      std::string known;
      for (const auto& u : used_)
        known += fmt::format("{}{}", known.empty() ? "" : ", ", u);
      fail_at(&v, file_, key_path(k.str()),
              fmt::format("unknown key (known keys here: {})", known.empty() ? "none" : known));
    }
  }

  const Origins& origins() const { return file_; }

 private:
  const toml::table* table_;
  std::string path_;
  const Origins& file_;
  const toml::node* anchor_;
  std::set<std::string> used_;
};

/// Applies one "a.b.c=value" override to the document and records where the
/// key's value now comes from.
void apply_override(toml::table& doc, const std::string& text, Origins& origins) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set {}: expected section.key=value", text));
  const std::string path = text.substr(0, eq), value = text.substr(eq + 1);
  const std::string origin = fmt::format("--set {}", text);

  // Not a TOML value (or one toml++ cannot read safely): take it as a bare string.
  const std::string value_doc = "v = " + value;
  toml::table parsed{{"v", value}};
  if (!toml_prescan(value_doc)) {
    try {
      parsed = toml::parse(value_doc, origin);
    } catch (const toml::parse_error&) {
    }
  }
  toml::node& new_value = *parsed.get("v");

  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');)
    parts.push_back(part);
  if (parts.empty() || std::any_of(parts.begin(), parts.end(), [](auto& s) { return s.empty(); }))
    throw InputError(fmt::format("{}: malformed key path", origin));

  std::string key;  // as messages write it: body[0].motion.speed
  for (const std::string& part : parts)
    key += std::all_of(part.begin(), part.end(), ::isdigit) ? fmt::format("[{}]", part)
                                                            : (key.empty() ? part : "." + part);
  origins.overrides[key] = origin;

  toml::node* cur = &doc;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    if (toml::table* t = cur->as_table()) {
      if (!t->get(parts[k])) t->insert(parts[k], toml::table{});
      cur = t->get(parts[k]);
    } else if (toml::array* a = cur->as_array()) {
      char* end = nullptr;
      const long idx = std::strtol(parts[k].c_str(), &end, 10);
      if (*end || idx < 0 || std::size_t(idx) >= a->size())
        throw InputError(fmt::format("{}: '{}' is not an index of the array (size {})", origin,
                                     parts[k], a->size()));
      cur = a->get(std::size_t(idx));
    } else {
      throw InputError(fmt::format("{}: '{}' is not a table", origin, parts[k]));
    }
  }
  if (toml::table* t = cur->as_table()) {
    t->insert_or_assign(parts.back(), new_value);
  } else if (toml::array* a = cur->as_array()) {
    char* end = nullptr;
    const long idx = std::strtol(parts.back().c_str(), &end, 10);
    if (*end || idx < 0 || std::size_t(idx) >= a->size())
      throw InputError(fmt::format("{}: '{}' is not an index of the array", origin, parts.back()));
    a->replace(a->begin() + idx, new_value);
  } else {
    throw InputError(fmt::format("{}: cannot set a key inside a value", origin));
  }
}

std::string resolve_path(const std::string& base_dir, const std::string& p) {
  if (p.empty()) return p;
  const fs::path path(p);
  return path.is_absolute() ? p : (fs::path(base_dir) / path).lexically_normal().string();
}

Motion read_motion(Section s) {
  // Every motion key is known whatever the type, so that switching a body to
  // "static" (e.g. with --set) keeps the scenario valid; the keys the type
  // needs are checked.
  Motion m;
  const std::string type = s.choice("type", "static", {"static", "triangle", "sine"});
  m.type = type == "static" ? Motion::Type::kStatic
                            : (type == "triangle" ? Motion::Type::kTriangle : Motion::Type::kSine);
  const Vec3 d = s.vec3("direction", {1, 0, 0});
  const bool moving = m.type != Motion::Type::kStatic;
  if (moving && !(norm(d) > 0)) s.fail("direction", "must not be the zero vector");
  m.direction = norm(d) > 0 ? d * (1.0 / norm(d)) : Vec3{1, 0, 0};
  const bool triangle = m.type == Motion::Type::kTriangle, sine = m.type == Motion::Type::kSine;
  m.speed =
      triangle ? s.required_positive("speed", "by a triangle motion") : s.number("speed", 0.0);
  m.travel =
      triangle ? s.required_positive("travel", "by a triangle motion") : s.number("travel", 0.0);
  m.amplitude =
      sine ? s.required_positive("amplitude", "by a sine motion") : s.number("amplitude", 0.0);
  m.frequency =
      sine ? s.required_positive("frequency", "by a sine motion") : s.number("frequency", 0.0);
  m.phase = s.number("phase", 0.0);
  s.check_unknown();
  return m;
}

Body read_body(const toml::table& t, std::size_t index, const Origins& file,
               std::set<std::string>& names) {
  Section s(&t, fmt::format("body[{}]", index), file);
  Body b;
  b.name = s.string("name", fmt::format("body{}", index));
  if (b.name.empty()) s.fail("name", "must not be empty");
  if (!names.insert(b.name).second)
    s.fail("name", fmt::format("duplicate body name \"{}\"", b.name));
  const toml::node* rn = s.node("rectangles");
  if (!rn) s.fail("rectangles", "missing: a body needs at least one rectangle");
  const toml::array* ra = rn->as_array();
  if (!ra || ra->empty())
    s.fail("rectangles", "must be a non-empty array of { origin, u, v } tables");
  for (std::size_t k = 0; k < ra->size(); ++k) {
    const toml::table* rt = ra->get(k)->as_table();
    const std::string key = fmt::format("body[{}].rectangles[{}]", index, k);
    if (!rt)
      fail_at(ra->get(k), file, key, "must be a table { origin = [..], u = [..], v = [..] }");
    Section r(rt, key, file);
    if (!r.has("origin") || !r.has("u") || !r.has("v"))
      r.fail("origin", "a rectangle needs origin, u and v");
    Rectangle rect{r.vec3("origin", {}), r.vec3("u", {}), r.vec3("v", {})};
    if (!(norm(rect.u) > 0)) r.fail("u", "edge vector must not be zero");
    if (!(norm(rect.v) > 0)) r.fail("v", "edge vector must not be zero");
    if (std::abs(dot(rect.u, rect.v)) > 1e-9 * norm(rect.u) * norm(rect.v))
      r.fail("v", "edge vectors u and v must be perpendicular");
    r.check_unknown();
    b.rectangles.push_back(rect);
  }
  b.motion = read_motion(s.table("motion"));
  s.check_unknown();
  return b;
}

// ---- [contact] and [material]: the keys each contact law takes ----
//
// A key that does not belong to the chosen model is refused, naming the
// model it belongs to (docs/contact-laws.md lists them).

/// The models that take each law-specific key.
struct LawKey {
  std::string_view section, key;
  std::initializer_list<std::string_view> models;
};
constexpr std::string_view kPaper = "paper", kHertz = "hertz_mindlin", kHooke = "hooke";
const LawKey kLawKeys[] = {
    {"material", "youngs_modulus", {kPaper, kHertz}},
    {"material", "poisson_ratio", {kPaper, kHertz}},
    {"material", "restitution", {kPaper, kHertz}},
    {"material", "gamma_n", {kPaper}},
    {"material", "gamma_t", {kPaper}},
    {"contact", "impact_velocity", {kHertz}},
    {"contact", "tangential_damping", {kHertz}},
    {"contact", "k_n", {kHooke}},
    {"contact", "k_t", {kHooke}},
    {"contact", "gamma_n", {kHooke}},
    {"contact", "gamma_t", {kHooke}},
};

/// Refuses the keys of `section` that the model does not take.
void refuse_foreign_keys(Section& s, std::string_view section, const std::string& model) {
  for (const LawKey& k : kLawKeys) {
    if (k.section != section || !s.has(k.key)) continue;
    if (std::find(k.models.begin(), k.models.end(), model) != k.models.end()) continue;
    std::string owners;
    for (auto m : k.models)
      owners += fmt::format("{}\"{}\"", owners.empty() ? "" : " and ", m);
    std::string hint;
    if (model == kHooke)
      hint = "; hooke takes contact.k_n, k_t, gamma_n and gamma_t (and material.density, friction)";
    else if (model == kHertz)
      hint =
          "; hertz_mindlin takes material.youngs_modulus, poisson_ratio, restitution and "
          "contact.impact_velocity, tangential_damping";
    else
      hint =
          "; paper takes material.youngs_modulus, poisson_ratio, restitution or gamma_n, "
          "gamma_t";
    s.fail(k.key, fmt::format("belongs to contact.model {}, not to \"{}\"{}", owners, model, hint));
  }
}

void read_contact(Section s, Scenario& sc) {
  auto& o = sc.contact;
  o.model = s.choice("model", o.model, {kPaper, kHertz, kHooke});
  refuse_foreign_keys(s, "contact", o.model);
  if (o.model == kHertz) {
    o.impact_velocity = s.optional_number("impact_velocity");
    if (o.impact_velocity && !(*o.impact_velocity > 0.0))
      s.fail("impact_velocity", fmt::format("must be > 0 m/s, got {}", *o.impact_velocity));
    o.tangential_damping = s.non_negative("tangential_damping", o.tangential_damping);
  } else if (o.model == kHooke) {
    // LAMMPS's pair_style gran/hooke/history k_n k_t gamma_n gamma_t mu 1.
    o.k_n = s.required_positive("k_n", "by contact.model \"hooke\"");
    o.k_t = s.non_negative("k_t", 2.0 / 7.0 * o.k_n);
    if (!s.has("gamma_n")) s.fail("gamma_n", "missing (required by contact.model \"hooke\")");
    o.gamma_n = s.non_negative("gamma_n", 0.0);
    o.gamma_t = s.non_negative("gamma_t", 0.5 * o.gamma_n);
  }
  s.check_unknown();
}

void read_material(Section s, Scenario& sc) {
  auto& o = sc.material;
  const std::string& model = sc.contact.model;
  refuse_foreign_keys(s, "material", model);
  o.density = s.positive("density", o.density);
  o.friction = s.non_negative("friction", o.friction);
  if (model == kHooke) {
    s.check_unknown();
    return;
  }
  o.youngs_modulus = s.positive("youngs_modulus", o.youngs_modulus);
  o.poisson_ratio = s.number("poisson_ratio", o.poisson_ratio);
  if (!(o.poisson_ratio > -1.0 && o.poisson_ratio < 0.5))
    s.fail("poisson_ratio", fmt::format("must be in (-1, 0.5), got {}", o.poisson_ratio));
  o.restitution = s.optional_number("restitution");
  if (model == kPaper) {
    o.gamma_n = s.optional_number("gamma_n");
    o.gamma_t = s.optional_number("gamma_t");
  }
  if (o.restitution && o.gamma_n) s.fail("gamma_n", "give either restitution or gamma_n, not both");
  if (o.restitution && !(*o.restitution > 0.0 && *o.restitution <= 1.0))
    s.fail("restitution", fmt::format("must be in (0, 1], got {}", *o.restitution));
  if (o.gamma_n && *o.gamma_n < 0) s.fail("gamma_n", "must be >= 0");
  if (o.gamma_t && *o.gamma_t < 0) s.fail("gamma_t", "must be >= 0");
  if (!o.restitution && !o.gamma_n) o.restitution = 0.5;
  s.check_unknown();
}

// ---- end of the law-specific keys ----

Scenario read(const toml::table& doc, const Origins& file, const std::string& base_dir) {
  Scenario sc;
  sc.file = file.file;
  sc.base_dir = base_dir;
  if (doc.empty()) throw InputError(fmt::format("{}: the scenario is empty", file.file));
  Section root(&doc, "", file);

  {
    Section s = root.table("simulation");
    auto& o = sc.simulation;
    o.duration = s.positive("duration", o.duration);
    if (const toml::node* n = s.node("dt")) {
      if (n->is_string()) {
        if (n->value<std::string>().value() != "auto")
          s.fail("dt", "must be \"auto\" or a time step in seconds");
      } else {
        o.dt = s.positive("dt", 0.0);
      }
    }
    o.force_dt = s.boolean("force_dt", o.force_dt);
    o.max_overlap = s.positive("max_overlap", o.max_overlap);
    if (o.max_overlap > 2.0)
      s.fail("max_overlap", fmt::format("must be in (0, 2], got {}", o.max_overlap));
    o.integrator = s.choice("integrator", "gear6", {"gear6", "verlet"}) == "gear6"
                       ? IntegratorKind::kGear6
                       : IntegratorKind::kVerlet;
    const std::int64_t seed = s.integer("seed", std::int64_t(o.seed));
    if (seed < 0) s.fail("seed", "must be >= 0");
    o.seed = std::uint64_t(seed);
    o.gravity = s.vec3("gravity", o.gravity);
    s.check_unknown();
  }
  {
    Section s = root.table("domain");
    auto& o = sc.domain;
    o.size = s.vec3("size", o.size);
    if (!(o.size.x > 0 && o.size.y > 0 && o.size.z > 0)) s.fail("size", "every size must be > 0");
    if (s.has("walls")) {
      const toml::node* n = s.node("walls");
      const toml::array* a = n->as_array();
      if (!a) s.fail("walls", "must be an array of face names like [\"x-\", \"y-\"]");
      static constexpr std::array<std::string_view, 6> kFaces = {"x-", "x+", "y-",
                                                                 "y+", "z-", "z+"};
      o.walls.fill(false);
      for (const toml::node& e : *a) {
        const auto name = e.value<std::string>();
        const auto it = name ? std::find(kFaces.begin(), kFaces.end(), *name) : kFaces.end();
        if (it == kFaces.end())
          s.fail("walls", "faces are \"x-\", \"x+\", \"y-\", \"y+\", \"z-\", \"z+\"");
        if (o.walls[it - kFaces.begin()])
          s.fail("walls", fmt::format("face \"{}\" given twice", *name));
        o.walls[it - kFaces.begin()] = true;
      }
    }
    s.check_unknown();
  }
  read_contact(root.table("contact"), sc);
  read_material(root.table("material"), sc);
  {
    Section s = root.table("neighbor");
    sc.neighbor.skin = s.positive("skin", sc.neighbor.skin);
    s.check_unknown();
  }
  {
    Section s = root.table("particles");
    auto& o = sc.particles;
    if (auto f = s.optional_string("file")) {
      if (f->empty()) s.fail("file", "must not be empty");
      o.file = resolve_path(base_dir, *f);
      if (s.has("count") || s.has("radius"))
        s.fail("file", "give either file or count/radius, not both");
      o.count = 0;
    } else {
      o.count = s.integer("count", o.count);
      if (o.count < 1) s.fail("count", fmt::format("must be >= 1, got {}", o.count));
      if (o.count > 100'000'000) s.fail("count", "is too large (limit 1e8)");
      if (s.has("radius")) {
        const toml::node* rn = s.node("radius");
        if (rn->is_number()) {
          o.radius_min = o.radius_max = s.positive("radius", 0.0);
        } else {
          Section r = s.table("radius");
          o.distribution = r.choice("distribution", "uniform", {"uniform"});
          o.radius_min = r.positive("min", o.radius_min);
          o.radius_max = r.positive("max", o.radius_max);
          if (o.radius_max < o.radius_min) r.fail("max", "must be >= min");
          r.check_unknown();
        }
      }
    }
    s.check_unknown();
  }
  if (const toml::node* n = root.node("body")) {
    const toml::array* a = n->as_array();
    if (!a) fail_at(n, file, "body", "must be an array of tables: write [[body]]");
    std::set<std::string> names;
    for (std::size_t k = 0; k < a->size(); ++k) {
      const toml::table* t = a->get(k)->as_table();
      if (!t) fail_at(a->get(k), file, fmt::format("body[{}]", k), "must be a table");
      sc.bodies.push_back(read_body(*t, k, file, names));
    }
  }
  {
    Section s = root.table("preparation");
    auto& o = sc.preparation;
    o.settle = s.boolean("settle", o.settle);
    o.min_time = s.non_negative("min_time", o.min_time);
    o.max_time = s.positive("max_time", o.max_time);
    if (o.max_time < o.min_time) s.fail("max_time", "must be >= min_time");
    o.kinetic_energy = s.positive("kinetic_energy", o.kinetic_energy);
    o.check_interval = s.positive("check_interval", o.check_interval);
    s.check_unknown();
  }
  {
    Section s = root.table("analysis");
    auto& o = sc.analysis;
    o.enabled = s.boolean("enabled", o.enabled);
    o.averaging_radius = s.positive("averaging_radius", o.averaging_radius);
    o.field_cell = s.positive("field_cell", o.field_cell);
    o.histogram_bins = int(s.integer("histogram_bins", o.histogram_bins));
    if (o.histogram_bins < 1 || o.histogram_bins > 100000)
      s.fail("histogram_bins", "must be in [1, 100000]");
    o.trajectories = int(s.integer("trajectories", o.trajectories));
    if (o.trajectories < 0 || o.trajectories > 1000) s.fail("trajectories", "must be in [0, 1000]");
    if (const toml::node* n = s.node("lacey_cell")) {
      if (n->is_string()) {
        if (n->value<std::string>().value() != "auto")
          s.fail("lacey_cell", "must be \"auto\" or a cell edge in m");
      } else {
        o.lacey_cell = s.positive("lacey_cell", 0.0);
      }
    }
    const std::int64_t min_particles = s.integer("lacey_min_particles", o.lacey_min_particles);
    if (min_particles < 1 || min_particles > 1000000)
      s.fail("lacey_min_particles", "must be in [1, 1000000]");
    o.lacey_min_particles = int(min_particles);
    s.check_unknown();
  }
  {
    Section s = root.table("output");
    auto& o = sc.output;
    const std::string dir = s.string("dir", o.dir);
    if (dir.empty()) s.fail("dir", "must not be empty");
    o.dir = resolve_path(base_dir, dir);
    o.sample_interval = s.positive("sample_interval", o.sample_interval);
    o.snapshots = s.numbers("snapshots", {});
    for (double t : o.snapshots)
      if (t < 0) s.fail("snapshots", "times must be >= 0");
    o.vtk_interval = s.non_negative("vtk_interval", o.vtk_interval);
    o.checkpoint_interval = s.non_negative("checkpoint_interval", o.checkpoint_interval);
    s.check_unknown();
  }
  root.check_unknown();
  return sc;
}

toml::table parse(std::string_view text, const std::string& name) {
  if (const auto problem = toml_prescan(text))
    throw InputError(fmt::format("{}:{}", name, *problem));
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", name, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
}

}  // namespace

Scenario read_scenario_string(std::string_view text, const std::string& name,
                              const std::string& base_dir,
                              const std::vector<std::string>& overrides) {
  toml::table doc = parse(text, name);
  Origins origins{name, {}};
  for (const std::string& o : overrides)
    apply_override(doc, o, origins);
  return read(doc, origins, base_dir);
}

Scenario ScenarioSource::read() const {
  return read_scenario_string(text, name, base_dir, overrides);
}

ScenarioSource load_scenario_source(const std::string& path,
                                    const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(fmt::format("{}: no such scenario file", path));
  if (fs::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a folder, not a scenario file", path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read the scenario file", path));
  std::stringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("{}: cannot read the scenario file", path));
  ScenarioSource s;
  s.name = path;
  s.base_dir = fs::absolute(fs::path(path)).parent_path().string();
  s.text = buf.str();
  s.overrides = overrides;
  return s;
}

Scenario read_scenario_file(const std::string& path, const std::vector<std::string>& overrides) {
  return load_scenario_source(path, overrides).read();
}

}  // namespace demix
