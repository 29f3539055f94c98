// P14 and P15 of VALIDATION.md: local non-viscous damping, Eq. (16): F_damp = -alpha |F| v/|v|, with v the
// velocity of the last half step v^(n-1/2) and F the resultant of step n (no damping while v = 0).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <cstdio>
#include <numbers>
#include <vector>

#include "support/world_builder.hpp"

using namespace rockdem;
using namespace rockdem::test;

namespace {

constexpr real kR = 1e-3;
constexpr real kK = 2e10;
constexpr real kStrong = 1e30;
constexpr real kAlpha = 0.2;
const real kPi = std::numbers::pi;

template <int D>
Vec<D> along_x(real a, real b = 0) {
    Vec<D> v{};
    v[0] = a, v[1] = b;
    return v;
}

template <int D>
real mass_of() {
    real m = 0, inertia = 0;
    disc_or_sphere_mass<D>(2650.0, kR, 1.0, m, inertia);
    return m;
}

template <int D>
void fixed_step(World<D>& w, real dt) {
    w.settings.auto_time_step = false;
    w.settings.time_step = dt;
}

const real kAmplitudeRatio = std::sqrt((1 - kAlpha) / (1 + kAlpha));                      // 0.81650
const real kPeriodRatio = 0.5 * (1 / std::sqrt(1 + kAlpha) + 1 / std::sqrt(1 - kAlpha));  // 1.01545

}  // namespace

// P14: eq 16 as a vector against Cundall's per-component form. F = (3,4), v = (1,0), alpha = 0.2:
// eq 16 gives -0.2 * 5 * (1,0) = (-1.0, 0); per component (-0.2 * 3 * sign 1, -0.2 * 4 * sign 0) = (-0.6, 0).
TEST(Damping, VectorFormAgainstPerComponent) {
    const Vec2 a = damping_force<2>(DampingForm::NonViscous, kAlpha, v2(3, 4), v2(1, 0));
    const Vec2 b = damping_force<2>(DampingForm::PerComponent, kAlpha, v2(3, 4), v2(1, 0));
    EXPECT_NEAR(a[0], -1.0, 1e-15);
    EXPECT_EQ(a[1], 0.0);
    EXPECT_NEAR(b[0], -0.6, 1e-15);
    EXPECT_EQ(b[1], 0.0);
    const Vec3 c = damping_force<3>(DampingForm::NonViscous, kAlpha, v3(3, 4, 0), v3(1, 0, 0));
    const Vec3 d = damping_force<3>(DampingForm::PerComponent, kAlpha, v3(3, 4, 0), v3(1, 0, 0));
    EXPECT_NEAR(c[0], -1.0, 1e-15);
    EXPECT_EQ(c[1], 0.0);
    EXPECT_EQ(c[2], 0.0);
    EXPECT_NEAR(d[0], -0.6, 1e-15);
    EXPECT_EQ(d[1], 0.0);
    EXPECT_EQ(d[2], 0.0);
    // no velocity, no damping; the 2D spin form
    EXPECT_EQ(norm(damping_force<2>(DampingForm::NonViscous, kAlpha, v2(3, 4), v2(0, 0))), 0.0);
    EXPECT_NEAR(damping_force(DampingForm::NonViscous, kAlpha, -5.0, 2.0), -1.0, 1e-15);
    EXPECT_NEAR(damping_force(DampingForm::NonViscous, kAlpha, 5.0, -2.0), 1.0, 1e-15);
}

// The same through World::step: a free particle with v^(-1/2) along +x under the body force m (3,4)
// (gravity (3,4) m/s^2) gets a = (3,4) - (1.0, 0) = (2, 4) with eq 16 and (2.4, 4) per component (the
// damping depends on the direction of v only; a small |v| keeps the round-off of (v' - v)/dt small).
template <int D>
void damping_form_in_step(DampingForm form, real expected_ax) {
    SmallWorldParams p;
    p.damping = kAlpha;
    World<D> w = small_world<D>(p);
    add_ball(w, Vec<D>{}, kR, along_x<D>(1e-9));
    w.settings.gravity = along_x<D>(3, 4);
    w.settings.damping_form = form;
    w.prepare();
    const real dt = w.time_step();
    w.step();
    const Vec<D> a = (w.particles.velocity[0] - along_x<D>(1e-9)) / dt;
    EXPECT_NEAR(a[0], expected_ax, 1e-9);
    EXPECT_NEAR(a[1], 4.0, 1e-9);
}

