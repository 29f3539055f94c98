// Triangle meshes for 3D tools: reading STL files (ASCII and binary) and building the built-in tool shapes
// (a wedge: the 2D drag tool extruded; a conical point-attack pick).
#pragma once

#include <string>
#include <vector>

#include "core/vec.hpp"

namespace rockdem {

struct TriangleMesh {
    std::vector<std::array<Vec3, 3>> triangles;  ///< vertices in order (outward normal by the right-hand rule)
    Vec3 lower() const;                          ///< bounding box
    Vec3 upper() const;
};

/// Reads an STL file, ASCII or binary (told apart by the file size), in the file's length unit times `scale`.
/// Throws InputError naming the file and the fault (truncated, no triangles, non-finite or degenerate data).
TriangleMesh read_stl(const std::string& path, real scale = 1.0);

/// Writes a mesh as binary STL.
void write_stl(const std::string& path, const TriangleMesh& mesh);

/// A conical point-attack pick: a cone of half-angle `tip_half_angle` [rad] with a spherical tip of radius
/// `tip_radius` [m], of length `length` [m], pointing along -z from its apex at the origin (before placing);
/// `segments` facets around.
TriangleMesh conical_pick(real tip_half_angle, real tip_radius, real length, int segments = 24);

}  // namespace rockdem
