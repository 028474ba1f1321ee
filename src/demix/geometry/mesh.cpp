#include "demix/geometry/mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <numeric>
#include <tuple>
#include <unordered_map>

#include "demix/core/error.hpp"

namespace demix {

namespace {

/// Warnings of one kind named one by one, then counted.
constexpr std::size_t kNamedWarnings = 5;

Vec3 min3(const Vec3& a, const Vec3& b) {
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
Vec3 max3(const Vec3& a, const Vec3& b) {
  return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}

/// The corner of triangle t not on the edge (a, b).
std::uint32_t third(const std::array<std::uint32_t, 3>& t, std::uint32_t a, std::uint32_t b) {
  for (std::uint32_t v : t)
    if (v != a && v != b) return v;
  return t[0];
}

/// True if the triangle walks from a to b (rather than from b to a).
bool walks(const std::array<std::uint32_t, 3>& t, std::uint32_t a, std::uint32_t b) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == a && t[(k + 1) % 3] == b) return true;
  return false;
}

/// Union-find over 0 .. n-1, path halving; a set's root is its lowest member.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), std::uint32_t(0));
  }
  std::uint32_t root(std::uint32_t x) {
    while (parent_[x] != x)
      x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = root(a), b = root(b);
    if (b < a) std::swap(a, b);
    parent_[b] = a;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

}  // namespace

std::string TriangleSoup::where(std::size_t k) const {
  const std::size_t n = k < origin.size() ? origin[k] : k + 1;
  return origin_is_line ? fmt::format("{}:{}", file, n) : fmt::format("{}: triangle {}", file, n);
}

const char* edge_kind_name(EdgeKind k) {
  switch (k) {
    case EdgeKind::kFlat:
      return "flat";
    case EdgeKind::kConvex:
      return "convex";
    case EdgeKind::kConcave:
      return "concave";
    case EdgeKind::kBoundary:
      return "boundary";
    case EdgeKind::kNonManifold:
      return "non-manifold";
  }
  return "?";
}

const char* vertex_kind_name(VertexKind k) {
  switch (k) {
    case VertexKind::kFlat:
      return "flat";
    case VertexKind::kConvex:
      return "convex";
    case VertexKind::kConcave:
      return "concave";
    case VertexKind::kSaddle:
      return "saddle";
    case VertexKind::kBoundary:
      return "boundary";
    case VertexKind::kNonManifold:
      return "non-manifold";
  }
  return "?";
}

/// The steps of TriangleMesh::build, each a function of what the earlier
/// ones made.
struct TriangleMesh::Builder {
  const TriangleSoup& soup;
  const MeshOptions& options;
  MeshReport& report;
  TriangleMesh& m;
  std::vector<std::uint32_t> corner;  ///< welded vertex of each soup corner

  void check_and_bound();
  void weld();
  void keep_triangles();
  void build_edges();
  void build_vertex_fans();
  void grow_patches();
  void classify_edges();
  void classify_vertices();
  void build_chains();
  void fit_planes();
  void join_smooth_surfaces();
};

void TriangleMesh::Builder::check_and_bound() {
  if (soup.triangles.empty())
    throw InputError(fmt::format("{}: the mesh has no triangles", soup.file));
  BoundingBox b{soup.triangles[0][0], soup.triangles[0][0]};
  for (std::size_t k = 0; k < soup.triangles.size(); ++k)
    for (const Vec3& x : soup.triangles[k]) {
      if (!is_finite(x))
        throw InputError(fmt::format("{}: a vertex coordinate is not a finite number ({}, {}, {})",
                                     soup.where(k), x.x, x.y, x.z));
      b.lo = min3(b.lo, x), b.hi = max3(b.hi, x);
    }
  m.bounds_ = b;
  const double diagonal = norm(b.hi - b.lo);
  if (!(diagonal > 0.0) || !std::isfinite(diagonal))
    throw InputError(fmt::format("{}: all vertices of the mesh are at one point", soup.file));
  m.weld_ = options.weld_tolerance * diagonal;
  report.triangles_read = soup.triangles.size();
}