// The per-component form works on two components at once as bit operations (opposing_two). It must give the
// scalar rule's bits, -copysign(alpha |F_k|, v_k) and +0 where v_k == 0, for every sign, for zeros of both signs,
// for infinities and NaN, and for random values.
TEST(Damping, PerComponentLanesAreTheScalarRuleBitForBit) {
    const real inf = std::numeric_limits<real>::infinity(), nan = std::numeric_limits<real>::quiet_NaN();
    std::vector<real> values = {0.0, -0.0, 1.0, -1.0, 3.5e-300, -2.5e300, inf, -inf, nan, 1e-320, -1e-320};
    std::mt19937_64 random(7);
    std::uniform_real_distribution<real> u(-1.0, 1.0);
    for (int k = 0; k < 200; ++k) values.push_back(u(random) * std::pow(10.0, 40 * u(random)));
    const auto bits = [](real x) {
        std::uint64_t b;
        std::memcpy(&b, &x, sizeof b);
        return b;
    };
    for (real f0 : values)
        for (real v0 : values) {
            const real f1 = -0.5 * v0, v1 = 3 * f0;  // the second lane: other values in the same call
            const real force[2] = {f0, f1}, velocity[2] = {v0, v1};
            real lanes[2];
            opposing_two(kAlpha, force, velocity, lanes);
            ASSERT_EQ(bits(lanes[0]), bits(opposing(kAlpha * std::abs(f0), v0))) << "F " << f0 << " v " << v0;
            ASSERT_EQ(bits(lanes[1]), bits(opposing(kAlpha * std::abs(f1), v1))) << "F " << f1 << " v " << v1;
        }
    // The rule itself, on numbers worked by hand: alpha |F| against the sign of v, and 0 while v == 0.
    real out[2];
    const real f[2] = {-3.0, 4.0}, v[2] = {2.0, -0.0};
    opposing_two(kAlpha, f, v, out);
    EXPECT_EQ(out[0], -0.6000000000000001);  // -0.2 * 3, rounded as the scalar product
    EXPECT_EQ(bits(out[1]), bits(0.0));
}

TEST(Damping, VectorFormAgainstPerComponentInTheStep) {
    damping_form_in_step<2>(DampingForm::NonViscous, 2.0);
    damping_form_in_step<2>(DampingForm::PerComponent, 2.4);
    damping_form_in_step<3>(DampingForm::NonViscous, 2.0);
    damping_form_in_step<3>(DampingForm::PerComponent, 2.4);
}

