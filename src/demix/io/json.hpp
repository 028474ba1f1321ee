// Json: a small ordered JSON value for the files demix writes (summary.json).
// Objects keep insertion order so that files read top to bottom as written.
// Numbers are written with 17 significant digits (exact round trip);
// non-finite numbers become null. Json::parse reads such files back
// (json_parse.cpp), for the records demix continues (study.json).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

class Json {
 public:
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : v_(b) {}
  Json(double d) : v_(d) {}
  Json(int i) : v_(std::int64_t(i)) {}
  Json(std::int64_t i) : v_(i) {}
  Json(std::uint64_t i) : v_(std::int64_t(i)) {}
  Json(const char* s) : v_(std::string(s)) {}
  Json(std::string s) : v_(std::move(s)) {}
  Json(const Vec3& a) : v_(Array{a.x, a.y, a.z}) {}
  Json(Array a) : v_(std::move(a)) {}

  static Json object() {
    Json j;
    j.v_ = Object{};
    return j;
  }
  static Json array() {
    Json j;
    j.v_ = Array{};
    return j;
  }

  /// Object member (inserted at the end if new).
  Json& operator[](const std::string& key);
  /// Appends to an array.
  void push_back(Json value);

  std::string dump(int indent = 2) const;

  /// Reads JSON text (RFC 8259). Throws InputError naming `name` and the line
  /// of the first error.
  static Json parse(std::string_view text, const std::string& name);

  // Reading (json_parse.cpp): nothing when the value is of another type.
  const Json* find(const std::string& key) const;  ///< an object's member
  const Array* as_array() const;
  const std::string* as_string() const;
  std::optional<double> as_number() const;  ///< an integer or a double
  std::optional<bool> as_bool() const;

 private:
  void dump_to(std::string& out, int indent, int level) const;
  std::variant<std::nullptr_t, bool, double, std::int64_t, std::string, Array, Object> v_;
};

}  // namespace demix
