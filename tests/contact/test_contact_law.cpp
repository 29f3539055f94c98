// The pieces of the contact law that the pair loop leans on: the tangential spring carried into the new
// contact plane (2D has its own, cheaper form, which must agree with the general one), and the spring energy
// computed from what a slot keeps (F_n and u_t) instead of in every step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "contact/brittle.hpp"

namespace rockdem::test {
namespace {

/// The general rule, written out: remove the normal part, restore the length.
template <int D>
Vec<D> general_rotation(const Vec<D>& u, const Vec<D>& n) {
    const real len2 = norm2(u);
    if (len2 == 0) return u;
    const Vec<D> v = u - dot(u, n) * n;
    const real v2 = norm2(v);
    return v2 == 0 ? Vec<D>{} : v * std::sqrt(len2 / v2);
}

TEST(ContactLaw, TwoDimensionalSpringKeptAlongTheTangentAgreesWithTheGeneralRule) {
    // A 2D slot keeps its spring as s, the length along t = (-n_y, n_x), and carries s over unchanged when the
    // pair turns. The general rule (remove the normal part, restore the length) applied to the vector s t(n_old)
    // must give s t(n_new).
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<real> angle(0, 2 * std::numbers::pi), small(-0.05, 0.05), length(1e-9, 1e-4);
    real worst = 0;
    for (int trial = 0; trial < 10000; ++trial) {
        const real a = angle(rng), turn = small(rng), l = length(rng);
        const Vec2 n_old{{std::cos(a), std::sin(a)}}, n_new{{std::cos(a + turn), std::sin(a + turn)}};
        const real s = trial % 2 ? l : -l;
        const Vec2 u = in_contact_plane(s, n_old);  // a spring in the old contact plane
        const real kept = rotate_into_contact_plane(s, n_new);
        ASSERT_EQ(kept, s);
        const Vec2 fast = in_contact_plane(kept, n_new), slow = general_rotation<2>(u, n_new);
        worst = std::max(worst, norm(fast - slow) / l);
        ASSERT_NEAR(norm(fast), l, 1e-15 * l);          // length kept
        ASSERT_NEAR(dot(fast, n_new), 0.0, 1e-15 * l);  // in the new plane
        ASSERT_GT(dot(fast, u), 0.0);                   // turned with the pair, not flipped
    }
    EXPECT_LT(worst, 1e-14);
    // n x t = 1, so that the torque of F = F_n n + F_T t about a point on the line of n is its lever times F_T.
    EXPECT_NEAR(cross(Vec2{{0.6, 0.8}}, tangent_of(Vec2{{0.6, 0.8}})), 1.0, 1e-15);
    // Swapping i and j turns n, u_t and t round: the length along t stays.
    const Vec2 n{{0.6, 0.8}};
    const Vec2 u = in_contact_plane(2.5e-6, n);
    EXPECT_NEAR(tangential_part(Vec2(-1.0 * u), Vec2(-1.0 * n)), 2.5e-6, 1e-21);
    // A degenerate 3D spring: one along the normal has no tangential part left.
    EXPECT_EQ(norm(rotate_into_contact_plane(Vec3{{0, 0, 3e-6}}, Vec3{{0, 0, 1}})), 0.0);
}

TEST(ContactLaw, ThreeDimensionalSpringRotationKeepsLengthAndPlane) {
    const Vec3 n{{0.6, 0.0, 0.8}};
    const Vec3 u{{1e-6, 2e-6, 0.5e-6}};
    const Vec3 r = rotate_into_contact_plane(u, n);
    EXPECT_NEAR(norm(r), norm(u), 1e-15 * norm(u));
    EXPECT_NEAR(dot(r, n), 0.0, 1e-15 * norm(u));
}

TEST(ContactLaw, ThreeDimensionalSpringRotationSeriesMatchesTheExactFactor) {
    // A spring in the plane of normal n0, brought into the plane of n turned by an angle a: the series for
    // small e = (u.n)^2/|u|^2 (below 1e-6: a < 1e-3 rad) and the exact sqrt(|u|^2/|v|^2) above must both keep
    // |u| and lie in the new plane, and agree with the exact factor to rounding on either side of the switch.
    std::mt19937_64 gen(7);
    std::uniform_real_distribution<real> unit(-1.0, 1.0);
    real worst_length = 0, worst_plane = 0, worst_exact = 0;
    for (real a : {1e-9, 1e-6, 1e-4, 9.9e-4, 1.01e-3, 1e-2, 0.3}) {
        for (int trial = 0; trial < 200; ++trial) {
            Vec3 n0{{unit(gen), unit(gen), unit(gen)}};
            n0 = n0 / norm(n0);
            Vec3 t{{unit(gen), unit(gen), unit(gen)}};
            t = t - dot(t, n0) * n0;
            t = t / norm(t);
            const Vec3 u = 2.5e-6 * (std::cos(0.7 * trial) * t + std::sin(0.7 * trial) * cross(n0, t));
            const Vec3 axis = cross(n0, t);  // turn n0 towards t by a
            const Vec3 n = std::cos(a) * n0 + std::sin(a) * cross(axis, n0);
            const Vec3 r = rotate_into_contact_plane(u, n);
            const Vec3 v = u - dot(u, n) * n;
            const Vec3 exact = v * std::sqrt(norm2(u) / norm2(v));
            worst_length = std::max(worst_length, std::abs(norm(r) - norm(u)) / norm(u));
            worst_plane = std::max(worst_plane, std::abs(dot(r, n)) / norm(u));
            worst_exact = std::max(worst_exact, norm(r - exact) / norm(u));
        }
    }
    EXPECT_LT(worst_length, 1e-15);
    EXPECT_LT(worst_plane, 1e-15);
    EXPECT_LT(worst_exact, 1e-15);
}

TEST(ContactLaw, SpringEnergyFromTheSlotState) {
    ContactParams p;
    p.normal_stiffness = 2e10, p.shear_stiffness = 1e10;
    // A bond stretched by 1 um and sheared by (3, 4) um: F_n = 2e4, |u_t| = 5 um.
    EXPECT_DOUBLE_EQ(spring_energy<3>(p, 2e4, Vec3{{3e-6, 4e-6, 0}}), 0.5 * 2e10 * 1e-12 + 0.5 * 1e10 * 25e-12);
    EXPECT_DOUBLE_EQ(spring_energy<2>(p, 2e4, -5e-6), 0.5 * 2e10 * 1e-12 + 0.5 * 1e10 * 25e-12);
    // The energy the law leaves in a sliding contact is |F_T|^2 / (2 k_t) at the Coulomb limit.
    p.friction_coefficient = 0.5;
    ContactGeometry<2> g;
    g.normal = Vec2{{1, 0}}, g.distance = 1.999e-3, g.contact_distance = 2e-3;  // 1 um overlap: F_n = -2e4
    g.tangential_increment = 10e-6;  // along t = (0, 1), far beyond the limit
    real u = 0;
    std::uint8_t state = 0;
    const auto r = elastic_brittle_contact<2>(p, g, 0.0, u, state);
    const real limit = 0.5 * 2e4;
    EXPECT_NEAR(std::abs(r.force_on_i[1]), limit, 1e-9 * limit);
    EXPECT_NEAR(spring_energy<2>(p, r.normal_force, u), 0.5 * 2e10 * 1e-12 + limit * limit / (2 * 1e10), 1e-12);
}

}  // namespace
}  // namespace rockdem::test