// Corners within the welding distance w of a vertex already made are that
// vertex; otherwise they make a new one. Vertices are made in file order and
// a corner joins the lowest-numbered vertex in reach, found through a hash
// grid of cells of side w (the 27 cells around the corner's own): the result
// depends on the file only, not on the hash table's order.
void TriangleMesh::Builder::weld() {
  const double w = m.weld_;
  struct CellHash {
    std::size_t operator()(const std::array<std::int64_t, 3>& c) const {
      std::uint64_t h = 1469598103934665603ull;
      for (std::int64_t v : c)
        h = (h ^ std::uint64_t(v)) * 1099511628211ull;
      return std::size_t(h);
    }
  };
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::uint32_t>, CellHash> grid;
  const auto cell = [&](const Vec3& x) {
    const Vec3 r = x - m.bounds_.lo;
    return std::array<std::int64_t, 3>{std::int64_t(std::floor(r.x / w)),
                                       std::int64_t(std::floor(r.y / w)),
                                       std::int64_t(std::floor(r.z / w))};
  };
  corner.resize(3 * soup.triangles.size());
  for (std::size_t k = 0; k < corner.size(); ++k) {
    const Vec3& x = soup.triangles[k / 3][k % 3];
    const auto c = cell(x);
    std::uint32_t found = UINT32_MAX;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (std::uint32_t v : it->second)
            if (v < found && norm(m.vertices_[v] - x) <= w) found = v;
        }
    if (found == UINT32_MAX) {
      found = std::uint32_t(m.vertices_.size());
      m.vertices_.push_back(x);
      grid[c].push_back(found);
    } else if (!(m.vertices_[found] == x)) {
      ++report.welded_near;
    }
    corner[k] = found;
  }
  report.vertices = m.vertices_.size();
}

// A triangle is degenerate when welding made two of its corners one vertex,
// or when its height (twice its area over its longest edge) is within the
// welding distance: a corner that close to the opposite edge is on it.
void TriangleMesh::Builder::keep_triangles() {
  std::map<std::array<std::uint32_t, 3>, std::size_t> seen;
  for (std::size_t k = 0; k < soup.triangles.size(); ++k) {
    const std::array<std::uint32_t, 3> t{corner[3 * k], corner[3 * k + 1], corner[3 * k + 2]};
    const Vec3 &a = m.vertices_[t[0]], &b = m.vertices_[t[1]], &c = m.vertices_[t[2]];
    const Vec3 n = cross(b - a, c - a);
    const double longest = std::max({norm(b - a), norm(c - b), norm(a - c)});
    const bool degenerate =
        t[0] == t[1] || t[1] == t[2] || t[2] == t[0] || !(norm(n) > m.weld_ * longest);
    if (degenerate) {
      if (report.degenerate++ < kNamedWarnings)
        report.warnings.push_back(
            fmt::format("{}: degenerate triangle (zero area) dropped", soup.where(k)));
      continue;
    }
    std::array<std::uint32_t, 3> sorted = t;
    std::sort(sorted.begin(), sorted.end());
    const auto [it, fresh] = seen.emplace(sorted, k);
    if (!fresh) {
      if (report.duplicates++ < kNamedWarnings)
        report.warnings.push_back(fmt::format("{}: the same triangle as {}, dropped", soup.where(k),
                                              soup.where(it->second)));
      continue;
    }
    m.triangles_.push_back(t);
    const double len = norm(n);  // divided, not multiplied by 1/len: an axis stays exact
    m.normals_.push_back({n.x / len, n.y / len, n.z / len});
    m.source_.push_back(k < soup.origin.size() ? soup.origin[k] : std::uint32_t(k + 1));
  }
  if (report.degenerate > kNamedWarnings)
    report.warnings.push_back(
        fmt::format("{}: {} degenerate triangles dropped in all", soup.file, report.degenerate));
  if (report.duplicates > kNamedWarnings)
    report.warnings.push_back(
        fmt::format("{}: {} repeated triangles dropped in all", soup.file, report.duplicates));
  if (m.triangles_.empty())
    throw InputError(fmt::format("{}: no triangle of the mesh has a non-zero area", soup.file));
}

