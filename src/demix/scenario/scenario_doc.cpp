#include "demix/scenario/scenario_doc.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <stdexcept>

#include "demix/scenario/scenario.hpp"

namespace demix {

namespace {

using schema::Key;

constexpr std::string_view kBegin = "<!-- key table ";
constexpr std::string_view kEnd = "<!-- end of key table -->";

/// A number as a scenario would write it: 200.0, 0.005, 1e-7, 1.0e7.
std::string number(double x) {
  std::string s = std::abs(x) >= 1e6 ? fmt::format("{:e}", x) : fmt::format("{}", x);
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s.find_first_of(".n") == std::string::npos ? s + ".0" : s;
  std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
  if (mantissa.find('.') != std::string::npos) {  // 1.000000 -> 1.0
    mantissa.erase(mantissa.find_last_not_of('0') + 1);
    if (mantissa.back() == '.') mantissa += '0';
  }
  const bool negative = exponent[0] == '-';
  exponent.erase(0, exponent.find_first_not_of("+-0"));
  return mantissa + "e" + (negative ? "-" : "") + exponent;
}
std::string signed_text(double x) {
  std::string s = fmt::format("{}", x);
  return s[0] == '-' ? "−" + s.substr(1) : s;
}

std::string bounds_text(const schema::Bounds& b) {
  const bool lo = std::isfinite(b.lo), hi = std::isfinite(b.hi);
  if (lo && hi)
    return fmt::format("in {}{}, {}{}", b.lo_open ? '(' : '[', signed_text(b.lo), signed_text(b.hi),
                       b.hi_open ? ')' : ']');
  if (lo) return fmt::format("{} {}", b.lo_open ? ">" : "≥", signed_text(b.lo));
  if (hi) return fmt::format("{} {}", b.hi_open ? "<" : "≤", signed_text(b.hi));
  return "";
}

std::string cell(std::string s) {
  for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2)
    s.replace(i, 1, "\\|");
  return s;
}

struct Row {
  std::string key, value, unit, origin, meaning;
};

/// Writes the rows of the keys a description shows it.
class Doc : public schema::IgnoreChecks {
 public:
  explicit Doc(std::vector<Row>& rows, std::string prefix = "") : rows_(&rows), prefix_(prefix) {}

  void key(const double& f, const Key& k) { row(k, "`" + number(f) + "`"); }
  void key(const std::optional<double>& f, const Key& k) {
    row(k, f ? "`" + number(*f) + "`" : "—");
  }
  void key(const std::int64_t& f, const Key& k) { row(k, fmt::format("`{}`", f)); }
  void key(const int& f, const Key& k) { row(k, fmt::format("`{}`", f)); }
  void key(const std::uint64_t& f, const Key& k) { row(k, fmt::format("`{}`", f)); }
  void key(const bool& f, const Key& k) { row(k, f ? "`true`" : "`false`"); }
  void key(const std::string& f, const Key& k) { row(k, fmt::format("`\"{}\"`", f)); }
  void key(const Vec3& f, const Key& k) {
    row(k, fmt::format("`[{}, {}, {}]`", number(f.x), number(f.y), number(f.z)));
  }
  void key(const std::array<Vec3, 2>& f, const Key& k) {
    const auto point = [](const Vec3& p) {
      return fmt::format("[{}, {}, {}]", number(p.x), number(p.y), number(p.z));
    };
    row(k, "`[" + point(f[0]) + ", " + point(f[1]) + "]`");
  }
  void key(const std::vector<double>& f, const Key& k) {
    std::string s;
    for (double x : f)
      s += (s.empty() ? "" : ", ") + number(x);
    row(k, "`[" + s + "]`");
  }
  void path(const std::string& f, const Key& k) { key(f, k); }
  template <class E, class Options>
  void choice(const E& f, const Key& k, const Options& options) {
    std::string value, list;
    for (const auto& o : options) {
      if (o.value == f) value = fmt::format("`\"{}\"`", o.name);
      list += fmt::format("{}`\"{}\"`: {}", list.empty() ? "" : "; ", o.name, o.doc);
    }
    row(k, value, list);
  }
  void number_or_auto(const std::optional<double>& f, const Key& k) {
    row(k, f ? "`" + number(*f) + "`" : "`\"auto\"`");
  }
  void faces(const std::array<bool, 6>& f, const Key& k) {
    static constexpr const char* kFaces[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
    std::string s;
    for (std::size_t i = 0; i < 6; ++i)
      if (f[i]) s += fmt::format("{}\"{}\"", s.empty() ? "" : ", ", kFaces[i]);
    row(k, "`[" + s + "]`");
  }
  template <class F>
  void table(const Key& k, F&& describe) {
    if (!k.doc.empty()) row(k, "");
    Doc sub(*rows_, prefix_ + std::string(k.name) + ".");
    describe(sub);
  }
  template <class T, class F>
  void tables(const std::vector<T>&, const schema::TableArray& a, F&& describe) {
    row(a.key, a.key.required ? "required" : "");
    Doc sub(*rows_, prefix_ + std::string(a.key.name) + "[].");
    const T element{};
    describe(sub, element, 0);
  }
  void law(const contact::LawSettings& law, const Key& k) {
    std::string list;
    contact::for_each_law([&]<class Law, std::size_t>() {
      list += fmt::format("{}`\"{}\"`: {}", list.empty() ? "" : "; ", Law::kName, Law::kDoc);
    });
    row(k, fmt::format("`\"{}\"`", contact::law_name(law)), list);
  }
  void law_keys(const contact::LawSettings&, std::string_view) {}  // tables of their own
  template <class F>
  void section(std::string_view name, F&& describe) {
    Doc sub(*rows_, prefix_ + std::string(name) + ".");
    describe(sub);
  }

 private:
  void row(const Key& k, std::string value, const std::string& options = "") {
    std::string meaning(k.doc);
    const std::string b = bounds_text(k.bounds);
    if (!b.empty()) meaning += (meaning.empty() ? "" : "; ") + b;
    if (!options.empty()) meaning += (meaning.empty() ? "" : ": ") + options;
    if (!k.default_text.empty()) value = std::string(k.default_text);
    if (k.required && k.default_text.empty()) value = "required";
    rows_->push_back({prefix_ + std::string(k.name), value,
                      k.unit.empty() ? "–" : std::string(k.unit), std::string(k.origin), meaning});
  }

  std::vector<Row>* rows_;
  std::string prefix_;
};

/// The root of the scenario's description: each section a table of rows.
class Sections : public schema::IgnoreChecks {
 public:
  std::vector<std::pair<std::string, std::vector<Row>>> found;

