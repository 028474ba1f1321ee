// What a mesh encloses: whether it is closed, the signed volume its winding
// gives, and whether a point lies inside it (the generalised winding number).
// Random placement keeps spheres out of closed solid bodies (a blade) and
// lets them fill a closed container (a drum wound with its normals inward).
#pragma once

#include "demix/geometry/mesh.hpp"

namespace demix {

enum class MeshClosure : unsigned char {
  kOpen,       ///< has boundary or non-manifold edges, or an inconsistent winding
  kSolid,      ///< closed, normals outward (positive volume): its inside is solid
  kContainer,  ///< closed, normals inward (negative volume): its inside is free space
};
const char* mesh_closure_name(MeshClosure c);

/// The volume the triangles enclose by their winding (divergence theorem),
/// m^3: positive for a closed mesh wound outward, negative inward.
double signed_volume(const TriangleMesh& mesh);

/// Open, a solid or a container (above).
MeshClosure mesh_closure(const TriangleMesh& mesh);

/// The generalised winding number of the mesh about p (body frame): the sum
/// of its triangles' signed solid angles seen from p over 4 pi. For a closed
/// mesh wound outward it is 1 inside and 0 outside, up to rounding (for one
/// wound inward, -1 and 0).
double winding_number(const TriangleMesh& mesh, const Vec3& p);

}  // namespace demix
