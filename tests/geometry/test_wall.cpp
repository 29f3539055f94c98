// Walls and tools: closest points on segments and triangles (every Voronoi region) against hand values,
// rigid rotation, and the shared-vertex rule of 2D polylines: a disc touching the vertex two segments share
// is met once at a convex corner, and twice (once per face) in a concave corner.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "support/world_builder.hpp"

namespace rockdem::test {
namespace {

constexpr real kPi = std::numbers::pi;

template <int D>
void expect_vec_near(const Vec<D>& a, const Vec<D>& b, real tol, const char* what = "") {
    for (int k = 0; k < D; ++k) EXPECT_NEAR(a[k], b[k], tol) << what << ", component " << k;
}

// ---- closest points ----------------------------------------------------------------------------------

TEST(Wall, ClosestPointOnSegment2D) {
    const Vec2 a = v2(0, 0), b = v2(2, 0);
    auto c = closest_point_on_segment<2>(v2(1.5, 3), a, b);
    EXPECT_EQ(c.feature, Feature::Face);
    expect_vec_near(c.point, v2(1.5, 0), 0.0);
    c = closest_point_on_segment<2>(v2(-1, 1), a, b);
    EXPECT_EQ(c.feature, Feature::Vertex0);
    EXPECT_EQ(c.point, a);
    c = closest_point_on_segment<2>(v2(3, -1), a, b);
    EXPECT_EQ(c.feature, Feature::Vertex1);
    EXPECT_EQ(c.point, b);
    // On the border of a vertex region (t = 0 exactly): the vertex.
    c = closest_point_on_segment<2>(v2(0, 5), a, b);
    EXPECT_EQ(c.feature, Feature::Vertex0);
    // A slanted segment: (0,0)-(4,2), point (0,5): t = 10/20 = 1/2, closest (2, 1).
    c = closest_point_on_segment<2>(v2(0, 5), v2(0, 0), v2(4, 2));
    EXPECT_EQ(c.feature, Feature::Face);
    expect_vec_near(c.point, v2(2, 1), 1e-15);
    // A zero-length segment is a point.
    c = closest_point_on_segment<2>(v2(3, 4), v2(1, 1), v2(1, 1));
    EXPECT_EQ(c.feature, Feature::Vertex0);
    EXPECT_EQ(c.point, v2(1, 1));
}

TEST(Wall, ClosestPointOnSegment3D) {
    const Vec3 a = v3(1, 1, 1), b = v3(1, 1, 5);
    auto c = closest_point_on_segment<3>(v3(4, -3, 2), a, b);
    EXPECT_EQ(c.feature, Feature::Face);
    expect_vec_near(c.point, v3(1, 1, 2), 1e-15);
    EXPECT_EQ(closest_point_on_segment<3>(v3(0, 0, 0), a, b).feature, Feature::Vertex0);
    EXPECT_EQ(closest_point_on_segment<3>(v3(0, 0, 9), a, b).feature, Feature::Vertex1);
}

TEST(Wall, ClosestPointOnTriangleEveryRegion) {
    const Vec3 a = v3(0, 0, 0), b = v3(1, 0, 0), c = v3(0, 1, 0);
    struct Case {
        Vec3 p, expected;
        Feature feature;
    };
    const Case cases[] = {
        {v3(0.25, 0.25, 1), v3(0.25, 0.25, 0), Feature::Face},
        {v3(0.1, 0.2, -3), v3(0.1, 0.2, 0), Feature::Face},
        {v3(-1, -1, 0.5), a, Feature::Vertex0},
        {v3(2, -0.5, 0), b, Feature::Vertex1},
        {v3(-0.5, 2, 0.3), c, Feature::Vertex2},
        {v3(0.5, -1, 0.7), v3(0.5, 0, 0), Feature::Edge01},
        {v3(1, 1, 0), v3(0.5, 0.5, 0), Feature::Edge12},
        {v3(0.9, 0.7, 2), v3(0.6, 0.4, 0), Feature::Edge12},
        {v3(-1, 0.5, 3), v3(0, 0.5, 0), Feature::Edge20},
    };
    for (const Case& k : cases) {
        const auto r = closest_point_on_triangle(k.p, a, b, c);
        EXPECT_EQ(int(r.feature), int(k.feature)) << k.p[0] << "," << k.p[1] << "," << k.p[2];
        expect_vec_near(r.point, k.expected, 1e-15, "triangle");
    }
    // A slanted triangle: the corners of the unit simplex. From the origin and from (1,1,1) the closest point
    // is the centroid; from (2,-1,0) it is vertex a = (1,0,0).
    const Vec3 s0 = v3(1, 0, 0), s1 = v3(0, 1, 0), s2 = v3(0, 0, 1);
    for (const Vec3& p : {v3(0, 0, 0), v3(1, 1, 1)}) {
        const auto r = closest_point_on_triangle(p, s0, s1, s2);
        EXPECT_EQ(r.feature, Feature::Face);
        expect_vec_near(r.point, v3(1.0 / 3, 1.0 / 3, 1.0 / 3), 1e-15, "simplex centroid");
    }
    const auto r = closest_point_on_triangle(v3(2, -1, 0), s0, s1, s2);
    EXPECT_EQ(r.feature, Feature::Vertex0);
    EXPECT_EQ(r.point, s0);
}

TEST(Wall, ClosestPointOnTriangleIsTheMinimum) {
    // Random triangles and points: no point of a fine barycentric sample is closer than the answer.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<real> u(-1, 1);
    auto rnd = [&] { return v3(u(rng), u(rng), u(rng)); };
    for (int trial = 0; trial < 200; ++trial) {
        const Vec3 a = rnd(), b = rnd(), c = rnd(), p = 2.0 * rnd();
        const auto r = closest_point_on_triangle(p, a, b, c);
        const real d = norm(r.point - p);
        real best = 1e300;
        const int m = 60;
        for (int i = 0; i <= m; ++i)
            for (int j = 0; i + j <= m; ++j) {
                const Vec3 q = a + (real(i) / m) * (b - a) + (real(j) / m) * (c - a);
                best = std::min(best, norm(q - p));
            }
        EXPECT_LE(d, best + 1e-12) << "trial " << trial;
        // The answer lies on the triangle (in its plane, barycentric coordinates in [0, 1]), so it is no
        // closer than the true minimum either.
        const Vec3 n = cross(b - a, c - a);
        EXPECT_NEAR(dot(r.point - a, n) / norm(n), 0.0, 1e-12);
        const Vec3 e0 = b - a, e1 = c - a, e2 = r.point - a;
        const real d00 = dot(e0, e0), d01 = dot(e0, e1), d11 = dot(e1, e1), d20 = dot(e2, e0), d21 = dot(e2, e1);
        const real denom = d00 * d11 - d01 * d01;
        const real bv = (d11 * d20 - d01 * d21) / denom, bw = (d00 * d21 - d01 * d20) / denom, bu = 1 - bv - bw;
        for (real coord : {bu, bv, bw}) {
            EXPECT_GE(coord, -1e-9) << "trial " << trial;
            EXPECT_LE(coord, 1 + 1e-9) << "trial " << trial;
        }
    }
}

// ---- rotation and rigid motion -----------------------------------------------------------------------

TEST(Wall, Rotate2D) {
    expect_vec_near(rotate(v2(1, 0), kPi / 2), v2(0, 1), 1e-16);
    expect_vec_near(rotate(v2(0, 2), kPi / 2), v2(-2, 0), 1e-15);
    expect_vec_near(rotate(v2(3, 4), kPi), v2(-3, -4), 1e-15);
    expect_vec_near(rotate(v2(1, 1), -kPi / 4), v2(std::sqrt(2.0), 0), 1e-15);
    EXPECT_EQ(rotate(v2(0.3, -0.7), 0.0), v2(0.3, -0.7));
}

TEST(Wall, Rotate3D) {
    expect_vec_near(rotate(v3(1, 0, 0), v3(0, 0, kPi / 2)), v3(0, 1, 0), 1e-16);
    expect_vec_near(rotate(v3(0, 1, 0), v3(kPi / 2, 0, 0)), v3(0, 0, 1), 1e-16);
    expect_vec_near(rotate(v3(0, 0, 1), v3(0, kPi / 2, 0)), v3(1, 0, 0), 1e-16);
    // 120 degrees about (1,1,1) cycles the axes: x -> y -> z -> x.
    const real t = 2 * kPi / 3 / std::sqrt(3.0);
    expect_vec_near(rotate(v3(1, 0, 0), v3(t, t, t)), v3(0, 1, 0), 1e-15);
    expect_vec_near(rotate(v3(0, 1, 0), v3(t, t, t)), v3(0, 0, 1), 1e-15);
    expect_vec_near(rotate(v3(0, 0, 1), v3(t, t, t)), v3(1, 0, 0), 1e-15);
    // A vector along the axis is unchanged; lengths are kept; zero rotation is the identity, bit for bit.
    expect_vec_near(rotate(v3(2, 2, 2), v3(0.3, 0.3, 0.3)), v3(2, 2, 2), 1e-15);
    EXPECT_NEAR(norm(rotate(v3(0.3, -1.2, 2.5), v3(0.7, -0.1, 0.4))), norm(v3(0.3, -1.2, 2.5)), 1e-15);
    EXPECT_EQ(rotate(v3(0.3, -1.2, 2.5), v3(0, 0, 0)), v3(0.3, -1.2, 2.5));
}

TEST(Wall, MovePrimitiveRotatesAboutTheCentreThenShifts) {
    WallPrimitive<2> s;
    s.kind = PrimitiveKind::Segment;
    s.vertex[0] = v2(2, 1), s.vertex[1] = v2(3, 1);
    move_primitive(s, v2(1, 1), kPi / 2, v2(10, 0));
    expect_vec_near(s.vertex[0], v2(11, 2), 1e-15);
    expect_vec_near(s.vertex[1], v2(11, 3), 1e-15);
    WallPrimitive<2> plane;
    plane.kind = PrimitiveKind::Plane;
    plane.vertex[0] = v2(0, 0), plane.normal = v2(0, 1);
    move_primitive(plane, v2(0, 0), kPi / 2, v2(0, 0.5));
    expect_vec_near(plane.normal, v2(-1, 0), 1e-16);
    expect_vec_near(plane.vertex[0], v2(0, 0.5), 0.0);
    WallPrimitive<3> tri;
    tri.kind = PrimitiveKind::Triangle;
    tri.vertex = {v3(1, 0, 0), v3(0, 1, 0), v3(0, 0, 0)};
    move_primitive(tri, v3(0, 0, 0), v3(0, 0, kPi), v3(0, 0, 1));
    expect_vec_near(tri.vertex[0], v3(-1, 0, 1), 1e-15);
    expect_vec_near(tri.vertex[1], v3(0, -1, 1), 1e-15);
    expect_vec_near(tri.vertex[2], v3(0, 0, 1), 1e-15);
}

TEST(Wall, LinkPolylineNeighbours) {
    std::vector<WallPrimitive<2>> prims(5);  // one unrelated primitive, then a chain of 4 at index 1
    link_polyline(prims, 1, 4, false);
    EXPECT_EQ(prims[1].neighbour, (std::array<Index, 2>{-1, 2}));
    EXPECT_EQ(prims[2].neighbour, (std::array<Index, 2>{1, 3}));
    EXPECT_EQ(prims[4].neighbour, (std::array<Index, 2>{3, -1}));
    link_polyline(prims, 1, 4, true);
    EXPECT_EQ(prims[1].neighbour, (std::array<Index, 2>{4, 2}));
    EXPECT_EQ(prims[4].neighbour, (std::array<Index, 2>{3, 1}));
    EXPECT_EQ(prims[0].neighbour, (std::array<Index, 2>{-1, -1}));
}

TEST(Wall, RotatingPolygonTurnsAboutItsCentre) {
    World<2> w = small_world<2>();
    ParticleSpec<2> s;
    s.position = v2(1, 1);  // far away
    s.radius = 1e-3;
    w.add_particle(s);
    const Index tool = w.add_polyline("tool", {v2(0, 0), v2(0.02, 0), v2(0.01, 0.01)}, true, 0);
    w.walls[tool].angular_velocity = 1000.0;  // rad/s
    w.walls[tool].velocity = v2(2.0, 0);
    const Vec2 centre0 = w.walls[tool].centre;
    const Vec2 v0 = w.primitives[0].vertex[0];
    w.run(500);
    const real angle = 1000.0 * w.time(), shift = 2.0 * w.time();
    expect_vec_near(w.walls[tool].centre, centre0 + v2(shift, 0), 1e-15);
    expect_vec_near(w.primitives[0].vertex[0], centre0 + v2(shift, 0) + rotate(v0 - centre0, angle), 1e-14);
    // The chain stays closed: the end of each segment is the start of the next.
    for (int k = 0; k < 3; ++k) expect_vec_near(w.primitives[k].vertex[1], w.primitives[(k + 1) % 3].vertex[0], 1e-15);
}

// ---- the shared-vertex rule in a World ---------------------------------------------------------------

constexpr real kK = 2e10, kRadius = 1e-3;

/// One free disc at x (no friction), the walls added by `add`, one step: the contact forces at x^0.
struct ContactOutcome {
    Vec2 force;          ///< total force on the disc
    long touching = 0;   ///< touching particle-wall contacts
};
template <class AddWalls>
ContactOutcome one_step(const Vec2& x, AddWalls add) {
    World<2> w = small_world<2>();
    add(w);
    ParticleSpec<2> s;
    s.position = x;
    s.radius = kRadius;
    w.add_particle(s);
    w.step();
    ContactOutcome o;
    o.force = w.particles.force[0];
    for (std::size_t k = 0; k < w.wall_contacts.size(); ++k) o.touching += w.wall_contacts.touching(k) ? 1 : 0;
    return o;
}

// A triangle tool (closed polygon), apex (0, 0) up; its faces leave the apex at +-59.04 deg from the
// vertical, so the apex's vertex region is |x| <= 0.6 y.
auto triangle_tool = [](World<2>& w) {
    w.add_polyline("tool", {v2(-5e-3, -3e-3), v2(5e-3, -3e-3), v2(0, 0)}, true, 0);
};

TEST(Wall, DiscOnConvexVertexGetsOneContact) {
    const real delta = 1e-6;  // overlap with the apex
    for (real theta_deg : {0.0, 20.0, -30.0}) {
        const real th = theta_deg * kPi / 180;
        const Vec2 dir = v2(std::sin(th), std::cos(th));
        const ContactOutcome o = one_step((kRadius - delta) * dir, triangle_tool);
        EXPECT_EQ(o.touching, 1) << "theta " << theta_deg;
        // One force k_n delta, along the line from the apex to the centre (not 2 k_n delta).
        expect_vec_near(o.force, kK * delta * dir, 1e-6 * kK * delta, "convex vertex");
    }
    // The same two segments as two separate walls (not linked) would count the vertex twice.
    const ContactOutcome twice = one_step(v2(0, kRadius - delta), [](World<2>& w) {
        w.add_polyline("right", {v2(5e-3, -3e-3), v2(0, 0)}, false, 0);
        w.add_polyline("left", {v2(0, 0), v2(-5e-3, -3e-3)}, false, 0);
    });
    EXPECT_EQ(twice.touching, 2);
    expect_vec_near(twice.force, v2(0, 2 * kK * delta), 1e-6 * kK * delta, "unlinked");
    // An open polyline with a convex corner (a roof): also once.
    const ContactOutcome roof = one_step(v2(0, kRadius - delta), [](World<2>& w) {
        w.add_polyline("roof", {v2(5e-3, -3e-3), v2(0, 0), v2(-5e-3, -3e-3)}, false, 0);
    });
    EXPECT_EQ(roof.touching, 1);
    expect_vec_near(roof.force, v2(0, kK * delta), 1e-6 * kK * delta, "roof");
}

TEST(Wall, DiscNearConvexVertexInFaceRegionGetsTheFaceContactOnly) {
    // At 40 deg from the vertical the disc is in the right face's region (|x| > 0.6 y) and still overlaps the
    // apex: one contact, from the face, with the face's (larger) overlap, along the face normal.
    const real delta = 1e-6, th = 40 * kPi / 180;
    const Vec2 x = (kRadius - delta) * v2(std::sin(th), std::cos(th));
    const Vec2 face_normal = v2(3, 5) / std::sqrt(34.0);  // outward normal of the face (5,-3)-(0,0)
    const real distance = dot(x, face_normal);
    ASSERT_LT(distance, kRadius - delta);
    const ContactOutcome o = one_step(x, triangle_tool);
    EXPECT_EQ(o.touching, 1);
    expect_vec_near(o.force, kK * (kRadius - distance) * face_normal, 1e-6 * kK * (kRadius - distance), "face");
}

TEST(Wall, DiscInConcaveCornerGetsTwoContacts) {
    // An L-shaped open polyline: a vertical face x = 0 down to the corner, then a floor y = 0.
    const real d1 = 1e-6, d2 = 2e-6;
    auto corner = [](World<2>& w) { w.add_polyline("corner", {v2(0, 10e-3), v2(0, 0), v2(10e-3, 0)}, false, 0); };
    const ContactOutcome o = one_step(v2(kRadius - d1, kRadius - d2), corner);
    EXPECT_EQ(o.touching, 2);
    expect_vec_near(o.force, v2(kK * d1, kK * d2), 1e-6 * kK * d2, "concave corner");
    // A V-shaped valley (closed triangle seen from inside would be the same): two faces at +-45 deg.
    auto valley = [](World<2>& w) { w.add_polyline("valley", {v2(-5e-3, 5e-3), v2(0, 0), v2(5e-3, 5e-3)}, false, 0); };
    const real y = (kRadius - d1) * std::sqrt(2.0);  // distance r - d1 from both faces
    const ContactOutcome v = one_step(v2(0, y), valley);
    EXPECT_EQ(v.touching, 2);
    expect_vec_near(v.force, v2(0, 2 * kK * d1 / std::sqrt(2.0)), 1e-5 * kK * d1, "valley");
}

}  // namespace
}  // namespace rockdem::test
