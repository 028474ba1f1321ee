#include "demix/io/vtk.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "demix/core/error.hpp"
#include "demix/io/atomic_file.hpp"

namespace demix {

namespace {

namespace fs = std::filesystem;

constexpr const char* kByteOrder =
    std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";

/// The appended-data block of a VTK XML file and the DataArray elements that
/// point into it. Each array is stored as a UInt64 byte count followed by the
/// raw values (header_type="UInt64", encoding="raw").
class Appended {
 public:
  /// Adds an array and returns its DataArray element.
  template <class T>
  std::string array(const char* type, const std::string& name, int components,
                    const std::vector<T>& values, bool field = false) {
    const std::uint64_t bytes = values.size() * sizeof(T);
    const std::size_t offset = data_.size();
    append(&bytes, sizeof bytes);
    if (bytes) append(values.data(), bytes);
    const std::string name_attr = name.empty() ? "" : fmt::format(" Name=\"{}\"", name);
    const std::string comp_attr =
        components > 1 ? fmt::format(" NumberOfComponents=\"{}\"", components) : "";
    // Field data (not attached to points or cells) must state its length.
    const std::string tuples_attr =
        field ? fmt::format(" NumberOfTuples=\"{}\"", values.size() / std::size_t(components)) : "";
    return fmt::format("<DataArray type=\"{}\"{}{}{} format=\"appended\" offset=\"{}\"/>\n", type,
                       name_attr, comp_attr, tuples_attr, offset);
  }
  const std::string& data() const { return data_; }

