#include "demix/scenario/toml_reader.hpp"

#include "demix/scenario/meshes.hpp"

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
#include "demix/scenario/source_excerpt.hpp"
#include "demix/scenario/toml_prescan.hpp"

namespace demix {

namespace {

namespace fs = std::filesystem;
using schema::Key;

/// What messages refer to: the file and its text, and the keys that a --set
/// override replaced (key path as in messages, e.g. "body[0].motion.speed" ->
/// the override's text).
struct Origins {
  std::string file;
  std::string_view text;
  std::map<std::string, std::string> overrides;
};

/// A number node's value as a double. An integer becomes the nearest double
/// (toml++'s value<double>() refuses integers it cannot represent exactly,
/// such as 7777777777777777770).
double as_double(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return n.as_floating_point()->get();
}

/// Refuses: "file:line: key: msg", with the line and a caret under the place
/// `src` (of the file) points at; an override says "--set ...: key: msg".
[[noreturn]] void fail_at(const toml::source_region* src, const Origins& o, const std::string& key,
                          const std::string& msg) {
  for (const auto& [k, text] : o.overrides)
    if (key == k || key.rfind(k + ".", 0) == 0 || key.rfind(k + "[", 0) == 0)
      throw InputError(fmt::format("{}: {}: {}", text, key, msg));
  if (!src || src->begin.line == 0) throw InputError(fmt::format("{}: {}: {}", o.file, key, msg));
  throw InputError(fmt::format("{}:{}: {}: {}", o.file, src->begin.line, key, msg),
                   source_excerpt(o.text, src->begin.line, src->begin.column));
}
[[noreturn]] void fail_at(const toml::node* n, const Origins& o, const std::string& key,
                          const std::string& msg) {
  fail_at(n ? &n->source() : nullptr, o, key, msg);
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

/// "> 0", ">= 0", "in (-1, 0.5)", "in [1, 100000]".
std::string bounds_text(const schema::Bounds& b) {
  const bool lo = std::isfinite(b.lo), hi = std::isfinite(b.hi);
  if (lo && hi)
    return fmt::format("in {}{}, {}{}", b.lo_open ? '(' : '[', b.lo, b.hi, b.hi_open ? ')' : ']');
  if (lo) return fmt::format("{} {}", b.lo_open ? ">" : ">=", b.lo);
  return fmt::format("{} {}", b.hi_open ? "<" : "<=", b.hi);
}

std::string resolve_path(const std::string& base_dir, const std::string& p) {
  if (p.empty()) return p;
  const fs::path path(p);
  return path.is_absolute() ? p : (fs::path(base_dir) / path).lexically_normal().string();
}

/// The keys law L takes in `section`, from its description.
struct KeyNames : schema::IgnoreChecks {
  std::string_view target;
  std::vector<std::string_view> names;
  bool inside = false;

  template <class T>
  void key(const T&, const Key& k) {
    if (inside) names.push_back(k.name);
  }
  template <class F>
  void section(std::string_view name, F&& describe) {
    inside = name == target;
    if (inside) describe(*this);
    inside = false;
  }
};
template <class Law>
std::vector<std::string_view> law_keys_in(std::string_view section) {
  KeyNames names;
  names.target = section;
  const typename Law::Settings defaults{};
  Law::Settings::describe(names, defaults);
  return names.names;
}

/// Reads one TOML table through the descriptions (core/schema.hpp): each
/// call reads and checks its key, remembering it as known, so that every
/// key left over is reported as unknown (or as another contact law's).
class Reader {
 public:
  Reader(const toml::table* table, std::string path, const Origins& origins,
         const std::string& base_dir, const toml::node* anchor = nullptr)
      : table_(table),
        path_(std::move(path)),
        origins_(origins),
        base_dir_(base_dir),
        anchor_(anchor ? anchor : table) {}

  // ---- the calls of a description ----

  void key(double& f, const Key& k) {
    if (const auto v = number(k)) f = *v;
  }
  void key(std::optional<double>& f, const Key& k) {
    if (const auto v = number(k)) f = *v;
  }
  void key(std::int64_t& f, const Key& k) {
    if (const auto v = integer(k)) f = *v;
  }
  void key(int& f, const Key& k) {
    if (const auto v = integer(k)) f = int(*v);  // bounds checked as int64
  }
  void key(std::uint64_t& f, const Key& k) {
    if (const auto v = integer(k)) f = std::uint64_t(*v);  // bounds: >= 0
  }
  void key(bool& f, const Key& k) {
    const toml::node* n = present(k);
    if (!n) return;
    if (!n->is_boolean()) fail(k.name, fmt::format("must be true or false, got {}", type_name(*n)));
    f = n->value<bool>().value();
  }
  void key(std::string& f, const Key& k) {
    const toml::node* n = present(k);
    if (!n) return;
    if (!n->is_string()) fail(k.name, fmt::format("must be a string, got {}", type_name(*n)));
    f = n->value<std::string>().value();
  }
  void key(std::vector<double>& f, const Key& k) {
    const toml::node* n = present(k);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a) fail(k.name, fmt::format("must be an array of numbers, got {}", type_name(*n)));
    f.clear();
    for (const toml::node& e : *a) {
      if (!e.is_number())
        fail(k.name, fmt::format("must be an array of numbers, has {}", type_name(e)));
      const double v = as_double(e);
      if (!std::isfinite(v)) fail(k.name, "must hold finite numbers");
      f.push_back(v);
    }
  }
  void key(Vec3& f, const Key& k) {
    if (!given(k.name)) {
      present(k);
      return;
    }
    std::vector<double> v;
    key(v, k);
    if (v.size() != 3)
      fail(k.name, fmt::format("must be an array of 3 numbers [x, y, z], got {}", v.size()));
    f = {v[0], v[1], v[2]};
  }

  /// Two points, `[[x0, y0, z0], [x1, y1, z1]]`.
  void key(std::array<Vec3, 2>& f, const Key& k) {
    const toml::node* n = present(k);
    if (!n) return;
    const toml::array* a = n->as_array();
    bool ok = a && a->size() == 2;
    for (std::size_t p = 0; ok && p < 2; ++p) {
      const toml::array* point = a->get(p)->as_array();
      ok = point && point->size() == 3;
      for (std::size_t c = 0; ok && c < 3; ++c) {
        const toml::node* e = point->get(c);
        ok = e->is_number() && std::isfinite(as_double(*e));
        if (ok) f[p][int(c)] = as_double(*e);
      }
    }
    if (!ok) fail(k.name, "must be two points [[x0, y0, z0], [x1, y1, z1]] of finite numbers");
  }

  void path(std::string& f, const Key& k) {
    key(f, k);
    f = resolve_path(base_dir_, f);
  }

  template <class E, class Options>
  void choice(E& f, const Key& k, const Options& options) {
    std::string name;
    key(name, k);
    if (name.empty() && !given(k.name)) return;
    for (const auto& o : options)
      if (o.name == name) {
        f = o.value;
        return;
      }
    std::vector<std::string_view> names;
    for (const auto& o : options)
      names.push_back(o.name);
    refuse_value(k.name, name, names);
  }

  void number_or_auto(std::optional<double>& f, const Key& k) {
    const toml::node* n = node(k.name);
    if (!n) return;
    if (n->is_string()) {
      if (n->value<std::string>().value() != "auto")
        fail(k.name, fmt::format("must be \"auto\" or {}", k.unit == "s" ? "a time step in seconds"
                                                           : k.unit == "m" ? "a length in m"
                                                                           : "a number"));
      f.reset();
      return;
    }
    f = number(k);
  }

  void faces(std::array<bool, 6>& f, const Key& k) {
    const toml::node* n = node(k.name);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a) fail(k.name, "must be an array of face names like [\"x-\", \"y-\"]");
    static constexpr std::array<std::string_view, 6> kFaces = {"x-", "x+", "y-", "y+", "z-", "z+"};
    f.fill(false);
    for (const toml::node& e : *a) {
      const auto name = e.value<std::string>();
      const auto it = name ? std::find(kFaces.begin(), kFaces.end(), *name) : kFaces.end();
      if (it == kFaces.end())
        fail(k.name, "faces are \"x-\", \"x+\", \"y-\", \"y+\", \"z-\", \"z+\"");
      if (f[std::size_t(it - kFaces.begin())])
        fail(k.name, fmt::format("face \"{}\" given twice", *name));
      f[std::size_t(it - kFaces.begin())] = true;
    }
  }

