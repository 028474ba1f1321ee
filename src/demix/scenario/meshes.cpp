#include "demix/scenario/meshes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numbers>

#include "demix/geometry/mesh_solid.hpp"
#include "demix/io/stl.hpp"

namespace demix {

namespace {

std::string vec(const Vec3& v) {
  return fmt::format("[{:.6g}, {:.6g}, {:.6g}]", v.x, v.y, v.z);
}

/// The world bounding box of the mesh at `pose`.
BoundingBox world_box(const TriangleMesh& m, const Pose& pose) {
  BoundingBox b{pose.to_world(m.vertex(0)), pose.to_world(m.vertex(0))};
  for (std::uint32_t v = 1; v < m.vertex_count(); ++v) {
    const Vec3 x = pose.to_world(m.vertex(v));
    b.lo = {std::min(b.lo.x, x.x), std::min(b.lo.y, x.y), std::min(b.lo.z, x.z)};
    b.hi = {std::max(b.hi.x, x.x), std::max(b.hi.y, x.y), std::max(b.hi.z, x.z)};
  }
  return b;
}

/// "1 flat patch", "2 flat patches".
std::string count_of(std::size_t n, const char* one, const char* many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

}  // namespace

void load_body_meshes(Scenario& sc) {
  for (std::size_t k = 0; k < sc.bodies.size(); ++k) {
    Body& b = sc.bodies[k];
    if (b.mesh.file.empty()) continue;
    StlOptions opt;
    opt.scale = b.mesh.scale;
    opt.offset = b.mesh.offset;
    MeshOptions mesh_options;
    mesh_options.smooth_angle = b.mesh.smooth_angle;
    LoadedMesh lm = load_stl_mesh(b.mesh.file, opt, mesh_options);
    auto shape = std::make_shared<BodyMesh>();
    shape->file = b.mesh.file;
    shape->binary = lm.binary;
    shape->report = std::move(lm.report);
    shape->mesh = std::move(lm.mesh);
    shape->closed_solid = mesh_closure(shape->mesh) == MeshClosure::kSolid;
    shape->warnings = shape->report.warnings;
    const std::string what = fmt::format("{} (body[{}] \"{}\")", b.mesh.file, k, b.name);
    const std::string w =
        require_in_domain(shape->mesh, b.motion.pose(0.0), Vec3{}, sc.domain.size, what);
    if (!w.empty()) shape->warnings.push_back(w);
    b.shape = std::move(shape);
  }
}

std::string motion_summary(const Motion& m) {
  switch (m.type) {
    case Motion::Type::kStatic:
      return "static";
    case Motion::Type::kTriangle:
      return fmt::format("triangle along {} at {:.6g} m/s over {:.6g} m", vec(m.direction), m.speed,
                         m.travel);
    case Motion::Type::kSine:
      return fmt::format("sine along {}: {:.6g} m at {:.6g} Hz, phase {:.6g} rad", vec(m.direction),
                         m.amplitude, m.frequency, m.phase);
    case Motion::Type::kRotate:
      return fmt::format("rotate about {} through {} at {:.6g} rad/s{}", vec(m.axis), vec(m.center),
                         m.angular_velocity,
                         m.spin_up > 0 ? fmt::format(" (spin-up {:.6g} s)", m.spin_up) : "");
  }
  return "?";
}

std::vector<std::string> mesh_summaries(const Scenario& sc) {
  std::vector<std::string> out;
  for (const Body& b : sc.bodies) {
    if (!b.shape) continue;
    const TriangleMesh& m = b.shape->mesh;
    const BoundingBox box = world_box(m, b.motion.pose(0.0));
    const MeshReport& r = b.shape->report;
    std::string dropped;
    if (r.degenerate + r.duplicates > 0)
      dropped = fmt::format(", {} degenerate and {} repeated dropped", r.degenerate, r.duplicates);
    out.push_back(
        fmt::format("{}: {} ({}), {}{}, {}, {}, {} ({} within {:.3g} deg), {}; box {} .. {} m; {}",
                    b.name, b.shape->file, b.shape->binary ? "binary" : "ASCII",
                    count_of(m.triangle_count(), "triangle", "triangles"), dropped,
                    count_of(m.vertex_count(), "vertex", "vertices"),
                    count_of(m.patch_count(), "flat patch", "flat patches"),
                    count_of(r.smooth_surfaces, "smooth surface", "smooth surfaces"),
                    count_of(r.smooth_creases, "crease", "creases"),
                    m.smooth_angle() * 180.0 / std::numbers::pi, mesh_closure_name(mesh_closure(m)),
                    vec(box.lo), vec(box.hi), motion_summary(b.motion)));
  }
  return out;
}

std::vector<std::string> mesh_warnings(const Scenario& sc) {
  std::vector<std::string> out;
  for (const Body& b : sc.bodies)
    if (b.shape) out.insert(out.end(), b.shape->warnings.begin(), b.shape->warnings.end());
  return out;
}

}  // namespace demix
