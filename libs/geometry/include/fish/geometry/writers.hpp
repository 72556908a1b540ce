// Mesh files for ParaView and CAD: VTK XML PolyData (.vtp) and ASCII STL. A 2D outline is written
// to .vtp as a closed line and to STL as a prism of unit depth (z from -0.5 to 0.5 m): 2D
// quantities are per metre of depth.
#pragma once

#include <filesystem>
#include <string>

#include "fish/geometry/mesh.hpp"

namespace fish::geometry {

void write_vtp(const Mesh& mesh, const std::filesystem::path& file);
void write_stl(const Mesh& mesh, const std::filesystem::path& file, const std::string& name);
// The 2D outline as a closed prism of the given depth (3D triangles, outward).
Mesh extruded(const Mesh& outline, double depth);

}  // namespace fish::geometry
