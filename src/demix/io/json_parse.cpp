// Json::parse and the accessors that read a value: a recursive-descent
// reader of RFC 8259 JSON, for the small records demix writes and reads back.
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>

#include "demix/core/error.hpp"
#include "demix/io/json.hpp"

namespace demix {

namespace {

class Reader {
 public:
  Reader(std::string_view text, const std::string& name) : s_(text), name_(name) {}

  Json document() {
    Json j = value(0);
    space();
    if (i_ < s_.size()) fail("text after the value");
    return j;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    const std::size_t line = 1 + std::size_t(std::count(s_.begin(), s_.begin() + long(i_), '\n'));
    throw InputError(fmt::format("{}:{}: not valid JSON: {}", name_, line, what));
  }
  void space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r'))
      ++i_;
  }
  bool eat(char c) {
    space();
    if (i_ < s_.size() && s_[i_] == c) return ++i_, true;
    return false;
  }
  void expect(char c) {
    if (!eat(c)) fail(fmt::format("expected '{}'", c));
  }
  bool word(std::string_view w) {
    if (s_.substr(i_, w.size()) != w) return false;
    i_ += w.size();
    return true;
  }

  Json value(int depth) {
    if (depth > 64) fail("nested too deeply");
    space();
    if (i_ >= s_.size()) fail("unexpected end");
    const char c = s_[i_];
    if (c == '{') return object(depth);
    if (c == '[') return array(depth);
    if (c == '"') return Json(string());
    if (word("true")) return Json(true);
    if (word("false")) return Json(false);
    if (word("null")) return Json(nullptr);
    return number();
  }

  Json object(int depth) {
    ++i_;
    Json j = Json::object();
    if (eat('}')) return j;
    do {
      space();
      if (i_ >= s_.size() || s_[i_] != '"') fail("expected a key");
      const std::string key = string();
      expect(':');
      j[key] = value(depth + 1);
    } while (eat(','));
    expect('}');
    return j;
  }

  Json array(int depth) {
    ++i_;
    Json j = Json::array();
    if (eat(']')) return j;
    do
      j.push_back(value(depth + 1));
    while (eat(','));
    expect(']');
    return j;
  }

  unsigned hex4() {
    if (i_ + 4 > s_.size()) fail("short \\u escape");
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = s_[i_++];
      const int d = c >= '0' && c <= '9'   ? c - '0'
                    : c >= 'a' && c <= 'f' ? c - 'a' + 10
                    : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                           : -1;
      if (d < 0) fail("bad \\u escape");
      v = v * 16 + unsigned(d);
    }
    return v;
  }

  static void utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += char(cp);
    } else if (cp < 0x800) {
      out += char(0xC0 | (cp >> 6)), out += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += char(0xE0 | (cp >> 12)), out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    } else {
      out += char(0xF0 | (cp >> 18)), out += char(0x80 | ((cp >> 12) & 0x3F));
      out += char(0x80 | ((cp >> 6) & 0x3F)), out += char(0x80 | (cp & 0x3F));
    }
  }

  void escape(std::string& out) {
    if (i_ >= s_.size()) fail("unterminated string");
    const char c = s_[i_++];
    switch (c) {
      case '"':
      case '\\':
      case '/':
        out += c;
        return;
      case 'b':
        out += '\b';
        return;
      case 'f':
        out += '\f';
        return;
      case 'n':
        out += '\n';
        return;
      case 'r':
        out += '\r';
        return;
      case 't':
        out += '\t';
        return;
      case 'u':
        break;
      default:
        fail("bad escape");
    }
    unsigned cp = hex4();
    if (cp >= 0xD800 && cp < 0xDC00 && word("\\u")) {  // a surrogate pair
      const unsigned lo = hex4();
      if (lo < 0xDC00 || lo >= 0xE000) fail("bad surrogate pair");
      cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
    }
    utf8(out, cp);
  }

  std::string string() {
    ++i_;  // the opening quote
    std::string out;
    while (true) {
      if (i_ >= s_.size()) fail("unterminated string");
      const char c = s_[i_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c == '\\')
        escape(out);
      else
        out += c;
    }
  }

  Json number() {
    const std::size_t from = i_;
    if (i_ < s_.size() && s_[i_] == '-') ++i_;
    const auto digits = [&] {
      const std::size_t d = i_;
      while (i_ < s_.size() && s_[i_] >= '0' && s_[i_] <= '9')
        ++i_;
      return i_ > d;
    };
    if (!digits()) fail("expected a value");
    bool integer = true;
    if (i_ < s_.size() && s_[i_] == '.') {
      ++i_, integer = false;
      if (!digits()) fail("bad number");
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_, integer = false;
      if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
      if (!digits()) fail("bad number");
    }
    const std::string text(s_.substr(from, i_ - from));
    if (integer) {
      errno = 0;
      const long long v = std::strtoll(text.c_str(), nullptr, 10);
      if (errno == 0) return Json(std::int64_t(v));
    }
    return Json(std::strtod(text.c_str(), nullptr));
  }

  std::string_view s_;
  const std::string& name_;
  std::size_t i_ = 0;
};

}  // namespace

Json Json::parse(std::string_view text, const std::string& name) {
  return Reader(text, name).document();
}

const Json* Json::find(const std::string& key) const {
  if (const auto* o = std::get_if<Object>(&v_))
    for (const auto& [k, v] : *o)
      if (k == key) return &v;
  return nullptr;
}

const Json::Array* Json::as_array() const {
  return std::get_if<Array>(&v_);
}

const std::string* Json::as_string() const {
  return std::get_if<std::string>(&v_);
}

std::optional<double> Json::as_number() const {
  if (const auto* d = std::get_if<double>(&v_)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v_)) return double(*i);
  return std::nullopt;
}

std::optional<bool> Json::as_bool() const {
  if (const auto* b = std::get_if<bool>(&v_)) return *b;
  return std::nullopt;
}

}  // namespace demix