// Edges are numbered in ascending (lower vertex, higher vertex) order; each
// lists its triangles in ascending order.
void TriangleMesh::Builder::build_edges() {
  struct Side {
    std::uint32_t lo, hi, tri, k;
  };
  std::vector<Side> sides;
  sides.reserve(3 * m.triangles_.size());
  for (std::uint32_t t = 0; t < m.triangles_.size(); ++t)
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t a = m.triangles_[t][k], b = m.triangles_[t][(k + 1) % 3];
      sides.push_back({std::min(a, b), std::max(a, b), t, k});
    }
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
    return std::tie(x.lo, x.hi, x.tri) < std::tie(y.lo, y.hi, y.tri);
  });
  m.tri_edges_.assign(m.triangles_.size(), {});
  m.edge_start_.assign(1, 0);
  for (std::size_t s = 0; s < sides.size(); ++s) {
    if (s == 0 || sides[s].lo != sides[s - 1].lo || sides[s].hi != sides[s - 1].hi) {
      if (s > 0) m.edge_start_.push_back(std::uint32_t(s));
      Edge e;
      e.v = {sides[s].lo, sides[s].hi};
      m.edges_.push_back(e);
    }
    m.edge_tris_.push_back(sides[s].tri);
    m.tri_edges_[sides[s].tri][sides[s].k] = std::uint32_t(m.edges_.size() - 1);
  }
  m.edge_start_.push_back(std::uint32_t(sides.size()));
  report.edges = m.edges_.size();
}

void TriangleMesh::Builder::build_vertex_fans() {
  m.vertex_start_.assign(m.vertices_.size() + 1, 0);
  for (const auto& t : m.triangles_)
    for (std::uint32_t v : t)
      ++m.vertex_start_[v + 1];
  for (std::size_t v = 0; v < m.vertices_.size(); ++v)
    m.vertex_start_[v + 1] += m.vertex_start_[v];
  m.vertex_tris_.resize(m.vertex_start_.back());
  std::vector<std::uint32_t> fill(m.vertex_start_.begin(), m.vertex_start_.end() - 1);
  for (std::uint32_t t = 0; t < m.triangles_.size(); ++t)  // ascending t: sorted fans
    for (std::uint32_t v : m.triangles_[t])
      m.vertex_tris_[fill[v]++] = t;
}

// A patch grows from its lowest-numbered triangle (the seed), breadth first,
// across edges to triangles whose three vertices lie within the flat
// distance of the seed's plane and which continue the surface beyond the
// edge (their third vertices on opposite sides of it; a sheet folded back
// onto itself does not). Measuring against the seed's plane, not the
// neighbour's, bounds the drift: a finely faceted cylinder is not one patch.
void TriangleMesh::Builder::grow_patches() {
  const double flat = options.flat_tolerance * norm(m.bounds_.hi - m.bounds_.lo);
  const std::uint32_t none = UINT32_MAX;
  m.patch_.assign(m.triangles_.size(), none);
  std::deque<std::uint32_t> queue;
  for (std::uint32_t seed = 0; seed < m.triangles_.size(); ++seed) {
    if (m.patch_[seed] != none) continue;
    const std::uint32_t p = std::uint32_t(m.planes_.size());
    const Vec3 n0 = m.normals_[seed], x0 = m.vertices_[m.triangles_[seed][0]];
    m.planes_.push_back({x0, n0});
    m.patch_[seed] = p;
    queue.assign(1, seed);
    while (!queue.empty()) {
      const std::uint32_t t = queue.front();
      queue.pop_front();
      for (std::uint32_t e : m.tri_edges_[t]) {
        const auto [a, b] = m.edges_[e].v;
        const Vec3 &xa = m.vertices_[a], along = m.vertices_[b] - xa;
        const Vec3 side_t = cross(along, m.vertices_[third(m.triangles_[t], a, b)] - xa);
        for (std::uint32_t u : m.edge_triangles(e)) {
          if (m.patch_[u] != none) continue;
          const auto& tu = m.triangles_[u];
          bool in_plane = true;
          for (std::uint32_t v : tu)
            in_plane = in_plane && std::abs(dot(m.vertices_[v] - x0, n0)) <= flat;
          const Vec3 side_u = cross(along, m.vertices_[third(tu, a, b)] - xa);
          if (!in_plane || !(dot(side_t, side_u) < 0.0)) continue;
          m.patch_[u] = p;
          queue.push_back(u);
        }
      }
    }
  }
  report.patches = m.planes_.size();
}