// P14: single DOF on a spring (a particle bonded to a fixed one, moving along the bond), alpha = 0.2. The
// damping acts as stiffness (1+alpha)k moving out and (1-alpha)k moving in: half-cycle amplitude ratio
// sqrt((1-a)/(1+a)) = 0.8165 and period T/T0 = (1/sqrt(1+a) + 1/sqrt(1-a))/2 = 1.01545.
// Tol: amplitude 5e-4 and period 0.5% at 200 steps per period; 1e-4 and 0.05% at 2000.
template <int D>
void single_dof(int steps_per_period, real amplitude_tol, real period_tol) {
    SmallWorldParams p;
    p.damping = kAlpha;
    p.bond_tensile_strength = kStrong;
    p.bond_shear_strength = kStrong;
    World<D> w = small_world<D>(p);
    add_ball(w, Vec<D>{}, kR, {}, Constraint::Fixed);
    add_ball(w, along_x<D>(2 * kR), kR, along_x<D>(0.01));  // v^(-1/2) outwards, x^0 at rest length
    w.add_bond(0, 1);
    const real m = w.particles.mass[1];
    const real t0 = 2 * kPi * std::sqrt(m / kK);
    const real dt = t0 / steps_per_period;
    fixed_step(w, dt);
    w.prepare();
    std::vector<real> x{0.0};
    for (int s = 0; s < 8 * steps_per_period; ++s) {
        w.step();
        x.push_back(w.particles.position[1][0] - 2 * kR);
        EXPECT_EQ(w.particles.position[1][1], 0.0);
    }
    std::vector<real> extrema, up;
    for (std::size_t n = 1; n + 1 < x.size(); ++n) {
        if ((x[n] - x[n - 1]) * (x[n + 1] - x[n]) <= 0 && x[n] != x[n - 1]) extrema.push_back(x[n]);
        if (x[n - 1] < 0 && x[n] >= 0) up.push_back((n - 1 + -x[n - 1] / (x[n] - x[n - 1])) * dt);
    }
    ASSERT_GE(extrema.size(), 12u);
    ASSERT_GE(up.size(), 5u);
    real worst_amplitude = 0, worst_period = 0;
    for (std::size_t k = 0; k + 1 < extrema.size(); ++k) {
        EXPECT_LT(extrema[k] * extrema[k + 1], 0);  // alternating sides
        worst_amplitude = std::max(worst_amplitude, std::abs(std::abs(extrema[k + 1] / extrema[k]) - kAmplitudeRatio));
    }
    for (std::size_t k = 0; k + 1 < up.size(); ++k)
        worst_period = std::max(worst_period, std::abs((up[k + 1] - up[k]) / t0 / kPeriodRatio - 1));
    EXPECT_LE(worst_amplitude, amplitude_tol);
    EXPECT_LE(worst_period, period_tol);
    std::printf("P14 %dD, %d steps/period: amplitude ratio error %.2e (tol %.0e), period error %.2e (tol %.0e)\n", D,
                steps_per_period, worst_amplitude, amplitude_tol, worst_period, period_tol);
}

TEST(Damping, SingleDofAmplitudeRatioAndPeriod) {
    single_dof<2>(200, 5e-4, 5e-3);
    single_dof<2>(2000, 1e-4, 5e-4);
    single_dof<3>(200, 5e-4, 5e-3);
    single_dof<3>(2000, 1e-4, 5e-4);
}

// P14: free fall under damping, a = (1 - alpha) g, except in the first step (v^(-1/2) = 0: no damping):
// v^(n+1/2) = g dt + n (1 - alpha) g dt.
template <int D>
void free_fall() {
    SmallWorldParams p;
    p.damping = kAlpha;
    World<D> w = small_world<D>(p);
    add_ball(w, Vec<D>{}, kR);
    w.settings.gravity = along_x<D>(0, -9.81);
    w.prepare();
    const real dt = w.time_step();
    const int n = 1000;
    w.run(n);
    const real expected = -9.81 * dt * (1 + (n - 1) * (1 - kAlpha));
    EXPECT_NEAR(w.particles.velocity[0][1] / expected, 1.0, 1e-12);
    EXPECT_EQ(w.particles.velocity[0][0], 0.0);
}

TEST(Damping, FreeFallAcceleration) {
    free_fall<2>();
    free_fall<3>();
}

