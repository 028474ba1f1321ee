// Small meshes built in code for the geometry tests.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "demix/geometry/mesh.hpp"

namespace demix::test {

/// Vertices and index triples, before a TriangleMesh is made of them.
struct Indexed {
  std::vector<Vec3> v;
  std::vector<std::array<std::uint32_t, 3>> t;

  std::uint32_t add(const Vec3& x) {
    v.push_back(x);
    return std::uint32_t(v.size() - 1);
  }
  TriangleMesh mesh(const MeshOptions& o = {}, MeshReport* r = nullptr) const {
    return TriangleMesh::from_indexed(v, t, o, r);
  }
};

/// A grid of n x m squares, each split into two triangles along the same
/// diagonal, spanning origin + [0, 1] du + [0, 1] dv: every inner vertex is
/// shared by six triangles. Normals along du x dv.
inline void add_grid(Indexed& g, const Vec3& origin, const Vec3& du, const Vec3& dv, int n, int m) {
  const std::uint32_t base = std::uint32_t(g.v.size());
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= n; ++i)
      g.add(origin + du * (double(i) / n) + dv * (double(j) / m));
  const auto id = [&](int i, int j) { return base + std::uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      g.t.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
      g.t.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
}

/// The floor y = 0 over [0, L] x [0, L] in x and z, n x n squares, normal +y.
inline Indexed floor_grid(double L, int n) {
  Indexed g;
  add_grid(g, {0, 0, 0}, {0, 0, L}, {L, 0, 0}, n, n);
  return g;
}

/// The box [lo, hi], each face an n x n grid, normals outward (or inward).
inline Indexed box(const Vec3& lo, const Vec3& hi, int n, bool outward = true) {
  Indexed g;
  const Vec3 d = hi - lo;
  const Vec3 X{d.x, 0, 0}, Y{0, d.y, 0}, Z{0, 0, d.z};
  // Each face: origin, du, dv with du x dv outward.
  add_grid(g, lo, Z, Y, n, n);      // x = lo, normal -x
  add_grid(g, lo + X, Y, Z, n, n);  // x = hi, normal +x
  add_grid(g, lo, X, Z, n, n);      // y = lo, normal -y
  add_grid(g, lo + Y, Z, X, n, n);  // y = hi, normal +y
  add_grid(g, lo, Y, X, n, n);      // z = lo, normal -z
  add_grid(g, lo + Z, X, Y, n, n);  // z = hi, normal +z
  if (!outward)
    for (auto& t : g.t)
      std::swap(t[1], t[2]);
  return g;
}

/// All triangle numbers of a mesh.
inline std::vector<std::uint32_t> all_triangles(const TriangleMesh& m) {
  std::vector<std::uint32_t> c(m.triangle_count());
  for (std::uint32_t t = 0; t < c.size(); ++t)
    c[t] = t;
  return c;
}

/// The triangles within `reach` of p, as a neighbour list gives them.
inline std::vector<std::uint32_t> near(const TriangleMesh& m, const Vec3& p, double reach) {
  std::vector<std::uint32_t> c;
  for (std::uint32_t t = 0; t < m.triangle_count(); ++t)
    if (m.closest(t, p).distance < reach) c.push_back(t);
  return c;
}

/// An open tube about the z axis through (cx, cy): n facets around (each
/// split into two triangles), from z0 to z1, its vertices at radius R and
/// angles -pi/2 + (k + 1/2) 2 pi / n, so that a facet's middle lies at the
/// bottom (y = cy - R cos(pi/n)). Normals inward (a drum's wall).
inline Indexed tube(double cx, double cy, double R, double z0, double z1, int n) {
  Indexed g;
  for (int k = 0; k < n; ++k) {
    const double a = -0.5 * 3.14159265358979323846 + (k + 0.5) * 2.0 * 3.14159265358979323846 / n;
    g.add({cx + R * std::cos(a), cy + R * std::sin(a), z0});
    g.add({cx + R * std::cos(a), cy + R * std::sin(a), z1});
  }
  for (int k = 0; k < n; ++k) {
    const std::uint32_t a0 = std::uint32_t(2 * k), a1 = a0 + 1;
    const std::uint32_t b0 = std::uint32_t(2 * ((k + 1) % n)), b1 = b0 + 1;
    // Going counter-clockwise (k up) seen from +z, (b - a) x (+z) points out:
    // wind the other way for inward normals.
    g.t.push_back({a0, a1, b0});
    g.t.push_back({b0, a1, b1});
  }
  return g;
}

}  // namespace demix::test
