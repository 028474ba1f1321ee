// The vocabulary of the scenario's key descriptions. Every section of a
// scenario (scenario/scenario.hpp) and every contact law (contact/*.hpp)
// describes its keys once, in a function
//
//   template <class V, class S> static void describe(V& v, S& s);
//
// that calls v.key(s.field, Key{...}) for each key in order, with the rules
// and defaults that tie keys together written as plain code between them. The
// same function reads the TOML (V = the reader, S = T), writes the resolved
// scenario as JSON (V = the echo, S = const T) and generates the key tables
// of docs/scenario.md (V = the documenter). A visitor that does not need a
// call (the echo a rule, the documenter a value) ignores it.
//
// The calls a description may make, every visitor providing each:
//   v.key(field, key)               a number, optional number, integer, bool,
//                                   string, Vec3 or array of numbers
//   v.path(field, key)              a string naming a file, relative to the scenario
//   v.choice(field, key, options)   a string from a list (Option<E>) into an enum
//   v.number_or_auto(field, key)    a number, or "auto" (std::nullopt)
//   v.faces(field, key)             a list of box faces, std::array<bool, 6>
//   v.table(key, f)                 a sub-table; f(v) describes its keys
//   v.tables(vector, key, f)        an array of tables; f(v, element, index)
//   v.law(settings, key) / v.law_keys(settings, section)
//                                   contact.model, and the chosen law's keys
//   v.section(name, f)              (in a law) f(v) describes its keys in [name]
//   v.rule(ok, key, message)        a check that ties keys (refused unless ok)
//   v.set(field, value)             a value the description resolves (a
//                                   default that depends on another key)
//   v.given(key), v.holds_number(key)   what the file says (false unless reading)
//   v.context(text)                 what requires the keys that follow
//                                   ("a triangle motion"), for "missing" messages
#pragma once

#include <limits>
#include <string_view>

namespace demix::schema {

/// The range a number must lie in: [lo, hi], either end open or infinite.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;

  constexpr bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
};

inline constexpr Bounds kAnyNumber{};
inline constexpr Bounds kPositive{0.0, std::numeric_limits<double>::infinity(), true, false};
inline constexpr Bounds kNonNegative{0.0, std::numeric_limits<double>::infinity(), false, false};
constexpr Bounds at_least(double lo) {
  return {lo, std::numeric_limits<double>::infinity(), false, false};
}
/// [lo, hi] with the ends open as asked: between(0, 1, true, false) is (0, 1].
constexpr Bounds between(double lo, double hi, bool lo_open, bool hi_open) {
  return {lo, hi, lo_open, hi_open};
}

/// Where a default comes from (the "default from" column of the key tables).
inline constexpr std::string_view kFromPaper = "paper";  // Dziugys et al. 2005
inline constexpr std::string_view kFromModel =
    "MODEL.md";  // the paper is silent: our model's choice
inline constexpr std::string_view kFromLammps = "LAMMPS";  // LAMMPS's NULL of gran/hooke/history
inline constexpr std::string_view kFromDemix = "demix";  // a choice of demix's, explained in docs/

/// One key. Designated initialisers name what a key needs, in this order:
///   {.name = "duration", .unit = "s", .bounds = kPositive, .origin = kFromPaper,
///    .doc = "simulated time of the production run"}
struct Key {
  std::string_view name = {};
  std::string_view unit = {};  ///< SI; "" when dimensionless or not a number
  Bounds bounds = {};          ///< numbers and integers: refused outside
  bool required = false;       ///< must be given (the message names the context)
  bool used = true;            ///< false: known, but this set-up does not use it (not echoed)
  std::string_view default_text = {};  ///< the documented default when it is not the field's
                                       ///< own value (e.g. "2/7 k_n"); "—" for none
  std::string_view origin = {};        ///< where the default comes from (kFromPaper, ...)
  std::string_view doc = {};           ///< one line for the key tables of docs/scenario.md
};

/// One value of a choice key: its name in the file, its value, its meaning.
template <class E>
struct Option {
  std::string_view name;
  E value;
  std::string_view doc;
};

/// An array of tables ([[body]], rectangles = [{...}, ...]) and what to say
/// when it is wrong.
struct TableArray {
  Key key = {};                     ///< name, doc, required
  std::string_view missing = {};    ///< message when a required array is absent
  std::string_view not_array = {};  ///< message when it is not an array (or empty, if required)
  std::string_view not_table = {};  ///< message when an element is not a table
};

/// The calls only the reader acts on, ignored: a base of the visitors that
/// write (the echo, the documentation, the key lists).
struct IgnoreChecks {
  void rule(bool, std::string_view, std::string_view) {}
  template <class T, class U>
  void set(const T&, U&&) {}
  bool given(std::string_view) const { return false; }
  bool holds_number(std::string_view) const { return false; }
  void context(std::string_view) {}
};

}  // namespace demix::schema