// P14: a disc (sphere) under a constant torque gets w' = (1 - alpha^r) T/I. The torque is Coulomb
// friction: the particle rests on a frictional floor at its static overlap m g/k_n and slides at 1 m/s,
// so T = mu m g (r - overlap/2) every step (alpha^t = 0, alpha^r = 0.2). The first step has w = 0 and no
// damping. A soft floor (k = 2e6) keeps the static overlap far above the round-off of the positions.
template <int D>
void constant_torque() {
    SmallWorldParams p;
    p.friction_coefficient = 0.5;
    p.normal_stiffness = p.shear_stiffness = 2e6;
    World<D> w = small_world<D>(p);
    w.materials[0].translational_damping = 0;
    w.materials[0].rotational_damping = kAlpha;
    const real m = mass_of<D>(), g = 9.81;
    const real overlap = m * g / p.normal_stiffness;
    add_ball(w, along_x<D>(0, kR - overlap), kR, along_x<D>(-1.0));
    w.add_plane("floor", Vec<D>{}, along_x<D>(0, 1), 0);
    w.settings.gravity = along_x<D>(0, -g);
    w.prepare();
    const real dt = w.time_step(), inertia = w.particles.inertia[0];
    const real torque = 0.5 * m * g * (kR - 0.5 * overlap);
    auto spin = [&] {
        if constexpr (D == 2)
            return w.particles.angular_velocity[0];
        else
            return w.particles.angular_velocity[0][2];
    };
    auto torque_z = [&] {
        if constexpr (D == 2)
            return w.particles.torque[0];
        else
            return w.particles.torque[0][2];
    };
    w.step();
    EXPECT_NEAR(torque_z() / torque, 1.0, 1e-6);
    EXPECT_NEAR(spin() / (torque_z() * dt / inertia), 1.0, 1e-12);  // undamped first step
    for (int s = 1; s < 200; ++s) {
        const real before = spin();
        w.step();
        EXPECT_NEAR(torque_z() / torque, 1.0, 1e-6);
        EXPECT_NEAR((spin() - before) / ((1 - kAlpha) * torque * dt / inertia), 1.0, 1e-6);
    }
    EXPECT_LT(w.particles.velocity[0][0] + spin() * kR, 0);  // still sliding
}

TEST(Damping, ConstantTorqueOnDisc) {
    constant_torque<2>();
    constant_torque<3>();
}

// P14: the static equilibrium under a constant load does not depend on alpha: a particle hanging on a bond
// from a fixed particle under gravity along the bond settles at u = m g/k_n for any alpha and either form
// (a soft bond, k = 2e6, and g = 981 m/s^2 keep u far above the round-off of the positions).
constexpr real kSoft = 2e6, kHeavy = 981.0;

template <int D>
real hanging_displacement(real alpha, DampingForm form) {
    SmallWorldParams p;
    p.normal_stiffness = p.shear_stiffness = kSoft;
    p.damping = alpha;
    p.bond_tensile_strength = kStrong;
    p.bond_shear_strength = kStrong;
    World<D> w = small_world<D>(p);
    add_ball(w, Vec<D>{}, kR, {}, Constraint::Fixed);
    add_ball(w, along_x<D>(2 * kR), kR);
    w.add_bond(0, 1);
    w.settings.gravity = along_x<D>(kHeavy);
    w.settings.damping_form = form;
    w.run(3000);
    return w.particles.position[1][0] - 2 * kR;
}

TEST(Damping, StaticEquilibriumDoesNotDependOnAlpha) {
    const real u2 = mass_of<2>() * kHeavy / kSoft, u3 = mass_of<3>() * kHeavy / kSoft;
    for (real alpha : {0.2, 0.5, 0.8}) {
        EXPECT_NEAR(hanging_displacement<2>(alpha, DampingForm::NonViscous) / u2, 1.0, 1e-9);
        EXPECT_NEAR(hanging_displacement<2>(alpha, DampingForm::PerComponent) / u2, 1.0, 1e-9);
        EXPECT_NEAR(hanging_displacement<3>(alpha, DampingForm::NonViscous) / u3, 1.0, 1e-9);
    }
}

// P15: symmetric head-on collision of two equal discs (spheres) at +-v under local damping, no bond:
// compression runs on (1+alpha)k, restitution on (1-alpha)k, so e = sqrt((1-a)/(1+a)) = 0.8165 and
// t_c = (pi/2) sqrt(m*/k)(1/sqrt(1+a) + 1/sqrt(1-a)), m* = m/2. t_c/dt ~ 100: e within 5e-4 ([py]:
// 5e-5), t_c within one step (counted steps, and interpolated zero crossings of the overlap).
// Seen from a frame moving at 3v (both velocities positive throughout) the damping forces of the two
// particles are -alpha|F| on both: e = 1 (to P2's 2 (dt/t_c)^3) and the centre of mass loses
// 2 alpha x impulse = 4 alpha m v of momentum [py]. Eq 16 is not Galilean invariant.
template <int D>
struct Collision {
    real e = 0, counted = 0, interpolated = 0, momentum_change = 0, dt = 0, t_c = 0;
};