  /// A sub-table (standard or inline); absent, its keys take their defaults.
  template <class F>
  void table(const Key& k, F&& describe) {
    const toml::node* n = node(k.name);
    if (n && !n->is_table()) fail(k.name, fmt::format("must be a table, got {}", type_name(*n)));
    Reader sub(n ? n->as_table() : nullptr, key_path(k.name), origins_, base_dir_, n ? n : anchor_);
    describe(sub);
    sub.check_unknown();
  }

  template <class T, class F>
  void tables(std::vector<T>& out, const schema::TableArray& a, F&& describe) {
    const toml::node* n = node(a.key.name);
    if (!n) {
      if (a.key.required) fail(a.key.name, std::string(a.missing));
      return;
    }
    const toml::array* arr = n->as_array();
    if (!arr || (a.key.required && arr->empty())) fail(a.key.name, std::string(a.not_array));
    for (std::size_t k = 0; k < arr->size(); ++k) {
      const std::string path = fmt::format("{}[{}]", key_path(a.key.name), k);
      const toml::table* t = arr->get(k)->as_table();
      if (!t) fail_at(arr->get(k), origins_, path, std::string(a.not_table));
      Reader r(t, path, origins_, base_dir_);
      out.emplace_back();
      describe(r, out.back(), k);
      r.check_unknown();
    }
  }

