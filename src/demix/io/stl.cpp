#include "demix/io/stl.hpp"

#include <fmt/format.h>

#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "demix/core/error.hpp"

namespace demix {

namespace {

constexpr std::size_t kHeader = 84;       ///< 80-byte header + uint32 triangle count
constexpr std::size_t kRecord = 50;       ///< normal, 3 vertices (12 float32), uint16
constexpr std::size_t kTextProbe = 4096;  ///< bytes looked at to tell text from binary

/// A token as quoted in a message: at most 32 characters, anything but
/// printable ASCII shown as '?'.
std::string quoted(std::string_view t) {
  std::string out;
  for (unsigned char c : t.substr(0, 32))
    out += c >= 0x20 && c < 0x7f ? char(c) : '?';
  return t.size() > 32 ? out + "..." : out;
}

bool same_word(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::tolower(static_cast<unsigned char>(a[k])) != b[k]) return false;
  return true;
}

/// Text starting with the word "solid" (any case), with no byte that text
/// does not hold (NUL and control characters other than white space) in
/// its first bytes.
bool looks_ascii(std::string_view s) {
  for (unsigned char c : s.substr(0, kTextProbe))
    if (c == 0 || (c < 0x20 && !std::isspace(c)) || c == 0x7f) return false;
  std::size_t k = 0;
  while (k < s.size() && std::isspace(static_cast<unsigned char>(s[k])))
    ++k;
  return s.size() - k >= 5 && same_word(s.substr(k, 5), "solid") &&
         (s.size() - k == 5 || std::isspace(static_cast<unsigned char>(s[k + 5])));
}

Vec3 place(const Vec3& x, const StlOptions& o) {
  return x * o.scale + o.offset;
}

/// Whitespace-separated words of a text, with the line each starts on.
class Words {
 public:
  Words(std::string_view s, const std::string& path) : s_(s), path_(path) {}

  /// The next word; empty at the end of the text.
  std::string_view next() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_])))
      line_ += s_[pos_++] == '\n';
    const std::size_t b = pos_;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_])))
      ++pos_;
    return s_.substr(b, pos_ - b);
  }
  /// Skips to the end of the current line (a solid's name may hold spaces).
  void skip_line() {
    while (pos_ < s_.size() && s_[pos_] != '\n')
      ++pos_;
  }
  std::uint32_t line() const { return line_; }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", path_, line_, what));
  }
  void expect(std::string_view word) {
    const std::string_view w = next();
    if (w.empty())
      fail(
          fmt::format("unexpected end of the file where \"{}\" was expected (is the file "
                      "truncated?)",
                      word));
    if (!same_word(w, word)) fail(fmt::format("expected \"{}\", found \"{}\"", word, quoted(w)));
  }
  double number(const char* what, bool finite) {
    const std::string_view w = next();
    if (w.empty())
      fail(fmt::format("unexpected end of the file in a {} (is the file truncated?)", what));
    double v = 0.0;
    const char* end = w.data() + w.size();
    const auto [p, ec] = std::from_chars(w.data() + (w[0] == '+'), end, v);
    if (ec != std::errc() || p != end)
      fail(fmt::format("{} coordinate \"{}\" is not a number", what, quoted(w)));
    if (finite && !std::isfinite(v))
      fail(fmt::format("{} coordinate \"{}\" is not a finite number", what, quoted(w)));
    return v;
  }

 private:
  std::string_view s_;
  const std::string& path_;
  std::size_t pos_ = 0;
  std::uint32_t line_ = 1;
};

void parse_facet(Words& w, TriangleSoup& soup, const StlOptions& o) {
  const std::uint32_t line = w.line();
  w.expect("normal");
  for (int k = 0; k < 3; ++k)
    w.number("facet normal", false);  // not used: the winding gives the normal
  w.expect("outer");
  w.expect("loop");
  std::array<Vec3, 3> t;
  for (Vec3& x : t) {
    w.expect("vertex");
    for (int k = 0; k < 3; ++k)
      x[k] = w.number("vertex", true);
    x = place(x, o);
    if (!is_finite(x)) w.fail("the vertex is beyond the range of numbers once scaled");
  }
  w.expect("endloop");
  w.expect("endfacet");
  soup.triangles.push_back(t);
  soup.origin.push_back(line);
}

