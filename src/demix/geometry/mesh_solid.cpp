#include "demix/geometry/mesh_solid.hpp"

#include <cmath>
#include <numbers>

namespace demix {

const char* mesh_closure_name(MeshClosure c) {
  switch (c) {
    case MeshClosure::kOpen:
      return "open surface";
    case MeshClosure::kSolid:
      return "closed solid";
    case MeshClosure::kContainer:
      return "closed container";
  }
  return "?";
}

double signed_volume(const TriangleMesh& mesh) {
  // Relative to the box's centre, which keeps the terms small.
  const Vec3 o = 0.5 * (mesh.bounds().lo + mesh.bounds().hi);
  double v = 0.0;
  for (std::uint32_t t = 0; t < mesh.triangle_count(); ++t) {
    const auto& k = mesh.triangle(t);
    v += dot(mesh.vertex(k[0]) - o, cross(mesh.vertex(k[1]) - o, mesh.vertex(k[2]) - o));
  }
  return v / 6.0;
}

MeshClosure mesh_closure(const TriangleMesh& mesh) {
  // Closed: every edge has exactly two triangles, which walk it in opposite
  // directions.
  for (std::uint32_t e = 0; e < mesh.edge_count(); ++e) {
    const auto tris = mesh.edge_triangles(e);
    if (tris.size() != 2) return MeshClosure::kOpen;
    const auto& ed = mesh.edge(e);
    int forward = 0;
    for (std::uint32_t t : tris) {
      const auto& v = mesh.triangle(t);
      for (int k = 0; k < 3; ++k)
        forward += v[k] == ed.v[0] && v[(k + 1) % 3] == ed.v[1];
    }
    if (forward != 1) return MeshClosure::kOpen;
  }
  return signed_volume(mesh) > 0.0 ? MeshClosure::kSolid : MeshClosure::kContainer;
}

double winding_number(const TriangleMesh& mesh, const Vec3& p) {
  // Van Oosterom & Strackee (1983): tan(Omega/2) = a . (b x c) /
  // (|a||b||c| + (a.b)|c| + (a.c)|b| + (b.c)|a|), a, b, c the corners from p.
  double sum = 0.0;
  for (std::uint32_t t = 0; t < mesh.triangle_count(); ++t) {
    const auto& k = mesh.triangle(t);
    const Vec3 a = mesh.vertex(k[0]) - p, b = mesh.vertex(k[1]) - p, c = mesh.vertex(k[2]) - p;
    const double la = norm(a), lb = norm(b), lc = norm(c);
    const double num = dot(a, cross(b, c));
    const double den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * std::numbers::pi);
}

}  // namespace demix
