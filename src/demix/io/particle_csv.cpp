#include "demix/io/particle_csv.hpp"

#include <fmt/format.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unordered_set>

#include "demix/core/error.hpp"
#include "demix/io/atomic_file.hpp"
#include "demix/io/piece_writer.hpp"

namespace demix {

namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

/// A field as quoted in a message: at most 32 characters, anything but
/// printable ASCII shown as '?' (a binary file makes a short message, not
/// a screenful of bytes).
std::string quoted(const std::string& f) {
  std::string out;
  for (unsigned char c : f.substr(0, 32))
    out += c >= 0x20 && c < 0x7f ? char(c) : '?';
  return f.size() > 32 ? out + "..." : out;
}

}  // namespace

Particles read_particle_csv(const std::string& path, double density) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a folder, not a particle file", path));
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the particle file", path));
  return read_particle_csv(in, path, density);
}

Particles read_particle_csv(std::istream& in, const std::string& path, double density) {
  static constexpr std::array<const char*, 11> kColumns = {"id", "radius", "x",  "y",  "z", "vx",
                                                           "vy", "vz",     "wx", "wy", "wz"};
  std::string line;
  std::size_t line_no = 0;
  // Header: the columns in any order, all of them, nothing else.
  std::array<int, 11> column{};
  for (;;) {
    if (!std::getline(in, line))
      throw InputError(fmt::format("{}: the particle file is empty", path));
    ++line_no;
    if (!trim(line).empty()) break;
  }
  {
    const auto names = split(line);
    column.fill(-1);
    for (std::size_t k = 0; k < names.size(); ++k) {
      std::size_t c = 0;
      while (c < kColumns.size() && names[k] != kColumns[c])
        ++c;
      if (c == kColumns.size())
        throw InputError(fmt::format("{}:{}: unknown column \"{}\"; the header must be {}", path,
                                     line_no, quoted(names[k]), kParticleCsvHeader));
      if (column[c] >= 0)
        throw InputError(
            fmt::format("{}:{}: column \"{}\" given twice", path, line_no, quoted(names[k])));
      column[c] = int(k);
    }
    for (std::size_t c = 0; c < kColumns.size(); ++c)
      if (column[c] < 0)
        throw InputError(fmt::format("{}:{}: missing column \"{}\"; the header must be {}", path,
                                     line_no, kColumns[c], kParticleCsvHeader));
  }

  Particles p;
  std::unordered_set<std::int64_t> ids;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const auto fields = split(line);
    if (fields.size() != kColumns.size())
      throw InputError(fmt::format("{}:{}: expected {} fields, found {}", path, line_no,
                                   kColumns.size(), fields.size()));
    std::array<double, 11> v{};
    std::int64_t id = 0;
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      const std::string& f = fields[std::size_t(column[c])];
      if (f.empty())
        throw InputError(fmt::format("{}:{}: {} is empty", path, line_no, kColumns[c]));
      char* end = nullptr;
      errno = 0;
      if (c == 0) {
        id = std::strtoll(f.c_str(), &end, 10);
        if (*end || errno == ERANGE)
          throw InputError(
              fmt::format("{}:{}: id \"{}\" is not an integer", path, line_no, quoted(f)));
        continue;
      }
      v[c] = std::strtod(f.c_str(), &end);
      if (*end || end == f.c_str())
        throw InputError(
            fmt::format("{}:{}: {} \"{}\" is not a number", path, line_no, kColumns[c], quoted(f)));
      if (!std::isfinite(v[c]))
        throw InputError(
            fmt::format("{}:{}: {} is {} (must be finite)", path, line_no, kColumns[c], quoted(f)));
    }
    if (!(v[1] > 0.0))
      throw InputError(
          fmt::format("{}:{}: particle {} has radius {} (must be > 0)", path, line_no, id, v[1]));
    if (!ids.insert(id).second)
      throw InputError(fmt::format("{}:{}: particle id {} appears twice", path, line_no, id));
    p.add(id, v[1], density, {v[2], v[3], v[4]}, {v[5], v[6], v[7]}, {v[8], v[9], v[10]});
  }
  if (in.bad()) throw InputError(fmt::format("{}: read error", path));
  if (p.size() == 0)
    throw InputError(fmt::format("{}: the particle file holds no particles", path));
  return p;
}

namespace {

/// The CSV text, handed to `put` in pieces of about a megabyte.
void put_particle_csv(const Particles& p, const PieceSink& put) {
  PieceWriter out(put);
  out.print("{}\n", kParticleCsvHeader);
  for (std::uint32_t i : p.order_by_id()) {
    const Vec3 &x = p.x[i], &v = p.v[i], &w = p.w[i];
    out.print(
        "{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n",
        p.id[i], p.radius[i], x.x, x.y, x.z, v.x, v.y, v.z, w.x, w.y, w.z);
  }
  out.flush();
}

}  // namespace

std::string particle_csv(const Particles& p) {
  std::string text;
  put_particle_csv(p, [&](std::string_view piece) { text += piece; });
  return text;
}

void write_particle_csv(const std::string& path, const Particles& p) {
  // Streamed: the text of a large bed (about 220 bytes a particle) is never
  // whole in memory.
  write_file_atomically(path, [&](const PieceSink& put) { put_particle_csv(p, put); });
}

}  // namespace demix
