// P8, P9 (VALIDATION.md section 1): a single bond between a fixed disc/sphere A and a kinematic partner B
// whose motion is prescribed step by step, so that the bond's displacements, and hence its forces, are
// known exactly. The break rule of Eq. (14) is strict: a bond breaks at the first step where
// F_n > R_n or |F_T| > R_t (a force equal to the strength is carried).
//
// Conventions used below: step() number n computes the forces at x^n (time n dt) and then moves B by
// v^(n+1/2) dt. B's relative displacement at step n is therefore the sum of the velocities set before steps
// 0..n-1 times dt.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/world_builder.hpp"

namespace rockdem::test {
namespace {

// The paper's bond (Table 1): k_n = k_t = 20 GPa per contact, R_n = 0.1 MN/m, R_t = 1 MN/m, mu = 0.839.
constexpr real kN = 2e10, kT = 2e10, kRn = 1e5, kRt = 1e6, kMu = 0.839, kR = 1e-3;

template <int D>
Vec<D> vec(real x, real y) {
    Vec<D> v{};
    v[0] = x, v[1] = y;
    return v;
}

/// Disc/sphere A fixed at the origin, B (prescribed velocity) touching it on +x, bonded stress-free,
/// fixed time step dt.
template <int D>
World<D> bonded_pair(real dt, real friction = kMu) {
    SmallWorldParams p;
    p.normal_stiffness = kN;
    p.shear_stiffness = kT;
    p.friction_coefficient = friction;
    p.bond_tensile_strength = kRn;
    p.bond_shear_strength = kRt;
    World<D> w = small_world<D>(p);
    w.settings.auto_time_step = false;
    w.settings.time_step = dt;
    ParticleSpec<D> a;
    a.radius = kR;
    a.constraint = Constraint::Fixed;
    a.rotation_locked = true;
    w.add_particle(a);
    ParticleSpec<D> b = a;
    b.position = vec<D>(2 * kR, 0);
    b.constraint = Constraint::PrescribedVelocity;
    w.add_particle(b);
    w.add_bond(0, 1);
    w.prepare();
    return w;
}

/// Forces of the pair in one step, read from the reaction on the fixed A, F_on_A = n F_n + F_T (tension pulls
/// A towards B), with n taken at x^n, the positions the step computed the forces at. This works whether or
/// not the pair is still in the contact list.
struct PairForce {
    real normal = 0;  ///< F_n, positive in tension
    real shear = 0;   ///< |F_T|
};
template <int D>
PairForce step_and_measure(World<D>& w) {
    const Vec<D> n = w.particles.position[1] / norm(w.particles.position[1]);
    w.step();
    const Vec<D> f = w.particles.force[0];
    PairForce r;
    r.normal = dot(f, n);
    r.shear = norm(f - r.normal * n);
    return r;
}

/// Drive B so that over the next step its distance from A becomes rho_new and its tangential displacement
/// (as the contact law measures it: the part of x^{n+1} - x^n normal to n^{n+1}) is dt_tangential, in the
/// x-y plane. With x = rho (cos phi, sin phi), that part is rho_old sin(phi_new - phi_old).
template <int D>
void drive(World<D>& w, real rho_new, real tangential) {
    const Vec<D> x = w.particles.position[1];
    const real rho_old = norm(x);
    const real phi_old = std::atan2(x[1], x[0]);
    const real phi_new = phi_old + std::asin(tangential / rho_old);
    const Vec<D> target = vec<D>(rho_new * std::cos(phi_new), rho_new * std::sin(phi_new));
    w.particles.prescribed_velocity[1] = (target - x) / w.time_step();
}

// ---- P8: tension --------------------------------------------------------------------------------------

template <int D>
void tension_test() {
    const real dt = 1e-8, v = 0.7;  // opening 7 nm per step: k_n v dt = 140 N/m per step
    World<D> w = bonded_pair<D>(dt);
    w.particles.prescribed_velocity[1] = vec<D>(v, 0);
    w.particles.velocity[1] = vec<D>(v, 0);  // v^(-1/2)

    // The first step n with k_n n v dt > R_n: n = floor(R_n/(k_n v dt)) + 1 = 715 (ratio 714.29).
    const real per_step = kN * v * dt;
    const long expected_break = long(std::floor(kRn / per_step)) + 1;
    ASSERT_EQ(expected_break, 715);
    ASSERT_GT(kRn / per_step - std::floor(kRn / per_step), 1e-3);  // no tie, so round-off cannot move the break

    real peak = 0;
    long break_step = -1;
    for (long n = 0; n < expected_break + 200; ++n) {
        const PairForce f = step_and_measure(w);  // forces at x^n, t = n dt
        const real fn = f.normal;
        if (w.broken_bonds.empty()) {
            // Intact: F_n = k_n v t exactly (up to the round-off of the positions, ~1e-6 N/m).
            ASSERT_NEAR(fn, kN * v * (n * dt), 1e-9 * kRn) << "step " << n;
            ASSERT_NEAR(w.contacts.normal_force[0], fn, 1e-9);
            ASSERT_EQ(w.intact_bond_count(), 1);
            peak = std::max(peak, fn);
        } else {
            if (break_step < 0) break_step = n;
            EXPECT_EQ(fn, 0.0) << "a broken bond carries no tension (step " << n << ")";
            EXPECT_EQ(f.shear, 0.0);
        }
    }
    EXPECT_EQ(break_step, expected_break);
    EXPECT_GT(peak, kRn - per_step);
    EXPECT_LE(peak, kRn);
    EXPECT_NEAR(peak, kN * v * (expected_break - 1) * dt, 1e-9 * kRn);
    // The break opening R_n/k_n = 5.0 um lies within the last step.
    EXPECT_DOUBLE_EQ(kRn / kN, 5.0e-6);
    EXPECT_LE((break_step - 1) * v * dt, kRn / kN);
    EXPECT_GT(break_step * v * dt, kRn / kN);

    // The crack log: one entry, tensile, at the break step, pair (0, 1), at the middle of the gap.
    ASSERT_EQ(w.broken_bonds.size(), 1u);
    const BondBreak<D>& e = w.broken_bonds[0];
    EXPECT_EQ(e.mode, BreakMode::Tensile);
    EXPECT_STREQ(break_mode_name(e.mode), "tensile");
    EXPECT_EQ(e.step, expected_break);
    EXPECT_NEAR(e.time, expected_break * dt, 1e-12 * expected_break * dt);
    EXPECT_EQ(e.i, 0);
    EXPECT_EQ(e.j, 1);
    const real opening = expected_break * v * dt;
    EXPECT_NEAR(e.point[0], kR + 0.5 * opening, 1e-15);
    EXPECT_NEAR(e.point[1], 0.0, 1e-18);
    if constexpr (D == 3) {
        EXPECT_EQ(e.point[2], 0.0);
    }
    EXPECT_NEAR(e.normal_force, kN * opening, 1e-9 * kRn);  // the trial force that broke it
    EXPECT_GT(e.normal_force, kRn);
    EXPECT_NEAR(e.shear_force, 0.0, 1e-9);
    EXPECT_EQ(w.intact_bond_count(), 0);

    // No re-bonding: push B back through the contact into compression (the compression-only law), then
    // pull it apart again. F_n <= 0 at every step, negative while the discs overlap.
    w.particles.prescribed_velocity[1] = vec<D>(-v, 0);
    const long back = expected_break + 200 + 300;  // 300 steps (2.1 um) of overlap at the end
    real most_compressive = 0;
    for (long s = 0; s < back; ++s) {
        const real fn = step_and_measure(w).normal;
        ASSERT_LE(fn, 0.0) << "push, step " << s;
        most_compressive = std::min(most_compressive, fn);
    }
    // At the last push step the overlap at x^n was about 299 steps of 7 nm: F_n = -k_n * overlap.
    EXPECT_NEAR(most_compressive, -kN * 299 * v * dt, 1e-8 * kRn);
    w.particles.prescribed_velocity[1] = vec<D>(v, 0);
    long tensile_steps = 0;
    for (long s = 0; s < 2 * expected_break; ++s) {
        const real fn = step_and_measure(w).normal;
        ASSERT_LE(fn, 0.0) << "pull, step " << s;
        tensile_steps += norm(w.particles.position[1]) > 2 * kR + 1e-9 ? 1 : 0;
    }
    EXPECT_GT(tensile_steps, expected_break);  // it really was pulled far apart again
    EXPECT_EQ(w.broken_bonds.size(), 1u);
    EXPECT_EQ(w.intact_bond_count(), 0);
}

TEST(BondBreakage, TensionBreaksAtFirstStepAboveStrength2D) { tension_test<2>(); }
TEST(BondBreakage, TensionBreaksAtFirstStepAboveStrength3D) { tension_test<3>(); }

// The rule is strict (F_n > R_n): a bond loaded to exactly R_n holds. Binary-exact numbers make the force
// at step n exactly n: k_n = 1024, steps of 2^-10 m, R_n = 8. So it holds at n = 8 and breaks at n = 9.
template <int D>
void exact_tie_test() {
    SmallWorldParams p;
    p.normal_stiffness = 1024;
    p.shear_stiffness = 1024;
    p.bond_tensile_strength = 8;
    p.bond_shear_strength = 1e9;
    World<D> w = small_world<D>(p);
    w.settings.auto_time_step = false;
    w.settings.time_step = 1.0 / 1024;
    ParticleSpec<D> a;
    a.radius = 0.5;
    a.constraint = Constraint::Fixed;
    w.add_particle(a);
    ParticleSpec<D> b = a;
    b.position = vec<D>(1.0, 0);
    b.constraint = Constraint::PrescribedVelocity;
    b.velocity = vec<D>(1.0, 0);
    w.add_particle(b);
    w.add_bond(0, 1);
    for (long n = 0; n <= 8; ++n) {
        w.step();
        EXPECT_EQ(w.contacts.normal_force[0], real(n)) << "bit-exact force at step " << n;
        EXPECT_TRUE(w.contacts.bonded(0)) << "F_n = R_n must not break (step " << n << ")";
    }
    w.step();
    EXPECT_FALSE(w.contacts.bonded(0));
    ASSERT_EQ(w.broken_bonds.size(), 1u);
    EXPECT_EQ(w.broken_bonds[0].step, 9);
    EXPECT_EQ(w.broken_bonds[0].normal_force, 9.0);
    EXPECT_EQ(w.contacts.normal_force[0], 0.0);
}

TEST(BondBreakage, ForceEqualToStrengthHolds2D) { exact_tie_test<2>(); }
TEST(BondBreakage, ForceEqualToStrengthHolds3D) { exact_tie_test<3>(); }

// ---- P9: shear ---------------------------------------------------------------------------------------

// B is moved on a circle about A (radius rho), so the normal displacement stays at its value and the
// tangential spring grows by exactly `tangential` per step: |F_T| = k_t u_t up to R_t, break slip 50 um.
// With pre-compression (rho < 2r, F_n = -P) the broken contact then slides at |F_T| = mu P.
template <int D>
void shear_test(real precompression) {
    const real dt = 1e-8, du = 7e-9;  // 140 N/m of shear force per step
    World<D> w = bonded_pair<D>(dt);
    // Phase 1: straight compression to F_n = -P, in steps of 10 nm (P = 0.5 MN/m: 25 um, 2500 steps).
    const real squeeze = 1e-8;
    const long squeeze_steps = std::lround(precompression / (kN * squeeze));
    ASSERT_NEAR(squeeze_steps * kN * squeeze, precompression, 1e-6);
    const real rho = 2 * kR - squeeze_steps * squeeze;
    for (long s = 0; s < squeeze_steps; ++s) {
        drive(w, 2 * kR - (s + 1) * squeeze, 0.0);
        w.step();
    }
    // Phase 2: move around the circle.
    const real per_step = kT * du;
    const long expected_break = long(std::floor(kRt / per_step)) + 1;  // 7143 (ratio 7142.86)
    ASSERT_EQ(expected_break, 7143);
    long break_step = -1;
    real peak = 0;
    for (long m = 0; m < expected_break + 300; ++m) {
        drive(w, rho, du);
        // At x^m of phase 2: u_t = m du (the first step still sees the squeeze velocity, u_t = 0).
        const PairForce f = step_and_measure(w);
        const real fn = f.normal, ft = f.shear;
        if (w.broken_bonds.empty()) {
            ASSERT_NEAR(ft, kT * m * du, 1e-6 * (1 + m)) << "phase-2 step " << m;
            ASSERT_NEAR(fn, -precompression, 1e-5) << "phase-2 step " << m;
            peak = std::max(peak, ft);
        } else {
            if (break_step < 0) break_step = m;
            // Unbonded: compression-only Coulomb contact. F_n is unchanged, the spring slips at mu |F_n|.
            ASSERT_NEAR(fn, -precompression, 1e-5) << "after the break, step " << m;
            ASSERT_NEAR(ft, kMu * precompression, 1e-5 + 1e-9 * precompression) << "after the break, step " << m;
        }
    }
    EXPECT_EQ(break_step, expected_break);
    EXPECT_GT(peak, kRt - per_step);
    EXPECT_LE(peak, kRt);
    EXPECT_DOUBLE_EQ(kRt / kT, 50e-6);  // the break slip
    EXPECT_LE((expected_break - 1) * du, kRt / kT);
    EXPECT_GT(expected_break * du, kRt / kT);
    ASSERT_EQ(w.broken_bonds.size(), 1u);
    const BondBreak<D>& e = w.broken_bonds[0];
    EXPECT_EQ(e.mode, BreakMode::Shear);
    EXPECT_EQ(e.step, squeeze_steps + expected_break);
    EXPECT_NEAR(e.shear_force, kT * expected_break * du, 1e-6 * expected_break);
    EXPECT_NEAR(e.normal_force, -precompression, 1e-5);
    EXPECT_EQ(e.i, 0);
    EXPECT_EQ(e.j, 1);
    // Contact point: on the line of centres, in the middle of the overlap.
    const Vec<D> xb = w.particles.position[1];  // one step ahead of the log; compare radii only
    EXPECT_NEAR(norm(e.point), kR - 0.5 * (2 * kR - rho), 1e-12);
    EXPECT_NEAR(norm(xb), rho, 1e-12);
}

TEST(BondBreakage, ShearBreaksAtStrength2D) { shear_test<2>(0.0); }
TEST(BondBreakage, ShearBreaksAtStrength3D) { shear_test<3>(0.0); }
TEST(BondBreakage, PrecompressedShearThenSlidesAtMuP2D) { shear_test<2>(5e5); }
TEST(BondBreakage, PrecompressedShearThenSlidesAtMuP3D) { shear_test<3>(5e5); }

// Combined loading: a displacement u along an angle beta from n gives u_n = u cos(beta), u_t = u sin(beta);
// with the uncoupled criterion of Eq. (14) the bond breaks at u* = min(R_n/(k_n cos b), R_t/(k_t sin b)).
template <int D>
void combined_test(real beta_deg, BreakMode expected_mode) {
    const real dt = 1e-8, du = 7e-9;
    const real beta = beta_deg * std::numbers::pi / 180;
    const real dn = du * std::cos(beta), dtn = du * std::sin(beta);
    World<D> w = bonded_pair<D>(dt);
    const real u_star = std::min(kRn / (kN * std::cos(beta)), kRt / (kT * std::sin(beta)));
    const long expected_break = long(std::floor(u_star / du)) + 1;
    ASSERT_GT(u_star / du - std::floor(u_star / du), 1e-4);  // no tie
    long break_step = -1;
    for (long m = 0; m < expected_break + 50 && break_step < 0; ++m) {
        const real rho_now = norm(w.particles.position[1]);
        drive(w, rho_now + dn, dtn);
        const PairForce f = step_and_measure(w);
        if (!w.broken_bonds.empty()) {
            break_step = m;
        } else {
            ASSERT_NEAR(f.normal, kN * m * dn, 1e-6 * (1 + m));
            ASSERT_NEAR(f.shear, kT * m * dtn, 1e-6 * (1 + m));
        }
    }
    EXPECT_EQ(break_step, expected_break) << "beta = " << beta_deg << " deg, u* = " << u_star;
    ASSERT_EQ(w.broken_bonds.size(), 1u);
    EXPECT_EQ(w.broken_bonds[0].mode, expected_mode);
    EXPECT_LE((break_step - 1) * du, u_star);
    EXPECT_GT(break_step * du, u_star);
}

TEST(BondBreakage, CombinedLoadingTensionControlled2D) {
    combined_test<2>(30.0, BreakMode::Tensile);  // u* = 5.774 um
    combined_test<2>(80.0, BreakMode::Tensile);  // tan 80 = 5.7 < 10: u* = 28.79 um
}
TEST(BondBreakage, CombinedLoadingShearControlled2D) {
    combined_test<2>(86.0, BreakMode::Shear);  // tan 86 = 14.3 > 10: u* = 50.12 um
}
TEST(BondBreakage, CombinedLoading3D) {
    combined_test<3>(45.0, BreakMode::Tensile);  // u* = 7.071 um
    combined_test<3>(88.0, BreakMode::Shear);    // u* = 50.03 um
}

// Pure compression never breaks a bond, at any force: squeeze B into A to 40% of the radius
// (F_n = -8 MN/m = 80 R_n = 8 R_t).
template <int D>
void compression_test() {
    const real dt = 1e-8, du = 1e-7;
    World<D> w = bonded_pair<D>(dt);
    const long steps = 4000;
    real last = 0;
    for (long m = 0; m < steps; ++m) {
        const real rho_now = norm(w.particles.position[1]);
        drive(w, rho_now - du, 0.0);
        last = step_and_measure(w).normal;
        ASSERT_NEAR(last, -kN * m * du, 1e-6 * (1 + m));
    }
    EXPECT_LT(last, -79 * kRn);
    EXPECT_TRUE(w.broken_bonds.empty());
    EXPECT_EQ(w.intact_bond_count(), 1);
    EXPECT_TRUE(w.contacts.bonded(0));
}

TEST(BondBreakage, PureCompressionNeverBreaks2D) { compression_test<2>(); }
TEST(BondBreakage, PureCompressionNeverBreaks3D) { compression_test<3>(); }

}  // namespace
}  // namespace rockdem::test