  /// contact.model: one of the registry's laws, with its keys' defaults.
  void law(contact::LawSettings& law, const Key& k) {
    std::string name = contact::law_name(law);
    key(name, k);
    bool found = false;
    contact::for_each_law([&]<class Law, std::size_t I>() {
      if (name == Law::kName) law.emplace<I>(), found = true;
    });
    if (found) return;
    std::vector<std::string_view> names;
    contact::for_each_law([&]<class Law, std::size_t>() { names.push_back(Law::kName); });
    refuse_value(k.name, name, names);
  }

  /// The chosen law's keys of this section; a key of another law is then
  /// refused naming its law (check_unknown).
  void law_keys(contact::LawSettings& law, std::string_view section) {
    law_ = &law;
    law_section_ = section;
    context_ = fmt::format("contact.model \"{}\"", contact::law_name(law));
    std::visit([&](auto& s) { std::decay_t<decltype(s)>::describe(*this, s); }, law);
    law_section_ = {};
  }
  template <class F>
  void section(std::string_view name, F&& describe) {
    if (name == law_section_) describe(*this);
  }

  void rule(bool ok, std::string_view key, std::string_view message) {
    if (!ok) fail(key, std::string(message));
  }
  template <class T, class U>
  void set(T& field, U&& value) {
    field = std::forward<U>(value);
  }
  bool given(std::string_view key) const { return table_ && table_->get(key); }
  bool holds_number(std::string_view key) const {
    const toml::node* n = table_ ? table_->get(key) : nullptr;
    return n && n->is_number();
  }
  bool holds_string(std::string_view key) const {
    const toml::node* n = table_ ? table_->get(key) : nullptr;
    return n && n->is_string();
  }
  void context(std::string_view what) { context_ = what; }

  // ----

  /// Refuses the first key that no description asked for.
  void check_unknown() const {
    if (!table_) return;
    for (auto&& [k, v] : *table_) {
      if (used_.count(std::string(k.str()))) continue;
      const std::string key = key_path(k.str());
      if (law_) refuse_foreign(k, key);
      std::string known;
      for (const auto& u : used_)
        known += fmt::format("{}{}", known.empty() ? "" : ", ", u);
      fail_at(&k.source(), origins_, key,
              fmt::format("unknown key (known keys here: {})", known.empty() ? "none" : known));
    }
  }

 private:
  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
  }

  const toml::node* node(std::string_view key) {
    used_.insert(std::string(key));
    return table_ ? table_->get(key) : nullptr;
  }
  /// The key's node, or nullptr when absent (refused if required).
  const toml::node* present(const Key& k) {
    const toml::node* n = node(k.name);
    if (!n && k.required) fail(k.name, fmt::format("missing (required by {})", context_));
    return n;
  }

  [[noreturn]] void fail(std::string_view key, const std::string& msg) const {
    const toml::node* n = table_ ? table_->get(key) : nullptr;
    fail_at(n ? n : anchor_, origins_, key_path(key), msg);
  }

  void check_bounds(const Key& k, double v, const std::string& shown) const {
    if (!k.bounds.contains(v))
      fail(k.name, fmt::format("must be {}, got {}", bounds_text(k.bounds), shown));
  }