 private:
  void append(const void* p, std::size_t n) { data_.append(static_cast<const char*>(p), n); }
  std::string data_;
};

std::vector<double> flatten(const std::vector<Vec3>& v, const std::vector<std::uint32_t>& order) {
  std::vector<double> out;
  out.reserve(3 * order.size());
  for (std::uint32_t i : order)
    out.insert(out.end(), {v[i].x, v[i].y, v[i].z});
  return out;
}

std::string file_head(const char* type) {
  return fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"{}\" version=\"1.0\" byte_order=\"{}\" "
      "header_type=\"UInt64\">\n<{}>\n",
      type, kByteOrder, type);
}

std::string file_tail(const char* type, const Appended& a) {
  return fmt::format("</{}>\n<AppendedData encoding=\"raw\">\n_{}\n</AppendedData>\n</VTKFile>\n",
                     type, a.data());
}

std::string time_field(Appended& a, double time) {
  return "<FieldData>\n" + a.array("Float64", "TimeValue", 1, std::vector<double>{time}, true) +
         "</FieldData>\n";
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

std::string particles_vtu(const Particles& p, double time) {
  const std::vector<std::uint32_t> order = p.order_by_id();
  const std::size_t n = order.size();
  std::vector<double> radius(n);
  std::vector<std::int64_t> id(n), connectivity(n), offsets(n);
  std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
  for (std::size_t k = 0; k < n; ++k) {
    radius[k] = p.radius[order[k]];
    id[k] = p.id[order[k]];
    connectivity[k] = std::int64_t(k);
    offsets[k] = std::int64_t(k + 1);
  }
  Appended a;
  std::string xml = file_head("UnstructuredGrid");
  xml += time_field(a, time);
  xml += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  xml += "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  xml += a.array("Float64", "radius", 1, radius);
  xml += a.array("Int64", "id", 1, id);
  xml += a.array("Float64", "velocity", 3, flatten(p.v, order));
  xml += a.array("Float64", "angular_velocity", 3, flatten(p.w, order));
  xml += a.array("Float64", "force", 3, flatten(p.force, order));
  xml += "</PointData>\n<Points>\n";
  xml += a.array("Float64", "", 3, flatten(p.x, order));
  xml += "</Points>\n<Cells>\n";
  xml += a.array("Int64", "connectivity", 1, connectivity);
  xml += a.array("Int64", "offsets", 1, offsets);
  xml += a.array("UInt8", "types", 1, types);
  xml += "</Cells>\n</Piece>\n";
  return xml + file_tail("UnstructuredGrid", a);
}

namespace {

/// The polygons of the bodies at the walls' current time.
struct BodyPolys {
  std::vector<double> points, velocity;
  std::vector<std::int64_t> connectivity, offsets;
  std::vector<std::int32_t> body;

  /// One polygon of body b with these world corners; its velocity is the
  /// body's at the polygon's centroid.
  void add(const WallSet& walls, int b, std::initializer_list<Vec3> corners) {
    Vec3 centroid;
    for (const Vec3& c : corners) {
      connectivity.push_back(std::int64_t(points.size() / 3));
      points.insert(points.end(), {c.x, c.y, c.z});
      centroid += c;
    }
    offsets.push_back(std::int64_t(connectivity.size()));
    body.push_back(b);
    const Vec3 bv = walls.body_twist(b).rotating
                        ? walls.body_twist(b).at(centroid * (1.0 / double(corners.size())))
                        : walls.body_velocity(b);
    velocity.insert(velocity.end(), {bv.x, bv.y, bv.z});
  }
};

/// Whether some body is a mesh or rotates: its file then carries each
/// body's pose as field data (the files of other runs stay as they were).
bool has_poses(const WallSet& walls) {
  for (std::size_t b = 0; b < walls.bodies().size(); ++b)
    if (walls.mesh(int(b)) || walls.body_rotates(int(b))) return true;
  return false;
}

/// Field data body_rotation (9 per body, by rows), body_pivot and
/// body_shift (3 per body): x_world = R (x_body - pivot) + pivot + shift.
std::string pose_fields(Appended& a, const WallSet& walls) {
  std::vector<double> rotation, pivot, shift;
  for (std::size_t b = 0; b < walls.bodies().size(); ++b) {
    const Pose& p = walls.body_pose(int(b));
    const Mat3 r = p.rotated ? p.rotation : Mat3{};
    for (const Vec3& row : {r.r0, r.r1, r.r2})
      rotation.insert(rotation.end(), {row.x, row.y, row.z});
    pivot.insert(pivot.end(), {p.pivot.x, p.pivot.y, p.pivot.z});
    const Vec3 sh = p.rotated ? p.shift : walls.body_offset(int(b));
    shift.insert(shift.end(), {sh.x, sh.y, sh.z});
  }
  return a.array("Float64", "body_rotation", 9, rotation, true) +
         a.array("Float64", "body_pivot", 3, pivot, true) +
         a.array("Float64", "body_shift", 3, shift, true);
}

}  // namespace

std::string bodies_vtp(const WallSet& walls, double time) {
  BodyPolys q;
  for (std::size_t k = walls.plane_count(); k < walls.size(); ++k) {
    const WallSet::Element& e = walls.element(k);
    const RectangleShape& r = e.rect;
    const Vec3 u = r.lu * r.eu, v = r.lv * r.ev;
    const Pose& pose = walls.body_pose(e.body);
    if (pose.rotated) {
      const Vec3 o = r.origin;
      q.add(
          walls, e.body,
          {pose.to_world(o), pose.to_world(o + u), pose.to_world(o + u + v), pose.to_world(o + v)});
      continue;
    }
    const Vec3 o = r.origin + walls.body_offset(e.body);
    q.add(walls, e.body, {o, o + u, o + u + v, o + v});
  }
  for (int b : walls.mesh_bodies()) {
    const TriangleMesh& m = *walls.mesh(b);
    const Pose& pose = walls.body_pose(b);
    for (std::uint32_t t = 0; t < m.triangle_count(); ++t) {
      const auto& v = m.triangle(t);
      q.add(walls, b,
            {pose.to_world(m.vertex(v[0])), pose.to_world(m.vertex(v[1])),
             pose.to_world(m.vertex(v[2]))});
    }
  }
  auto& [points, velocity, connectivity, offsets, body] = q;
  Appended a;
  std::string xml = file_head("PolyData");
  if (has_poses(walls)) {
    std::string field = time_field(a, time);
    field.insert(field.size() - std::string("</FieldData>\n").size(), pose_fields(a, walls));
    xml += field;
  } else {
    xml += time_field(a, time);
  }
  xml += fmt::format(
      "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
      "NumberOfPolys=\"{}\">\n",
      points.size() / 3, body.size());
  xml += "<CellData Scalars=\"body\" Vectors=\"velocity\">\n";
  xml += a.array("Int32", "body", 1, body);
  xml += a.array("Float64", "velocity", 3, velocity);
  xml += "</CellData>\n<Points>\n";
  xml += a.array("Float64", "", 3, points);
  xml += "</Points>\n<Polys>\n";
  xml += a.array("Int64", "connectivity", 1, connectivity);
  xml += a.array("Int64", "offsets", 1, offsets);
  xml += "</Polys>\n</Piece>\n";
  return xml + file_tail("PolyData", a);
}

std::string vtk_collection(const std::vector<VtkMoment>& moments) {
  std::string xml = fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" "
      "byte_order=\"{}\">\n<Collection>\n",
      kByteOrder);
  for (const VtkMoment& m : moments) {
    xml += fmt::format(
        "  <DataSet timestep=\"{}\" group=\"\" part=\"0\" name=\"particles\" file=\"{}\"/>\n",
        m.time, xml_escape(m.particles_file));
    if (!m.bodies_file.empty())
      xml += fmt::format(
          "  <DataSet timestep=\"{}\" group=\"\" part=\"1\" name=\"bodies\" file=\"{}\"/>\n",
          m.time, xml_escape(m.bodies_file));
  }
  return xml + "</Collection>\n</VTKFile>\n";
}

VtkSeries::VtkSeries(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(fs::path(dir_) / "vtk", ec);
  if (ec)
    throw RunError(fmt::format("cannot create the folder {}: {}", (fs::path(dir_) / "vtk").string(),
                               ec.message()));
}

std::string VtkSeries::collection_path() const {
  return (fs::path(dir_) / "paraview.pvd").string();
}

void VtkSeries::write(const Particles& p, const WallSet& walls, double time) {
  VtkMoment m;
  m.time = time;
  const std::size_t k = moments_.size();
  m.particles_file = fmt::format("vtk/particles_{:06d}.vtu", k);
  write_file_atomically((fs::path(dir_) / m.particles_file).string(), particles_vtu(p, time));
  if (walls.size() > walls.plane_count() || !walls.mesh_bodies().empty()) {
    m.bodies_file = fmt::format("vtk/bodies_{:06d}.vtp", k);
    write_file_atomically((fs::path(dir_) / m.bodies_file).string(), bodies_vtp(walls, time));
  }
  moments_.push_back(m);
  if (moments_.size() <= 64 || moments_.size() % 64 == 0) finish();
}

void VtkSeries::finish() {
  write_file_atomically(collection_path(), vtk_collection(moments_));
}

}  // namespace demix