// Convex or concave as seen from the side the lower-numbered triangle's
// normal points to: convex if the other triangle falls away below its
// plane. With a consistent winding (the two triangles walk the edge in
// opposite directions) this is the solid's outside.
void TriangleMesh::Builder::classify_edges() {
  for (std::uint32_t e = 0; e < m.edges_.size(); ++e) {
    Edge& ed = m.edges_[e];
    const auto tris = m.edge_triangles(e);
    if (tris.size() == 1) {
      ed.kind = EdgeKind::kBoundary;
      ++report.boundary_edges;
      continue;
    }
    if (tris.size() > 2) {
      ed.kind = EdgeKind::kNonManifold;
      ++report.nonmanifold_edges;
      continue;
    }
    const std::uint32_t t1 = tris[0], t2 = tris[1];
    const auto [a, b] = ed.v;
    const bool consistent = walks(m.triangles_[t1], a, b) != walks(m.triangles_[t2], a, b);
    if (!consistent) ++report.inconsistent_edges;
    if (m.patch_[t1] == m.patch_[t2]) {
      ed.kind = EdgeKind::kFlat;
      continue;
    }
    const Vec3 n1 = m.normals_[t1], n2 = consistent ? m.normals_[t2] : -m.normals_[t2];
    const double s = dot(m.vertices_[third(m.triangles_[t2], a, b)] - m.vertices_[a], n1);
    const double turn = std::atan2(norm(cross(n1, n2)), dot(n1, n2));
    ed.kind = s <= 0.0 ? EdgeKind::kConvex : EdgeKind::kConcave;
    ed.angle = s <= 0.0 ? turn : -turn;
  }
}

// Flat: every edge at the vertex is flat and all its triangles are in one
// patch. Otherwise from its non-flat edges: convex, concave, or a saddle if
// both; boundary if any edge is open; non-manifold before all else.
void TriangleMesh::Builder::classify_vertices() {
  m.vertex_kind_.assign(m.vertices_.size(), VertexKind::kFlat);
  for (std::uint32_t v = 0; v < m.vertices_.size(); ++v) {
    bool boundary = false, nonmanifold = false, convex = false, concave = false;
    const auto fan = m.vertex_triangles(v);
    bool one_patch = true;
    for (std::uint32_t t : fan) {
      one_patch = one_patch && m.patch_[t] == m.patch_[fan[0]];
      for (std::uint32_t e : m.tri_edges_[t]) {
        if (m.edges_[e].v[0] != v && m.edges_[e].v[1] != v) continue;
        const EdgeKind k = m.edges_[e].kind;
        boundary = boundary || k == EdgeKind::kBoundary;
        nonmanifold = nonmanifold || k == EdgeKind::kNonManifold;
        convex = convex || k == EdgeKind::kConvex;
        concave = concave || k == EdgeKind::kConcave;
      }
    }
    VertexKind& kind = m.vertex_kind_[v];
    if (fan.empty() || nonmanifold || (!convex && !concave && !boundary && !one_patch))
      kind = VertexKind::kNonManifold;
    else if (boundary)
      kind = VertexKind::kBoundary;
    else if (convex && concave)
      kind = VertexKind::kSaddle;
    else if (convex)
      kind = VertexKind::kConvex;
    else if (concave)
      kind = VertexKind::kConcave;
    else
      kind = VertexKind::kFlat;
  }
}