  template <class F>
  void table(const Key& k, F&& describe) {
    found.push_back({std::string(k.name), {}});
    Doc d(found.back().second);
    describe(d);
  }
  template <class T, class F>
  void tables(const std::vector<T>&, const schema::TableArray& a, F&& describe) {
    found.push_back({std::string(a.key.name), {}});
    Doc d(found.back().second);
    const T element{};
    describe(d, element, 0);
  }
};

std::map<std::string, std::vector<Row>> all_tables(std::vector<std::string>* order) {
  std::map<std::string, std::vector<Row>> out;
  Sections s;
  const Scenario defaults{};
  Scenario::describe(s, defaults);
  for (auto& [name, rows] : s.found) {
    if (order) order->push_back(name);
    out[name] = std::move(rows);
  }
  contact::for_each_law([&]<class Law, std::size_t>() {
    const std::string name = fmt::format("law.{}", Law::kName);
    if (order) order->push_back(name);
    Doc d(out[name]);
    const typename Law::Settings settings{};
    Law::Settings::describe(d, settings);
  });
  return out;
}

std::string markdown(const std::vector<Row>& rows) {
  std::string s = "| key | default | unit | default from | meaning |\n|---|---|---|---|---|\n";
  for (const Row& r : rows)
    s += fmt::format("| `{}` | {} | {} | {} | {} |\n", r.key, cell(r.value), cell(r.unit),
                     cell(r.origin), cell(r.meaning));
  return s;
}

}  // namespace

std::vector<std::string> key_table_names() {
  std::vector<std::string> names;
  all_tables(&names);
  return names;
}

std::string key_table(std::string_view name) {
  const auto tables = all_tables(nullptr);
  const auto it = tables.find(std::string(name));
  if (it == tables.end()) throw std::invalid_argument(fmt::format("no key table \"{}\"", name));
  return markdown(it->second);
}

std::string with_key_tables(std::string_view text, std::vector<std::string>* names) {
  std::string out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    end = end == std::string_view::npos ? text.size() : end + 1;
    const std::string_view line = text.substr(pos, end - pos);
    out += line;
    pos = end;
    if (!line.starts_with(kBegin)) continue;
    const std::string_view rest = line.substr(kBegin.size());
    const std::string name(rest.substr(0, rest.find_first_of(" \n")));
    const std::size_t close = text.find(kEnd, pos);
    if (close == std::string_view::npos || (close > 0 && text[close - 1] != '\n'))
      throw std::invalid_argument(fmt::format("key table \"{}\" has no line {}", name, kEnd));
    out += key_table(name);
    if (names) names->push_back(name);
    pos = close;
  }
  return out;
}

}  // namespace demix
