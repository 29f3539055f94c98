#include "geometry/wall.hpp"

#include <cmath>

namespace rockdem {

ClosestPoint<3> closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    // Barycentric classification of p against the vertex, edge and face regions of the triangle.
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const real d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return {a, Feature::Vertex0};
    const Vec3 bp = p - b;
    const real d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return {b, Feature::Vertex1};
    const real vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return {a + (d1 / (d1 - d3)) * ab, Feature::Edge01};
    const Vec3 cp = p - c;
    const real d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return {c, Feature::Vertex2};
    const real vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return {a + (d2 / (d2 - d6)) * ac, Feature::Edge20};
    const real va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), Feature::Edge12};
    const real denom = 1.0 / (va + vb + vc);
    return {a + (vb * denom) * ab + (vc * denom) * ac, Feature::Face};
}

real distance2_to_triangle(const Vec3& p, const std::array<Vec3, 3>& t) {
    return norm2(closest_point_on_triangle(p, t[0], t[1], t[2]).point - p);
}

bool same_mesh_spot(const MeshTouch& a, const std::array<Vec3, 3>& a_triangle, const MeshTouch& b,
                    const std::array<Vec3, 3>& b_triangle, real tolerance) {
    // Both directions: a point on a shared edge computed from one triangle lies on the other only to
    // rounding, and the relation must be symmetric for "exactly one is kept" to hold.
    const real tol2 = tolerance * tolerance;
    return distance2_to_triangle(a.point, b_triangle) <= tol2 || distance2_to_triangle(b.point, a_triangle) <= tol2;
}

bool mesh_contact_yields(const MeshTouch& c, const std::array<Vec3, 3>& c_triangle, const MeshTouch& other,
                         const std::array<Vec3, 3>& other_triangle, real tolerance) {
    if (c.feature == Feature::Face || other.primitive == c.primitive) return false;
    if (!same_mesh_spot(c, c_triangle, other, other_triangle, tolerance)) return false;
    // A face holding c's point is as close as c up to the tolerance (its closest point is the minimum over
    // a triangle that contains c's point), so it wins without a distance comparison that rounding could
    // tip; between edge and vertex contacts (distance, primitive) is a strict total order.
    if (other.feature == Feature::Face) return true;
    return other.distance < c.distance || (other.distance == c.distance && other.primitive < c.primitive);
}

Vec2 rotate(const Vec2& v, real angle) {
    const real cs = std::cos(angle), sn = std::sin(angle);
    return Vec2{{cs * v[0] - sn * v[1], sn * v[0] + cs * v[1]}};
}

Vec3 rotate(const Vec3& v, const Vec3& rotation_vector) {
    const real angle = norm(rotation_vector);
    if (angle == 0) return v;
    const Vec3 k = rotation_vector / angle;
    const real cs = std::cos(angle), sn = std::sin(angle);
    return v * cs + cross(k, v) * sn + k * (dot(k, v) * (1 - cs));
}

void move_primitive(WallPrimitive<2>& w, const Vec2& centre, real rotation, const Vec2& shift) {
    const int n = w.kind == PrimitiveKind::Segment ? 2 : 1;
    for (int k = 0; k < n; ++k) w.vertex[k] = centre + rotate(w.vertex[k] - centre, rotation) + shift;
    if (w.kind == PrimitiveKind::Plane) w.normal = rotate(w.normal, rotation);
}

void move_primitive(WallPrimitive<3>& w, const Vec3& centre, const Vec3& rotation, const Vec3& shift) {
    const int n = w.kind == PrimitiveKind::Triangle ? 3 : (w.kind == PrimitiveKind::Segment ? 2 : 1);
    for (int k = 0; k < n; ++k) w.vertex[k] = centre + rotate(w.vertex[k] - centre, rotation) + shift;
    if (w.kind == PrimitiveKind::Plane) w.normal = rotate(w.normal, rotation);
}

void link_polyline(std::vector<WallPrimitive<2>>& primitives, Index first, Index count, bool closed) {
    for (Index k = 0; k < count; ++k) {
        auto& s = primitives[std::size_t(first + k)];
        s.neighbour[0] = k > 0 ? first + k - 1 : (closed ? first + count - 1 : -1);
        s.neighbour[1] = k + 1 < count ? first + k + 1 : (closed ? first : -1);
    }
}

}  // namespace rockdem