  std::optional<double> number(const Key& k) {
    const toml::node* n = present(k);
    if (!n) return std::nullopt;
    if (!n->is_number()) fail(k.name, fmt::format("must be a number, got {}", type_name(*n)));
    const double v = as_double(*n);
    if (!std::isfinite(v)) fail(k.name, "must be a finite number");
    check_bounds(k, v, fmt::format("{}", v));
    return v;
  }
  std::optional<std::int64_t> integer(const Key& k) {
    const toml::node* n = present(k);
    if (!n) return std::nullopt;
    if (!n->is_integer()) fail(k.name, fmt::format("must be an integer, got {}", type_name(*n)));
    const std::int64_t v = n->value<std::int64_t>().value();
    check_bounds(k, double(v), fmt::format("{}", v));
    return v;
  }

  [[noreturn]] void refuse_value(std::string_view key, const std::string& value,
                                 const std::vector<std::string_view>& names) const {
    std::string list;
    for (auto c : names)
      list += fmt::format("{}\"{}\"", list.empty() ? "" : ", ", c);
    fail(key, fmt::format("unknown value \"{}\"; expected one of {}", value, list));
  }

  /// Refuses a key of another contact law, naming the laws it belongs to and
  /// the keys of the chosen one; returns if no law takes it.
  void refuse_foreign(const toml::key& k, const std::string& key) const {
    std::string owners, takes;
    contact::for_each_law([&]<class Law, std::size_t>() {
      const auto names = law_keys_in<Law>(path_);
      if (std::find(names.begin(), names.end(), k.str()) != names.end())
        owners += fmt::format("{}\"{}\"", owners.empty() ? "" : " and ", Law::kName);
    });
    if (owners.empty()) return;
    const std::string model = contact::law_name(*law_);
    contact::for_each_law([&]<class Law, std::size_t>() {
      if (model != Law::kName) return;
      for (const char* section : {"material", "contact"}) {
        std::string list;
        for (auto name : law_keys_in<Law>(section))
          list += fmt::format("{}{}", list.empty() ? "" : ", ", name);
        if (!list.empty())
          takes += fmt::format("{}{}.{}", takes.empty() ? "" : " and ", section, list);
      }
    });
    fail_at(&k.source(), origins_, key,
            fmt::format("belongs to contact.model {}, not to \"{}\"; {} takes {}", owners, model,
                        model, takes.empty() ? "no keys of its own" : takes));
  }

  const toml::table* table_;
  std::string path_;
  const Origins& origins_;
  const std::string& base_dir_;
  const toml::node* anchor_;
  std::set<std::string> used_;
  std::string context_;                        ///< what requires the required keys
  const contact::LawSettings* law_ = nullptr;  ///< the law, once this section read its keys
  std::string_view law_section_;               ///< the section law_keys() reads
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

Scenario read(const toml::table& doc, const Origins& origins, const std::string& base_dir) {
  if (doc.empty()) throw InputError(fmt::format("{}: the scenario is empty", origins.file));
  Scenario sc;
  sc.file = origins.file;
  sc.base_dir = base_dir;
  Reader root(&doc, "", origins, base_dir);
  Scenario::describe(root, sc);
  root.check_unknown();
  load_body_meshes(sc);
  return sc;
}

/// "name:line:column: what" with the line and a caret under the column.
[[noreturn]] void syntax_error(std::string_view text, const std::string& name, std::size_t line,
                               std::size_t column, const std::string& what) {
  throw InputError(fmt::format("{}:{}:{}: {}", name, line, column, what),
                   source_excerpt(text, line, code_point_column(text, line, column)));
}

toml::table parse(std::string_view text, const std::string& name) {
  if (const auto problem = toml_prescan(text)) {
    // "line:column: what", the column in bytes
    std::size_t line = 0, column = 0;
    char colon = 0;
    std::istringstream in(*problem);
    if (in >> line >> colon >> column && line > 0)
      syntax_error(text, name, line, column, problem->substr(problem->find(": ") + 2));
    throw InputError(fmt::format("{}:{}", name, *problem));
  }
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    throw InputError(
        fmt::format("{}:{}:{}: TOML syntax error: {}", name, at.line, at.column, e.description()),
        source_excerpt(text, at.line, at.column));
  }
}

}  // namespace

Scenario read_scenario_string(std::string_view text, const std::string& name,
                              const std::string& base_dir,
                              const std::vector<std::string>& overrides) {
  toml::table doc = parse(text, name);
  Origins origins{name, text, {}};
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
