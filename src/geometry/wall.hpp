// Rigid walls and tools. A wall is a rigid body made of primitives: infinite planes (a line in 2D, a plane
// in 3D; particles live on the side the normal points to), line segments (2D: a polyline or polygon is a
// chain of segments; 3D: a bar), and triangles (3D). It moves with a prescribed velocity and optionally
// an angular velocity about its reference point, and records the total force and moment that the
// particles exert on it (the measured platen or cutting force).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace rockdem {

enum class PrimitiveKind : std::uint8_t { Plane, Segment, Triangle };

/// Which part of a primitive is closest to a point.
enum class Feature : std::uint8_t { Face, Vertex0, Vertex1, Vertex2, Edge01, Edge12, Edge20 };

template <int D>
struct WallPrimitive {
    PrimitiveKind kind = PrimitiveKind::Plane;
    std::array<Vec<D>, 3> vertex{};   ///< plane: vertex[0] is a point on it; segment: 0-1; triangle: 0-1-2
    Vec<D> normal{};                  ///< plane: unit outward normal
    Index wall = 0;                   ///< the wall this primitive belongs to
    /// 2D polylines: the segment that shares vertex 0 / vertex 1 with this one (-1: a free end). A particle
    /// near a shared vertex is touched once, not once per segment (see closest_point_on_wall).
    std::array<Index, 2> neighbour{-1, -1};
};

template <int D>
struct Wall {
    std::string name;
    Index material = 0;
    Vec<D> velocity{};             ///< prescribed translational velocity [m/s]
    Spin<D> angular_velocity{};    ///< prescribed angular velocity about `centre` [rad/s]
    Vec<D> centre{};               ///< reference point: centre of rotation and of the recorded moment [m]
    Index first_primitive = 0;
    Index primitive_count = 0;

    // Recorded every step.
    Vec<D> force{};          ///< total force the particles exert on the wall [N] (2D: N/m)
    Spin<D> moment{};        ///< total moment about `centre` [N m] (2D: N m/m)
    Vec<D> displacement{};   ///< displacement of `centre` since the start [m]
    real work = 0;           ///< work done by the wall on the particles since the start [J] (2D: J/m)
};

template <int D>
struct ClosestPoint {
    Vec<D> point;
    Feature feature;
};

/// Closest point of segment a-b to p.
template <int D>
inline ClosestPoint<D> closest_point_on_segment(const Vec<D>& p, const Vec<D>& a, const Vec<D>& b) {
    const Vec<D> ab = b - a;
    const real len2 = norm2(ab);
    const real t = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
    if (t <= 0) return {a, Feature::Vertex0};
    if (t >= 1) return {b, Feature::Vertex1};
    return {a + t * ab, Feature::Face};
}

/// Closest point of triangle a-b-c to p (Voronoi regions of the vertices, edges and face).
ClosestPoint<3> closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// One particle's contact with one triangle of a mesh at one step: what the ownership rule compares.
struct MeshTouch {
    Index primitive = 0;             ///< the triangle (index into World::primitives)
    Vec3 point{};                    ///< its closest point to the particle centre [m]
    Feature feature = Feature::Face; ///< face, edge or vertex region of that point
    real distance = 0;               ///< centre to `point` [m]
};

/// Distance of a contact point to a triangle, squared [m^2].
real distance2_to_triangle(const Vec3& p, const std::array<Vec3, 3>& triangle);

/// Two contacts of one particle with two triangles of one wall describe the same spot of the surface when the
/// closest point of either lies on the other triangle, within `tolerance` [m] (a shared edge or vertex, found
/// from the coordinates alone: a triangle soup from STL needs no topology).
bool same_mesh_spot(const MeshTouch& a, const std::array<Vec3, 3>& a_triangle, const MeshTouch& b,
                    const std::array<Vec3, 3>& b_triangle, real tolerance);

/// The ownership rule of triangle meshes (docs/method.md, "Walls and tools"): a contact at an edge or vertex
/// of its triangle (feature != Face) yields to a contact at the same spot with another triangle of the same
/// wall that is a face contact, or is closer to the centre, or is equally close and lower-numbered. A face
/// contact never yields. Among contacts at one spot exactly one is kept (a face contact, else the minimum of
/// (distance, primitive)), so a shared edge or vertex is felt once.
bool mesh_contact_yields(const MeshTouch& c, const std::array<Vec3, 3>& c_triangle, const MeshTouch& other,
                         const std::array<Vec3, 3>& other_triangle, real tolerance);

/// Move a primitive rigidly: rotate by `rotation` about `centre`, then translate by `shift`.
void move_primitive(WallPrimitive<2>& w, const Vec2& centre, real rotation, const Vec2& shift);
void move_primitive(WallPrimitive<3>& w, const Vec3& centre, const Vec3& rotation, const Vec3& shift);

/// Rotate a vector by an angle (2D) or by a rotation vector (3D, Rodrigues).
Vec2 rotate(const Vec2& v, real angle);
Vec3 rotate(const Vec3& v, const Vec3& rotation_vector);

/// Linear connect a chain of 2D segments (neighbour indices), closing it when `closed`.
void link_polyline(std::vector<WallPrimitive<2>>& primitives, Index first, Index count, bool closed);

}  // namespace rockdem