// A chain is a straight run of non-flat edges between the same patches (a
// crease between two patches, or a rim of one): two such edges meeting at a
// vertex are one chain when they are the vertex's only non-flat edges, the
// vertex's triangles lie in the same patches as theirs, and the far end of
// one lies within the flat distance of the other's line. The vertex then
// belongs to the chain. Chains are numbered by their lowest edge.
void TriangleMesh::Builder::build_chains() {
  const double flat = options.flat_tolerance * norm(m.bounds_.hi - m.bounds_.lo);
  const std::uint32_t none = TriangleMesh::kNone;
  DisjointSets runs(m.edges_.size());
  const auto patches = [&](std::span<const std::uint32_t> tris) {
    std::array<std::uint32_t, 2> p{none, none};
    for (std::uint32_t t : tris) {
      const std::uint32_t q = m.patch_[t];
      if (q == p[0] || q == p[1]) continue;
      if (p[1] != none) return std::array<std::uint32_t, 2>{none, none};  // three or more
      (p[0] == none ? p[0] : p[1]) = q;
    }
    if (p[1] != none && p[1] < p[0]) std::swap(p[0], p[1]);
    return p;
  };
  m.vertex_chain_.assign(m.vertices_.size(), none);
  std::vector<std::array<std::uint32_t, 2>> joined(m.vertices_.size(), {none, none});
  for (std::uint32_t v = 0; v < m.vertices_.size(); ++v) {
    std::array<std::uint32_t, 2> run{none, none};
    int n = 0;
    for (std::uint32_t t : m.vertex_triangles(v))
      for (std::uint32_t e : m.tri_edges_[t]) {
        const Edge& ed = m.edges_[e];
        if ((ed.v[0] != v && ed.v[1] != v) || ed.kind == EdgeKind::kFlat) continue;
        if (e == run[0] || e == run[1]) continue;
        if (n < 2) run[std::size_t(n)] = e;
        ++n;
      }
    if (n != 2) continue;
    const Edge &a = m.edges_[run[0]], &b = m.edges_[run[1]];
    if (a.kind == EdgeKind::kNonManifold || b.kind == EdgeKind::kNonManifold) continue;
    const auto pv = patches(m.vertex_triangles(v));
    if (pv[0] == none || pv != patches(m.edge_triangles(run[0])) ||
        pv != patches(m.edge_triangles(run[1])))
      continue;
    const Vec3 x0 = m.vertices_[a.v[0]], d = m.vertices_[a.v[1]] - x0;
    const Vec3 far = m.vertices_[b.v[0] == v ? b.v[1] : b.v[0]];
    if (!(norm(cross(d, far - x0)) <= flat * norm(d))) continue;
    runs.join(run[0], run[1]);
    joined[v] = run;
  }
  m.edge_chain_.assign(m.edges_.size(), none);
  std::vector<std::uint32_t> number(m.edges_.size(), none);
  for (std::uint32_t e = 0; e < m.edges_.size(); ++e) {  // ascending: numbered by lowest edge
    if (m.edges_[e].kind == EdgeKind::kFlat) continue;
    const std::uint32_t r = runs.root(e);
    if (number[r] == none) number[r] = std::uint32_t(m.chains_++);
    m.edge_chain_[e] = number[r];
  }
  for (std::uint32_t v = 0; v < m.vertices_.size(); ++v)
    if (joined[v][0] != none) m.vertex_chain_[v] = m.edge_chain_[joined[v][0]];
  report.chains = m.chains_;
}

// The patch's plane: the normal of the sum of its triangles' area vectors
// (each turned to the seed's side), through the area-weighted centroid.
// Exact for a patch in a coordinate plane: the normal is a unit axis and
// the centroid's coordinate along it is the plane's.
void TriangleMesh::Builder::fit_planes() {
  std::vector<Vec3> area(m.planes_.size()), moment(m.planes_.size());
  std::vector<double> total(m.planes_.size(), 0.0);
  for (std::uint32_t t = 0; t < m.triangles_.size(); ++t) {
    const std::uint32_t p = m.patch_[t];
    const Vec3 &a = m.vertices_[m.triangles_[t][0]], &b = m.vertices_[m.triangles_[t][1]],
               &c = m.vertices_[m.triangles_[t][2]];
    const Vec3 n = cross(b - a, c - a);
    const double twice = norm(n);
    area[p] += dot(n, m.planes_[p].normal) < 0.0 ? -n : n;
    moment[p] += (a + b + c) * twice;
    total[p] += 3.0 * twice;
  }
  for (std::size_t p = 0; p < m.planes_.size(); ++p) {
    const double len = norm(area[p]);
    m.planes_[p].normal = {area[p].x / len, area[p].y / len, area[p].z / len};
    m.planes_[p].point = {moment[p].x / total[p], moment[p].y / total[p], moment[p].z / total[p]};
  }
}

