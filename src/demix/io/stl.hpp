// STL files (ASCII and binary) read into triangle soups and meshes, in
// metres: x_m = scale * x_file + offset. Errors are InputErrors naming the
// file and the line (ASCII) or the triangle (binary). Why our own reader and
// not a library: docs/meshes.md.
#pragma once

#include <string>
#include <string_view>

#include "demix/geometry/mesh.hpp"

namespace demix {

struct StlOptions {
  double scale = 1.0;  ///< metres per file unit (> 0)
  Vec3 offset;         ///< m, added after scaling
};

/// Reads an STL file. Binary if its size is that which its header's
/// triangle count gives (84 + 50 n bytes), ASCII if it is text beginning
/// with "solid", otherwise an error (a binary file of the wrong size is
/// reported as truncated, or as longer than its header says). Facet
/// normals are not used: a triangle's normal follows its winding.
TriangleSoup read_stl(const std::string& path, const StlOptions& options = {});

/// The same from the file's bytes; `path` names it in messages.
TriangleSoup parse_stl(std::string_view bytes, const std::string& path,
                       const StlOptions& options = {});

/// A mesh read from an STL file, with what its building found.
struct LoadedMesh {
  TriangleMesh mesh;
  MeshReport report;
  bool binary = false;
};
LoadedMesh load_stl_mesh(const std::string& path, const StlOptions& options = {},
                         const MeshOptions& mesh_options = {});

}  // namespace demix
