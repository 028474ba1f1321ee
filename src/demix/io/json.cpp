#include "demix/io/json.hpp"

#include <fmt/format.h>

#include <cmath>

namespace demix {

Json& Json::operator[](const std::string& key) {
  if (!std::holds_alternative<Object>(v_)) v_ = Object{};
  auto& obj = std::get<Object>(v_);
  for (auto& [k, val] : obj)
    if (k == key) return val;
  obj.emplace_back(key, Json());
  return obj.back().second;
}

void Json::push_back(Json value) {
  if (!std::holds_alternative<Array>(v_)) v_ = Array{};
  std::get<Array>(v_).push_back(std::move(value));
}

namespace {
void escape(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20)
          out += fmt::format("\\u{:04x}", c);
        else
          out += char(c);
    }
  }
  out += '"';
}

bool is_scalar(const Json::Array& a);
}  // namespace

void Json::dump_to(std::string& out, int indent, int level) const {
  const std::string pad(std::size_t(indent * (level + 1)), ' ');
  const std::string end_pad(std::size_t(indent * level), ' ');
  if (std::holds_alternative<std::nullptr_t>(v_)) {
    out += "null";
  } else if (auto* b = std::get_if<bool>(&v_)) {
    out += *b ? "true" : "false";
  } else if (auto* d = std::get_if<double>(&v_)) {
    if (std::isfinite(*d)) {
      std::string s = fmt::format("{:.17g}", *d);
      // Keep it a JSON number that reads back as a double.
      if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
      out += s;
    } else {
      out += "null";
    }
  } else if (auto* i = std::get_if<std::int64_t>(&v_)) {
    out += std::to_string(*i);
  } else if (auto* s = std::get_if<std::string>(&v_)) {
    escape(out, *s);
  } else if (auto* a = std::get_if<Array>(&v_)) {
    if (a->empty()) {
      out += "[]";
    } else if (is_scalar(*a)) {  // short arrays of numbers on one line
      out += '[';
      for (std::size_t k = 0; k < a->size(); ++k) {
        if (k) out += ", ";
        (*a)[k].dump_to(out, indent, level + 1);
      }
      out += ']';
    } else {
      out += "[\n";
      for (std::size_t k = 0; k < a->size(); ++k) {
        out += pad;
        (*a)[k].dump_to(out, indent, level + 1);
        out += k + 1 < a->size() ? ",\n" : "\n";
      }
      out += end_pad + "]";
    }
  } else {
    const auto& o = std::get<Object>(v_);
    if (o.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    for (std::size_t k = 0; k < o.size(); ++k) {
      out += pad;
      escape(out, o[k].first);
      out += ": ";
      o[k].second.dump_to(out, indent, level + 1);
      out += k + 1 < o.size() ? ",\n" : "\n";
    }
    out += end_pad + "}";
  }
}

std::string Json::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  out += '\n';
  return out;
}

namespace {
bool is_scalar(const Json::Array& a) {
  if (a.size() > 16) return false;
  for (const Json& j : a) {
    const std::string s = j.dump(0);
    if (s.front() == '{' || s.front() == '[') return false;
  }
  return true;
}
}  // namespace

}  // namespace demix