TriangleMesh TriangleMesh::build(const TriangleSoup& soup, const MeshOptions& options,
                                 MeshReport* report) {
  MeshReport local;
  TriangleMesh m;
  Builder b{soup, options, report ? *report : local, m, {}};
  b.check_and_bound();
  b.weld();
  b.keep_triangles();
  b.build_edges();
  b.build_vertex_fans();
  b.grow_patches();
  b.classify_edges();
  b.classify_vertices();
  b.build_chains();
  b.fit_planes();
  b.join_smooth_surfaces();
  return m;
}

TriangleMesh TriangleMesh::from_indexed(const std::vector<Vec3>& vertices,
                                        const std::vector<std::array<std::uint32_t, 3>>& tris,
                                        const MeshOptions& options, MeshReport* report) {
  TriangleSoup soup;
  soup.file = "(mesh)";
  for (const auto& t : tris)
    soup.triangles.push_back({vertices.at(t[0]), vertices.at(t[1]), vertices.at(t[2])});
  return build(soup, options, report);
}

// Union-find over the smooth creases; each surface takes its lowest patch's
// number.
void TriangleMesh::Builder::join_smooth_surfaces() {
  m.smooth_angle_ = options.smooth_angle;
  DisjointSets surfaces(m.planes_.size());
  for (std::uint32_t e = 0; e < m.edges_.size(); ++e) {
    if (!m.smooth_crease(e)) continue;
    ++report.smooth_creases;
    const auto tris = m.edge_triangles(e);
    surfaces.join(m.patch_[tris[0]], m.patch_[tris[1]]);
  }
  m.surface_.resize(m.planes_.size());
  std::vector<std::uint32_t> size(m.planes_.size(), 0);
  for (std::uint32_t p = 0; p < m.surface_.size(); ++p)
    ++size[m.surface_[p] = surfaces.root(p)];
  for (std::uint32_t n : size)
    report.smooth_surfaces += n >= 2;
}

MeshHit TriangleMesh::closest(std::uint32_t t, const Vec3& p) const {
  const auto& tri = triangles_[t];
  const Vec3& a = vertices_[tri[0]];
  const TriangleClosest c = closest_on_triangle(p, a, vertices_[tri[1]], vertices_[tri[2]]);
  MeshHit h;
  h.triangle = t;
  h.feature = c.feature;
  h.point = c.point;
  switch (c.feature) {
    case TriFeature::kFace:
      h.id = t;
      h.distance = std::abs(dot(p - a, normals_[t]));
      break;
    case TriFeature::kEdge:
      h.id = tri_edges_[t][c.index];
      h.distance = norm(p - c.point);
      break;
    case TriFeature::kVertex:
      h.id = tri[c.index];
      h.distance = norm(p - c.point);
      break;
  }
  return h;
}

BoxCheck check_in_box(const TriangleMesh& mesh, const Pose& pose, const Vec3& lo, const Vec3& hi) {
  BoxCheck c;
  Vec3 wlo = pose.to_world(mesh.vertex(0)), whi = wlo;
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3 x = pose.to_world(mesh.vertex(v));
    wlo = min3(wlo, x), whi = max3(whi, x);
    double out = 0.0;
    for (int k = 0; k < 3; ++k)
      out = std::max({out, lo[k] - x[k], x[k] - hi[k]});
    if (out > 0.0) ++c.vertices_outside;
    c.max_outside = std::max(c.max_outside, out);
  }
  bool meet = true;
  for (int k = 0; k < 3; ++k)
    meet = meet && whi[k] >= lo[k] && wlo[k] <= hi[k];
  c.disjoint = !meet;
  return c;
}

std::string require_in_domain(const TriangleMesh& mesh, const Pose& pose, const Vec3& lo,
                              const Vec3& hi, const std::string& what) {
  const BoxCheck c = check_in_box(mesh, pose, lo, hi);
  if (c.disjoint)
    throw InputError(fmt::format(
        "{}: the mesh lies outside the domain [{}, {}] x [{}, {}] x [{}, {}] m (check the "
        "file's units, scale and offset)",
        what, lo.x, hi.x, lo.y, hi.y, lo.z, hi.z));
  if (c.max_outside > mesh.weld_distance())
    return fmt::format("{}: {} of the mesh's {} vertices lie outside the domain, by up to {:.6g} m",
                       what, c.vertices_outside, mesh.vertex_count(), c.max_outside);
  return {};
}

}  // namespace demix
