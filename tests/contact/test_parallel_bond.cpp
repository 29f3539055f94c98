// The parallel bond (contact/parallel_bond.hpp), kernel by kernel, 2D and 3D: the kinematics of a pair are
// handed to the law directly, so that every force, moment and stress has an exact answer.
//   pure bending, M = kb_n I dtheta; twist, M_t = kb_s J dtheta_t;
//   breakage at exactly sigma_c from a moment alone and from a force alone (just below: intact, just above:
//   broken), and from a twist alone at c;
//   the shear envelope c - sigma_n tan(phi) at two compressive normal stresses and one tensile;
//   objectivity: the same stresses when the whole pair is turned (in one go, and step by step as a rigid body);
//   the i/j swap rules of the history; the energy and the stiffnesses.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contact/parallel_bond.hpp"

namespace rockdem::test {
namespace {

constexpr real kR = 1e-3;                 // both radii [m]
constexpr real kD0 = 2 * kR;              // installed touching
constexpr real kBondKn = 2.5e13;          // kb_n [Pa/m]: a 50 GPa cement over the length 2r
constexpr real kBondKs = 1.0e13;          // kb_s [Pa/m]
constexpr real kSigmaC = 20e6;            // sigma_c [Pa]
constexpr real kCohesion = 40e6;          // c [Pa]
constexpr real kPhiDeg = 30;              // phi [deg]
constexpr real kBelow = 1 - 1e-9, kAbove = 1 + 1e-9;  // just below and just above a strength

ParallelBondParams params(real beta = 1.0, real lambda = 1.0) {
    ParallelBondParams p;
    p.normal_stiffness = 1e9;  // the linear springs (2D: Pa, 3D: N/m; the tests use the same numbers)
    p.shear_stiffness = 0.5e9;
    p.friction_coefficient = 0.5;
    p.radius_multiplier = lambda;
    p.bond_normal_stiffness = kBondKn;
    p.bond_shear_stiffness = kBondKs;
    p.bond_tensile_strength = kSigmaC;
    p.bond_cohesion = kCohesion;
    p.bond_friction_angle = kPhiDeg * std::numbers::pi / 180;
    p.moment_contribution = beta;
    return rockdem::ParallelBond::prepared(p);
}

template <int D>
Vec<D> unit_normal() {
    if constexpr (D == 2)
        return Vec2{{0.6, 0.8}};
    else
        return Vec3{{1.0 / 3, 2.0 / 3, 2.0 / 3}};
}
/// A unit vector of the contact plane of unit_normal<3>.
Vec3 in_plane_3d() { return Vec3{{2.0 / 3, 1.0 / 3, -2.0 / 3}}; }

/// The kinematics of a pair at centre distance d along n (contact distance d0), with the given increments.
template <int D>
PairKinematics<D> kinematics(real d, Tangential<D> du = {}, Spin<D> dtheta = {}, Vec<D> n = unit_normal<D>()) {
    PairKinematics<D> k;
    k.normal = n;
    k.distance = d;
    k.contact_distance = kD0;
    k.lever_i = k.lever_j = 0.5 * d;
    k.tangential_increment = du;
    k.rotation_increment = dtheta;
    return k;
}

/// The bond's state after one step with these kinematics, from a bond installed at kD0 with no history.
template <int D>
ParallelBondUpdate<D> one_step(const ParallelBondParams& p, const PairKinematics<D>& k, real factor = 1.0,
                               ParallelBondHistory<D> h = {}, Tangential<D> u = {}) {
    return parallel_bond_contact<D>(p, k, kR, kR, kD0, factor, u, kBonded, h);
}

template <class Dimension>
class ParallelBond : public ::testing::Test {};
using Dimensions = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;
struct DimensionName {
    template <class T>
    static std::string GetName(int) { return T::value == 2 ? "2D" : "3D"; }
};
TYPED_TEST_SUITE(ParallelBond, Dimensions, DimensionName);

TEST(ParallelBondSection, AreaAndMomentsOfThePatch) {
    // Rb = lambda min(r_i, r_j) = 0.8 x 1 mm. 2D, per metre of thickness: A = 2 Rb, I = (2/3) Rb^3.
    const BondSection s2 = bond_section<2>(0.8, 1.5e-3, 1e-3);
    EXPECT_DOUBLE_EQ(s2.radius, 0.8e-3);
    EXPECT_NEAR(s2.area, 1.6e-3, 1e-18);
    EXPECT_NEAR(s2.inertia, (2.0 / 3.0) * 0.512e-9, 1e-24);
    // 3D: A = pi Rb^2, I = pi Rb^4 / 4, J = pi Rb^4 / 2.
    const BondSection s3 = bond_section<3>(0.8, 1e-3, 1.5e-3);
    EXPECT_NEAR(s3.area, std::numbers::pi * 0.64e-6, 1e-20);
    EXPECT_NEAR(s3.inertia, std::numbers::pi * 0.4096e-12 / 4, 1e-27);
    EXPECT_NEAR(s3.polar, std::numbers::pi * 0.4096e-12 / 2, 1e-27);
    // The stress factors 1/A, Rb/I, Rb/J.
    EXPECT_NEAR(s2.per_area * s2.area, 1.0, 1e-15);
    EXPECT_NEAR(s2.bending_factor * s2.inertia / s2.radius, 1.0, 1e-15);
    EXPECT_NEAR(s3.per_area * s3.area, 1.0, 1e-15);
    EXPECT_NEAR(s3.bending_factor * s3.inertia / s3.radius, 1.0, 1e-15);
    EXPECT_NEAR(s3.twist_factor * s3.polar / s3.radius, 1.0, 1e-15);
}

TYPED_TEST(ParallelBond, PureBendingGivesTheMomentOfTheBendingSpring) {
    constexpr int D = TypeParam::value;
    const ParallelBondParams p = params();
    const BondSection s = bond_section<D>(1.0, kR, kR);
    // Ten steps of a relative rotation of 1e-5 rad about an axis normal to n (2D: the out-of-plane axis).
    Spin<D> dtheta{};
    if constexpr (D == 2)
        dtheta = 1e-5;
    else
        dtheta = 1e-5 * in_plane_3d();
    ParallelBondHistory<D> h;
    Tangential<D> u{};
    std::uint8_t state = kBonded;
    ParallelBondResponse<D> r;
    for (int step = 0; step < 10; ++step) {
        const ParallelBondUpdate<D> c = parallel_bond_contact<D>(p, kinematics<D>(kD0, {}, dtheta), kR, kR, kD0, 1.0, u, state, h);
        r = c.response, h = c.bond, u = c.shear_displacement, state = c.state;
    }
    const real expected = kBondKn * s.inertia * 1e-4;  // M = kb_n I (10 x 1e-5)
    EXPECT_NEAR(norm(r.couple_on_i), expected, 1e-12 * expected);
    if constexpr (D == 2)
        EXPECT_GT(r.couple_on_i, 0.0);  // j turned anticlockwise relative to i: the bond turns i after it
    else
        EXPECT_NEAR(dot(r.couple_on_i, in_plane_3d()), expected, 1e-12 * expected);
    EXPECT_EQ(norm(r.contact.force_on_i), 0.0);
    EXPECT_NEAR(r.stress.tensile, expected * kR / s.inertia, 1e-12 * kBondKn * kR * 1e-4);  // beta M Rb / I = kb_n Rb theta
    EXPECT_EQ(r.stress.shear, 0.0);
    EXPECT_TRUE(state & kBonded);
    EXPECT_TRUE(state & kTouching);
}

TEST(ParallelBond3D, TwistGivesTheMomentOfTheTorsionSpring) {
    const ParallelBondParams p = params(0.5);
    const BondSection s = bond_section<3>(1.0, kR, kR);
    ParallelBondHistory<3> h;
    const Vec3 n = unit_normal<3>();
    ParallelBondResponse<3> r;
    for (int step = 0; step < 4; ++step) {
        const ParallelBondUpdate<3> c = one_step<3>(p, kinematics<3>(kD0, {}, 2.5e-5 * n), 1.0, h);
        r = c.response, h = c.bond;
    }
    const real expected = kBondKs * s.polar * 1e-4;  // M_t = kb_s J theta_t
    EXPECT_NEAR(dot(r.couple_on_i, n), expected, 1e-12 * expected);
    EXPECT_NEAR(norm(r.couple_on_i - dot(r.couple_on_i, n) * n), 0.0, 1e-14 * expected);  // no bending
    EXPECT_NEAR(h.twist_moment, expected, 1e-12 * expected);
    EXPECT_NEAR(r.stress.shear, 0.5 * expected * kR / s.polar, 1e-12 * expected * kR / s.polar);  // beta M_t Rb / J
    EXPECT_EQ(r.stress.tensile, 0.0);
}

TYPED_TEST(ParallelBond, BreaksAtTheTensileStrengthFromAMomentAlone) {
    constexpr int D = TypeParam::value;
    const real beta = 0.5;
    const ParallelBondParams p = params(beta);
    // sigma = beta M Rb / I = beta kb_n Rb theta: sigma_c at theta* = sigma_c / (beta kb_n Rb).
    const real theta_star = kSigmaC / (beta * kBondKn * kR);
    for (const real f : {kBelow, kAbove}) {
        Spin<D> dtheta{};
        if constexpr (D == 2)
            dtheta = f * theta_star;
        else
            dtheta = (f * theta_star) * in_plane_3d();
        const ParallelBondUpdate<D> c = one_step<D>(p, kinematics<D>(kD0, {}, dtheta));
        EXPECT_NEAR(c.response.stress.tensile, f * kSigmaC, 1e-13 * kSigmaC);
        if (f < 1) {
            EXPECT_EQ(c.response.contact.broke, BreakMode::None);
            EXPECT_TRUE(c.state & kBonded);
        } else {
            EXPECT_EQ(c.response.contact.broke, BreakMode::Tensile);
            EXPECT_FALSE(c.state & kBonded);
            // Broken: the touching pair is the frictional contact alone, with no moment and no bond history.
            EXPECT_EQ(norm(c.response.couple_on_i), 0.0);
            EXPECT_EQ(norm(c.bond.bending_moment), 0.0);
        }
    }
    // The strength factor of a bond scales sigma_c: at factor 0.5, half the rotation breaks it.
    Spin<D> half{};
    if constexpr (D == 2)
        half = 0.5 * kAbove * theta_star;
    else
        half = (0.5 * kAbove * theta_star) * in_plane_3d();
    EXPECT_EQ(one_step<D>(p, kinematics<D>(kD0, {}, half), 0.5).response.contact.broke, BreakMode::Tensile);
    EXPECT_EQ(one_step<D>(p, kinematics<D>(kD0, {}, half), 0.5 * kAbove * kAbove).response.contact.broke, BreakMode::None);
}

TYPED_TEST(ParallelBond, BreaksAtTheTensileStrengthFromAForceAlone) {
    constexpr int D = TypeParam::value;
    const ParallelBondParams p = params();
    const BondSection s = bond_section<D>(1.0, kR, kR);
    // sigma = Fb_n / A = kb_n (d - d0): sigma_c at a stretch of sigma_c / kb_n = 0.8 um.
    const real stretch = kSigmaC / kBondKn;
    for (const real f : {kBelow, kAbove}) {
        const ParallelBondUpdate<D> c = one_step<D>(p, kinematics<D>(kD0 + f * stretch));
        EXPECT_NEAR(c.response.stress.tensile, f * kSigmaC, 1e-9 * kSigmaC);  // d - d0 rounds to 1e-13 m of 8e-7
        if (f < 1) {
            EXPECT_EQ(c.response.contact.broke, BreakMode::None);
            // Across the gap only the bond pulls: F_n = kb_n A (d - d0), on i towards j.
            const real fn = kBondKn * s.area * (f * stretch);
            EXPECT_NEAR(c.response.contact.normal_force, fn, 1e-9 * fn);
            EXPECT_NEAR(dot(c.response.contact.force_on_i, unit_normal<D>()), fn, 1e-9 * fn);
            EXPECT_TRUE(c.state & kTouching);
        } else {
            EXPECT_EQ(c.response.contact.broke, BreakMode::Tensile);
            EXPECT_NEAR(c.response.contact.normal_force_at_break, kSigmaC * s.area, 1e-8 * kSigmaC * s.area);
            // Broken across a gap: nothing is left.
            EXPECT_EQ(norm(c.response.contact.force_on_i), 0.0);
            EXPECT_FALSE(c.state & (kBonded | kTouching));
        }
    }
}

TEST(ParallelBond3D, BreaksInShearFromATwistAlone) {
    // tau = beta |M_t| Rb / J = beta kb_s Rb theta_t, and at sigma_n = 0 the shear strength is c.
    const real beta = 0.8;
    const ParallelBondParams p = params(beta);
    const real theta_star = kCohesion / (beta * kBondKs * kR);
    for (const real f : {kBelow, kAbove}) {
        const ParallelBondUpdate<3> c = one_step<3>(p, kinematics<3>(kD0, {}, (f * theta_star) * unit_normal<3>()));
        EXPECT_NEAR(c.response.stress.shear, f * kCohesion, 1e-13 * kCohesion);
        EXPECT_EQ(c.response.contact.broke, f < 1 ? BreakMode::None : BreakMode::Shear);
    }
}

TYPED_TEST(ParallelBond, ShearEnvelopeAtTwoCompressiveStressesAndOneTensile) {
    constexpr int D = TypeParam::value;
    const ParallelBondParams p = params();
    const BondSection s = bond_section<D>(1.0, kR, kR);
    const real tan_phi = std::tan(kPhiDeg * std::numbers::pi / 180);
    // sigma_n tension positive: -10 and -30 MPa raise the shear strength c - sigma_n tan(phi), +10 MPa lowers it.
    for (const real sigma_n : {-10e6, -30e6, 10e6}) {
        const real strength = kCohesion - sigma_n * tan_phi;  // 45.77, 57.32, 34.23 MPa
        for (const real f : {kBelow, kAbove}) {
            Tangential<D> du{};
            if constexpr (D == 2)
                du = f * strength / kBondKs;  // tau = |Fb_s| / A = kb_s |du|
            else
                du = (f * strength / kBondKs) * in_plane_3d();
            const ParallelBondUpdate<D> c = one_step<D>(p, kinematics<D>(kD0 + sigma_n / kBondKn, du));
            EXPECT_NEAR(c.response.stress.normal, sigma_n, 1e-8 * std::abs(sigma_n));
            EXPECT_NEAR(c.response.stress.shear, f * strength, 1e-12 * strength);
            EXPECT_EQ(c.response.contact.broke, f < 1 ? BreakMode::None : BreakMode::Shear) << sigma_n << " " << f;
            if (f > 1) {
                EXPECT_NEAR(c.response.contact.shear_force_at_break, f * strength * s.area, 1e-12 * strength * s.area);
            }
        }
    }
    // A bond in tension breaks once tau exceeds c, and one in compression holds while tau <= c.
    for (const real sigma_n : {5e6, -5e6}) {
        Tangential<D> du{};
        if constexpr (D == 2)
            du = (sigma_n > 0 ? kAbove : 1.0) * kCohesion / kBondKs;
        else
            du = ((sigma_n > 0 ? kAbove : 1.0) * kCohesion / kBondKs) * in_plane_3d();
        EXPECT_EQ(one_step<D>(p, kinematics<D>(kD0 + sigma_n / kBondKn, du)).response.contact.broke,
                  sigma_n > 0 ? BreakMode::Shear : BreakMode::None);
    }
    // At a tensile normal stress beyond c / tan(phi) the shear strength is gone: the bond breaks in shear with
    // no shear force at all (in tension too, since 80 MPa > sigma_c).
    EXPECT_EQ(one_step<D>(p, kinematics<D>(kD0 + 80e6 / kBondKn)).response.contact.broke, BreakMode::TensileAndShear);
}

TYPED_TEST(ParallelBond, EachPairHasTheShearStrengthOfItsOwnFrictionAngle) {
    // Pairs of two interactions, phi = 30 and 10 deg, one after the other:
    // at sigma_n = -20 MPa each holds just below its own c - sigma_n tan(phi) and breaks just above.
    constexpr int D = TypeParam::value;
    ParallelBondParams other = params();
    other.bond_friction_angle = 10 * std::numbers::pi / 180;
    other = rockdem::ParallelBond::prepared(other);
    for (int round = 0; round < 2; ++round)
        for (const ParallelBondParams& p : {params(), other, params()})
            for (const real f : {kBelow, kAbove}) {
                const real strength = kCohesion + 20e6 * std::tan(p.bond_friction_angle);
                Tangential<D> du{};
                if constexpr (D == 2)
                    du = f * strength / kBondKs;
                else
                    du = (f * strength / kBondKs) * in_plane_3d();
                EXPECT_EQ(one_step<D>(p, kinematics<D>(kD0 - 20e6 / kBondKn, du)).response.contact.broke,
                          f < 1 ? BreakMode::None : BreakMode::Shear);
            }
}

TYPED_TEST(ParallelBond, TheLinearSpringsCarryTheOverlapInParallel) {
    constexpr int D = TypeParam::value;
    const ParallelBondParams p = params();
    const BondSection s = bond_section<D>(1.0, kR, kR);
    // Compressed by 0.4 um and sheared by 10 nm: the linear contact (k_n 1e9, k_t 0.5e9, mu 0.5) and the patch.
    const real overlap = 0.4e-6, slip = 1e-8;
    Tangential<D> du{};
    if constexpr (D == 2)
        du = slip;
    else
        du = slip * in_plane_3d();
    const ParallelBondUpdate<D> c = one_step<D>(p, kinematics<D>(kD0 - overlap, du));
    const real fn = -1e9 * overlap - kBondKn * s.area * overlap;  // -400 N and the patch's
    const real ft = 0.5e9 * slip + kBondKs * s.area * slip;       // 5 N (below mu |F_n| = 200 N) and the patch's
    EXPECT_NEAR(c.response.contact.normal_force, fn, 1e-8 * std::abs(fn));
    EXPECT_NEAR(norm(c.response.contact.shear_force), ft, 1e-12 * ft);
    EXPECT_NEAR(dot(c.response.contact.force_on_i, unit_normal<D>()), fn, 1e-8 * std::abs(fn));
    EXPECT_NEAR(norm(c.shear_displacement), slip, 1e-20);
    EXPECT_NEAR(c.bond.normal_force, -kBondKn * s.area * overlap, 1e-8 * kBondKn * s.area * overlap);
    // Energy: 1/2 F_n^2 / k_n + 1/2 k_t u_t^2 of the linear springs and Fb_n^2 / (2 kb_n A) + |Fb_s|^2 / (2 kb_s A).
    const real e = 0.5 * 1e9 * overlap * overlap + 0.5 * 0.5e9 * slip * slip + 0.5 * kBondKn * s.area * overlap * overlap +
                   0.5 * kBondKs * s.area * slip * slip;
    EXPECT_NEAR(parallel_bond_energy<D>(p, kR, kR, c.response.contact.normal_force, c.shear_displacement, c.bond), e, 1e-8 * e);
}

TYPED_TEST(ParallelBond, EnergyOfTheMomentsAndTheStiffnesses) {
    constexpr int D = TypeParam::value;
    const ParallelBondParams p = params(1.0, 0.7);
    const BondSection s = bond_section<D>(0.7, kR, 2 * kR);
    ParallelBondHistory<D> h;
    if constexpr (D == 2) {
        h.bending_moment = 3.0;
        EXPECT_NEAR(parallel_bond_energy<D>(p, kR, 2 * kR, 0.0, {}, h), 4.5 / (kBondKn * s.inertia), 1e-12 * 4.5 / (kBondKn * s.inertia));
    } else {
        h.bending_moment = 3.0 * in_plane_3d();
        h.twist_moment = 2.0;
        const real e = 4.5 / (kBondKn * s.inertia) + 2.0 / (kBondKs * s.polar);
        EXPECT_NEAR(parallel_bond_energy<D>(p, kR, 2 * kR, 0.0, {}, h), e, 1e-12 * e);
    }
    const ParallelBondStiffness k = parallel_bond_stiffness<D>(p, kR, 2 * kR);
    EXPECT_NEAR(k.normal, 1e9 + kBondKn * s.area, 1e-6);
    EXPECT_NEAR(k.shear, 0.5e9 + kBondKs * s.area, 1e-6);
    EXPECT_NEAR(k.bending, kBondKn * s.inertia, 1e-12 * kBondKn * s.inertia);
    EXPECT_EQ(k.twist, D == 2 ? 0.0 : kBondKs * s.polar);
}

TYPED_TEST(ParallelBond, AFreshBondTakesNoIncrement) {
    constexpr int D = TypeParam::value;
    Spin<D> dtheta{};
    Tangential<D> du{};
    if constexpr (D == 2)
        dtheta = 1e-3, du = 1e-6;
    else
        dtheta = 1e-3 * in_plane_3d(), du = 1e-6 * in_plane_3d();
    const ParallelBondUpdate<D> c =
        parallel_bond_contact<D>(params(), kinematics<D>(kD0, du, dtheta), kR, kR, kD0, 1.0, {}, kBonded | kFresh, {});
    EXPECT_EQ(norm(c.response.couple_on_i), 0.0);
    EXPECT_EQ(norm(c.bond.shear_force), 0.0);
    EXPECT_EQ(c.state, kBonded | kTouching);
}

/// Rotation about the axis a (unit) by the angle t (Rodrigues).
Vec3 turned(const Vec3& v, const Vec3& a, real t) {
    return std::cos(t) * v + std::sin(t) * cross(a, v) + (1 - std::cos(t)) * dot(a, v) * a;
}
Vec2 turned(const Vec2& v, real t) { return Vec2{{std::cos(t) * v[0] - std::sin(t) * v[1], std::sin(t) * v[0] + std::cos(t) * v[1]}}; }

TEST(ParallelBond3D, ObjectiveUnderARigidRotationOfThePair) {
    const ParallelBondParams p = params(0.6);
    const Vec3 n = unit_normal<3>(), e = in_plane_3d(), f = cross(n, e);
    // A bond stretched, sheared along e, bent about e and f and twisted (one step from a bond at rest).
    const PairKinematics<3> k = kinematics<3>(kD0 + 1e-7, 2e-7 * e, 1e-4 * e + 0.5e-4 * f + 5e-5 * n);
    const ParallelBondUpdate<3> loaded = one_step<3>(p, k);
    ASSERT_EQ(loaded.response.contact.broke, BreakMode::None);

    // 1. Turned in one go: the whole configuration (normal, increments, history) by 50 deg about (1, -1, 2)/sqrt 6:
    // the same stresses, and the force and the couple turned with it.
    const Vec3 axis = Vec3{{1, -1, 2}} / std::sqrt(6.0);
    const real angle = 50 * std::numbers::pi / 180;
    auto turn = [&](const Vec3& v) { return turned(v, axis, angle); };
    const ParallelBondUpdate<3> base = one_step<3>(p, kinematics<3>(kD0 + 1e-7, 1e-7 * e, 2e-5 * f), 1.0, loaded.bond);
    ParallelBondHistory<3> h = loaded.bond;
    h.shear_force = turn(h.shear_force), h.bending_moment = turn(h.bending_moment);
    const ParallelBondUpdate<3> rot =
        one_step<3>(p, kinematics<3>(kD0 + 1e-7, turn(1e-7 * e), turn(2e-5 * f), turn(n)), 1.0, h);
    EXPECT_NEAR(rot.response.stress.tensile, base.response.stress.tensile, 1e-12 * base.response.stress.tensile);
    EXPECT_NEAR(rot.response.stress.shear, base.response.stress.shear, 1e-12 * base.response.stress.shear);
    EXPECT_LT(norm(rot.response.contact.force_on_i - turn(base.response.contact.force_on_i)),
              1e-12 * norm(base.response.contact.force_on_i));
    EXPECT_LT(norm(rot.response.couple_on_i - turn(base.response.couple_on_i)), 1e-12 * norm(base.response.couple_on_i));

    // 2. Turned step by step as a rigid body: 90 deg about f (the normal tilts towards -e) in 2000 steps. A rigid
    // rotation has no relative motion (du_t = 0, dtheta = 0), so only the carrying of the history into the new
    // contact plane acts: the stresses stay to rounding (the lengths are kept, the twist is a number along n),
    // and the force and the couple turn with the pair to within the second-order error of that carrying
    // (the angle per step times the angle turned, 1.2e-3).
    const int steps = 2000;
    const real step_angle = 0.5 * std::numbers::pi / steps;
    ParallelBondHistory<3> g = loaded.bond;
    Tangential<3> u = loaded.shear_displacement;
    ParallelBondResponse<3> r{};
    for (int s = 1; s <= steps; ++s) {
        const ParallelBondUpdate<3> c = one_step<3>(p, kinematics<3>(kD0 + 1e-7, {}, {}, turned(n, f, s * step_angle)), 1.0, g, u);
        r = c.response, g = c.bond, u = c.shear_displacement;
    }
    EXPECT_NEAR(r.stress.tensile, loaded.response.stress.tensile, 1e-12 * loaded.response.stress.tensile);
    EXPECT_NEAR(r.stress.shear, loaded.response.stress.shear, 1e-12 * loaded.response.stress.shear);
    const Vec3 want_force = turned(loaded.response.contact.force_on_i, f, 0.5 * std::numbers::pi);
    const Vec3 want_couple = turned(loaded.response.couple_on_i, f, 0.5 * std::numbers::pi);
    EXPECT_LT(norm(r.contact.force_on_i - want_force), 1.5e-3 * norm(want_force));
    EXPECT_LT(norm(r.couple_on_i - want_couple), 1.5e-3 * norm(want_couple));
}

TEST(ParallelBond2D, ObjectiveUnderARigidRotationOfThePair) {
    // In 2D the shear force and the moment are numbers (along t, about the out-of-plane axis), which turn with
    // the pair: turned by any angle, the pair gives the same numbers and the force turned exactly.
    const ParallelBondParams p = params(0.6);
    const ParallelBondUpdate<2> loaded = one_step<2>(p, kinematics<2>(kD0 + 1e-7, 2e-7, 1e-4));
    const Vec2 n = unit_normal<2>();
    for (const real angle : {0.3, 2.0, -2.9}) {
        const ParallelBondUpdate<2> c = one_step<2>(p, kinematics<2>(kD0 + 1e-7, {}, {}, turned(n, angle)), 1.0, loaded.bond,
                                                    loaded.shear_displacement);
        EXPECT_EQ(c.response.stress.tensile, loaded.response.stress.tensile);
        EXPECT_EQ(c.response.stress.shear, loaded.response.stress.shear);
        EXPECT_EQ(c.response.couple_on_i, loaded.response.couple_on_i);
        EXPECT_LT(norm(c.response.contact.force_on_i - turned(loaded.response.contact.force_on_i, angle)),
                  1e-14 * norm(loaded.response.contact.force_on_i));
    }
}

TYPED_TEST(ParallelBond, SwappingIAndJMirrorsTheResponse) {
    // The i/j swap rule of the history (a renumbering may trade the ends of a pair): the normal and the
    // increments turn round; Fb_n and Mb_t are kept, Mb_b is negated, Fb_s is negated in 3D and kept in 2D
    // (a length along t, which turns round with it), as u_t. Then the new i receives what the old j did.
    constexpr int D = TypeParam::value;
    const ParallelBondParams p = params(0.6);
    Spin<D> dtheta{};
    Tangential<D> du{};
    if constexpr (D == 2)
        dtheta = 1e-4, du = 2e-7;
    else
        dtheta = 1e-4 * cross(unit_normal<3>(), in_plane_3d()) + 5e-5 * unit_normal<3>(), du = 2e-7 * in_plane_3d();
    const ParallelBondUpdate<D> first = one_step<D>(p, kinematics<D>(kD0 - 1e-7, du, dtheta));
    const ParallelBondUpdate<D> next = one_step<D>(p, kinematics<D>(kD0 - 1e-7, du, dtheta), 1.0, first.bond, first.shear_displacement);

    ParallelBondHistory<D> h = first.bond;
    Tangential<D> u = first.shear_displacement;
    h.bending_moment = -1.0 * h.bending_moment;
    if constexpr (D == 3) h.shear_force = -1.0 * h.shear_force, u = -1.0 * u;
    Tangential<D> du_swapped = du;
    if constexpr (D == 3) du_swapped = -1.0 * du;  // 2D: -du along -t
    const ParallelBondUpdate<D> swapped =
        one_step<D>(p, kinematics<D>(kD0 - 1e-7, du_swapped, Spin<D>(-1.0 * dtheta), Vec<D>(-1.0 * unit_normal<D>())), 1.0, h, u);
    EXPECT_EQ(swapped.response.contact.force_on_i, Vec<D>(-1.0 * next.response.contact.force_on_i));
    EXPECT_EQ(swapped.response.couple_on_i, Spin<D>(-1.0 * next.response.couple_on_i));
    EXPECT_EQ(swapped.response.stress.tensile, next.response.stress.tensile);
    EXPECT_EQ(swapped.response.stress.shear, next.response.stress.shear);
}

}  // namespace
}  // namespace rockdem::test