TriangleSoup parse_ascii(std::string_view s, const std::string& path, const StlOptions& o) {
  TriangleSoup soup;
  soup.file = path;
  soup.origin_is_line = true;
  Words w(s, path);
  w.expect("solid");
  w.skip_line();
  for (;;) {
    const std::string_view word = w.next();
    if (word.empty())
      w.fail("unexpected end of the file: \"endsolid\" is missing (is the file truncated?)");
    if (same_word(word, "facet")) {
      parse_facet(w, soup, o);
    } else if (same_word(word, "endsolid")) {
      w.skip_line();
      const std::string_view after = w.next();
      if (after.empty()) break;
      if (!same_word(after, "solid"))
        w.fail(
            fmt::format("expected \"solid\" or the end of the file after \"endsolid\", found "
                        "\"{}\"",
                        quoted(after)));
      w.skip_line();
    } else {
      w.fail(fmt::format("expected \"facet\" or \"endsolid\", found \"{}\"", quoted(word)));
    }
  }
  if (soup.triangles.empty()) throw InputError(fmt::format("{}: the STL file has no facets", path));
  return soup;
}

float float_at(std::string_view s, std::size_t at) {
  std::uint32_t u = 0;
  for (int k = 3; k >= 0; --k)  // little-endian, whatever the machine's order
    u = (u << 8) | static_cast<unsigned char>(s[at + std::size_t(k)]);
  return std::bit_cast<float>(u);
}

TriangleSoup parse_binary(std::string_view s, const std::string& path, std::uint32_t n,
                          const StlOptions& o) {
  if (n == 0) throw InputError(fmt::format("{}: the binary STL file has no triangles", path));
  TriangleSoup soup;
  soup.file = path;
  soup.triangles.resize(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::size_t at = kHeader + kRecord * k + 12;  // past the facet normal
    for (int c = 0; c < 3; ++c) {
      Vec3 x;
      for (int d = 0; d < 3; ++d)
        x[d] = double(float_at(s, at + std::size_t(12 * c + 4 * d)));
      if (!is_finite(x))
        throw InputError(
            fmt::format("{}: triangle {} of {}: a vertex coordinate is not a finite "
                        "number",
                        path, k + 1, n));
      soup.triangles[k][std::size_t(c)] = place(x, o);
      if (!is_finite(soup.triangles[k][std::size_t(c)]))
        throw InputError(
            fmt::format("{}: triangle {} of {}: the vertex is beyond the range of "
                        "numbers once scaled",
                        path, k + 1, n));
    }
  }
  return soup;
}

}  // namespace

TriangleSoup parse_stl(std::string_view bytes, const std::string& path, const StlOptions& o) {
  if (!(o.scale > 0.0) || !std::isfinite(o.scale) || !is_finite(o.offset))
    throw InputError(
        fmt::format("{}: the mesh's scale must be a positive number and its offset "
                    "finite",
                    path));
  if (bytes.empty()) throw InputError(fmt::format("{}: the STL file is empty", path));
  std::uint32_t n = 0;
  std::size_t expected = 0;
  if (bytes.size() >= kHeader) {
    for (int k = 3; k >= 0; --k)
      n = (n << 8) | static_cast<unsigned char>(bytes[80 + std::size_t(k)]);
    expected = kHeader + kRecord * std::size_t(n);
    if (expected == bytes.size()) return parse_binary(bytes, path, n, o);
  }
  if (looks_ascii(bytes)) return parse_ascii(bytes, path, o);
  if (bytes.size() < kHeader)
    throw InputError(
        fmt::format("{}: not an STL file: too short for a binary STL ({} bytes, the "
                    "header alone takes 84) and not ASCII STL (\"solid ...\")",
                    path, bytes.size()));
  if (bytes.size() < expected)
    throw InputError(
        fmt::format("{}: truncated binary STL: its header announces {} triangles "
                    "({} bytes), the file has {} bytes",
                    path, n, expected, bytes.size()));
  throw InputError(
      fmt::format("{}: not a valid binary STL: the file has {} bytes, more than the "
                  "{} its header's {} triangles take",
                  path, bytes.size(), expected, n));
}

TriangleSoup read_stl(const std::string& path, const StlOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a folder, not an STL file", path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the mesh file", path));
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw InputError(fmt::format("{}: cannot read the mesh file", path));
  return parse_stl(bytes, path, options);
}

LoadedMesh load_stl_mesh(const std::string& path, const StlOptions& options,
                         const MeshOptions& mesh_options) {
  const TriangleSoup soup = read_stl(path, options);
  LoadedMesh out;
  out.binary = !soup.origin_is_line;
  out.mesh = TriangleMesh::build(soup, mesh_options, &out.report);
  return out;
}

}  // namespace demix