template <int D>
Collision<D> collide(real frame_velocity) {
    SmallWorldParams p;
    p.damping = kAlpha;
    World<D> w = small_world<D>(p);
    const real m = mass_of<D>(), v = 1.0;
    const real t_c0 = kPi * std::sqrt(0.5 * m / kK);
    Collision<D> c;
    c.dt = t_c0 / 100;
    c.t_c = 0.5 * kPi * std::sqrt(0.5 * m / kK) * (1 / std::sqrt(1 + kAlpha) + 1 / std::sqrt(1 - kAlpha));
    const real gap = 0.6 * v * c.dt;
    add_ball(w, along_x<D>(-kR - 0.5 * gap), kR, along_x<D>(frame_velocity + v));
    add_ball(w, along_x<D>(kR + 0.5 * gap), kR, along_x<D>(frame_velocity - v));
    fixed_step(w, c.dt);
    w.prepare();
    std::vector<real> overlap;
    bool touched = false;
    for (int s = 0; s < 1000; ++s) {
        const real o = 2 * kR - (w.particles.position[1][0] - w.particles.position[0][0]);
        overlap.push_back(o);
        w.step();
        if (o > 0) {
            touched = true;
            c.counted += c.dt;
            EXPECT_LT(w.contacts.normal_force[0], 0);
        } else if (touched) {
            break;
        }
    }
    EXPECT_TRUE(touched);
    std::vector<real> crossings;
    for (std::size_t n = 0; n + 1 < overlap.size(); ++n)
        if ((overlap[n] > 0) != (overlap[n + 1] > 0))
            crossings.push_back((real(n) + overlap[n] / (overlap[n] - overlap[n + 1])) * c.dt);
    EXPECT_EQ(crossings.size(), 2u);
    if (crossings.size() == 2) c.interpolated = crossings[1] - crossings[0];
    const Vec<D>& v0 = w.particles.velocity[0];
    const Vec<D>& v1 = w.particles.velocity[1];
    c.e = (v1[0] - v0[0]) / (2 * v);
    c.momentum_change = m * (v0[0] + v1[0]) - 2 * m * frame_velocity;
    EXPECT_EQ(v0[1], 0.0);
    return c;
}

template <int D>
void head_on_collision() {
    const Collision<D> c = collide<D>(0.0);
    EXPECT_NEAR(c.e, kAmplitudeRatio, 5e-4);
    EXPECT_NEAR(c.counted, c.t_c, c.dt);
    EXPECT_NEAR(c.interpolated, c.t_c, c.dt);
    EXPECT_NEAR(c.momentum_change, 0.0, 1e-14 * mass_of<D>());
    std::printf("P15 %dD: e - e_exact = %.2e, t_c: counted %+.2f dt, interpolated %+.2f dt\n", D, c.e - kAmplitudeRatio,
                (c.counted - c.t_c) / c.dt, (c.interpolated - c.t_c) / c.dt);

    const Collision<D> moving = collide<D>(3.0);
    EXPECT_NEAR(moving.e, 1.0, 2 * std::pow(1.0 / 100, 3));
    EXPECT_NEAR(moving.momentum_change / (-4 * kAlpha * mass_of<D>() * 1.0), 1.0, 1e-4);
    std::printf("P15 %dD, frame at 3v: e - 1 = %.2e, momentum change / (-4 alpha m v) - 1 = %.2e\n", D, moving.e - 1,
                moving.momentum_change / (-4 * kAlpha * mass_of<D>()) - 1);
}

TEST(Damping, HeadOnCollisionRestitutionAndContactTime) {
    head_on_collision<2>();
    head_on_collision<3>();
}
