// The mesh bodies of a scenario: their STL files read and checked once the
// scenario is read (scale, offset, the domain at the body's pose at t = 0),
// and what `demix validate` and `demix run` report about them.
#pragma once

#include <string>
#include <vector>

#include "demix/scenario/scenario.hpp"

namespace demix {

/// Reads the STL file of every body that has a `mesh` (io/stl.hpp) and
/// stores it in the body (Body::shape). Throws InputError (naming the file
/// and the body) for an unreadable or invalid file, or a mesh that lies
/// wholly outside the domain; a mesh partly outside is a warning.
void load_body_meshes(Scenario& sc);

/// One line per mesh body: its file, triangle count, bounding box at t = 0
/// (world frame), closure and motion.
std::vector<std::string> mesh_summaries(const Scenario& sc);

/// The warnings of reading the meshes (dropped triangles, parts outside the
/// domain), one line each, naming the file.
std::vector<std::string> mesh_warnings(const Scenario& sc);

/// "rotate about [0, 0, 1] through [0.1, 0.1, 0] at 1.5 rad/s (spin-up 0.5 s)",
/// "triangle along [...] at 0.05 m/s over 0.03 m", ...
std::string motion_summary(const Motion& m);

}  // namespace demix
