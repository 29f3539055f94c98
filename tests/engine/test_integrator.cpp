// P1 (VALIDATION.md section 1): the central-difference scheme, Eqs. (4)-(6), reproduces the exact discrete
// solution of a harmonic oscillator. One free particle is bonded to a fixed particle and moves along the
// bond, so the spring is the linear bond spring F_n = k_n (d - d0) in tension and in compression (no contact
// loss) and the particle is a single-DOF oscillator with w = sqrt(k_n/m). The leapfrog then gives exactly
//   x_n = x0 cos(n theta) + C2 sin(n theta),  cos(theta) = 1 - (w dt)^2/2,
//   C2 = (x1 - x0 cos theta)/sin theta,  x1 = x0 + dt v^(1/2),  v^(1/2) = v^(-1/2) - w^2 x0 dt,
// where x is the displacement from the unstressed position along the bond and v^(-1/2) is the velocity
// given to the particle (the start-up convention).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "support/world_builder.hpp"

using namespace rockdem;
using namespace rockdem::test;

namespace {

struct OscillatorResult {
    double max_relative_error = 0;  ///< max_n |x_n - exact_n| / amplitude
    double amplitude = 0;
    double max_tangential_drift = 0;  ///< largest displacement off the bond axis [m]
};

/// One particle bonded to a fixed one along `axis`, started at displacement x0 (stretch > 0) with
/// v^(-1/2) = w y0 along the axis (y0 [m]: the velocity as a length), run `steps` steps at w dt = `w_dt`.
template <int D>
OscillatorResult run_oscillator(const Vec<D>& axis_in, double x0, double y0, double w_dt, long steps) {
    SmallWorldParams params;
    params.bond_tensile_strength = 1e30;  // never breaks: a linear spring in tension and compression
    params.bond_shear_strength = 1e30;
    World<D> w = small_world<D>(params);
    const double r = 1e-3;
    const Vec<D> axis = axis_in / norm(axis_in);
    // The fixed particle sits at -2r along the axis, so the free one oscillates about the origin and its
    // position carries the displacement with full relative precision.
    add_ball<D>(w, -2 * r * axis, r, {}, Constraint::Fixed);
    add_ball<D>(w, Vec<D>{}, r, {});
    w.add_bond(0, 1);  // d0 = 2r, stress-free
    const double m = w.particles.mass[1];
    const double k = params.normal_stiffness;
    const double omega = std::sqrt(k / m);
    const double v0 = omega * y0;
    w.particles.position[1] = x0 * axis;
    w.particles.velocity[1] = v0 * axis;
    const double dt = w_dt / omega;
    w.settings.auto_time_step = false;
    w.settings.time_step = dt;
    w.prepare();

    // Exact discrete solution, evaluated in long double so that the reference's own round-off (n theta
    // reaches 5e3 rad) stays far below the tolerance. theta = 2 asin(w dt / 2) is the same as
    // acos(1 - (w dt)^2/2), without the cancellation of acos near 1; w dt is formed from the double values of
    // k, m and dt that the engine uses.
    using ld = long double;
    const ld wdt = std::sqrt(ld(k) / ld(m)) * ld(dt);
    const ld theta = 2 * std::asin(0.5L * wdt);
    const ld v_half = ld(v0) - ld(k) / ld(m) * ld(x0) * ld(dt);
    const ld x1 = ld(x0) + ld(dt) * v_half;
    const ld c2 = (x1 - ld(x0) * std::cos(theta)) / std::sin(theta);
    OscillatorResult res;
    res.amplitude = double(std::hypot(ld(x0), c2));
    for (long n = 0; n <= steps; ++n) {
        const Vec<D> x = w.particles.position[1];
        const double along = dot(x, axis);
        const double exact = double(ld(x0) * std::cos(ld(n) * theta) + c2 * std::sin(ld(n) * theta));
        res.max_relative_error = std::max(res.max_relative_error, std::abs(along - exact) / res.amplitude);
        res.max_tangential_drift = std::max(res.max_tangential_drift, norm(x - along * axis));
        if (n < steps) w.step();
    }
    return res;
}

}  // namespace

// P1, 2D: disc mass m = rho pi r^2 (per metre), x_n = x0 cos(n theta) + C2 sin(n theta) to 1e-12 relative
// over 1e4 steps, starting from a stretched bond with a velocity (both terms of the solution).
TEST(Integrator, HarmonicOscillatorMatchesExactDiscreteSolution2D) {
    {
        World<2> w = small_world<2>();
        add_ball<2>(w, v2(0, 0), 1e-3);
        EXPECT_NEAR(w.particles.mass[0], 2650.0 * std::numbers::pi * 1e-6, 1e-15 * w.particles.mass[0]);
    }
    for (double w_dt : {0.1, 0.5}) {
        const auto res = run_oscillator<2>(v2(1, 0), 1e-4, 8e-5, w_dt, 10000);
        EXPECT_LE(res.max_relative_error, 1e-12) << "w dt = " << w_dt;
        std::printf("P1 D=%d w dt %.2f: max rel err %.3g\n", 2, w_dt, res.max_relative_error);
        EXPECT_LE(res.max_tangential_drift, 1e-12 * res.amplitude);
    }
    // Along a skew axis (the bond normal is then computed from rounded components).
    const auto skew = run_oscillator<2>(v2(3, 4), -8e-5, -1e-4, 0.3, 10000);
    EXPECT_LE(skew.max_relative_error, 1e-12);
    EXPECT_LE(skew.max_tangential_drift, 1e-11 * skew.amplitude);  // round-off of the skew normal
}

// P1, 3D: the same exact discrete solution for a sphere (m = 4/3 rho pi r^3), along a skew axis.
TEST(Integrator, HarmonicOscillatorMatchesExactDiscreteSolution3D) {
    {
        World<3> w = small_world<3>();
        add_ball<3>(w, v3(0, 0, 0), 1e-3);
        EXPECT_NEAR(w.particles.mass[0], 2650.0 * 4.0 / 3.0 * std::numbers::pi * 1e-9, 1e-15 * w.particles.mass[0]);
    }
    for (double w_dt : {0.1, 0.5}) {
        const auto res = run_oscillator<3>(v3(1, 2, 2), 1e-4, 8e-5, w_dt, 10000);
        EXPECT_LE(res.max_relative_error, 1e-12) << "w dt = " << w_dt;
        std::printf("P1 D=%d w dt %.2f: max rel err %.3g\n", 3, w_dt, res.max_relative_error);
        EXPECT_LE(res.max_tangential_drift, 1e-11 * res.amplitude);
    }
    // Start at rest from a compressed bond: C2 follows from v^(1/2) = -w^2 x0 dt alone.
    const auto rest = run_oscillator<3>(v3(0, 0, 1), -1e-4, 0.0, 0.2, 10000);
    EXPECT_LE(rest.max_relative_error, 1e-12);
}

// Eq. (9): the orientation of a free particle spinning at a constant angular velocity w is the rotation by
// w t about w's axis: in 2D theta = w t, in 3D the quaternion (cos(|w| t / 2), sin(|w| t / 2) w / |w|). Both
// the small-angle series (|w| dt < 0.01 rad) and the sine and cosine branch, and the unit length of the
// quaternion after 2 x 10^4 steps (the 2D angle is a sum of 2 x 10^4 rounded terms).
TEST(Integrator, OrientationFollowsAConstantSpin) {
    for (const real w_dt : {1e-4, 3e-3, 0.05}) {
        const real dt = 1e-7, spin = w_dt / dt;
        const long steps = 20000;
        {
            World<2> w = small_world<2>();
            w.settings.auto_time_step = false, w.settings.time_step = dt;
            w.settings.allow_unstable_time_step = true;  // a lone particle: no contact sets the step
            add_ball<2>(w, v2(0, 0), 1e-3);
            w.particles.angular_velocity[0] = spin;
            w.prepare();
            w.run(steps);
            EXPECT_NEAR(w.particles.orientation[0], spin * dt * steps, 2e-11 * spin * dt * steps) << "w dt " << w_dt;
        }
        {
            World<3> w = small_world<3>();
            w.settings.auto_time_step = false, w.settings.time_step = dt;
            w.settings.allow_unstable_time_step = true;
            add_ball<3>(w, v3(0, 0, 0), 1e-3);
            const Vec3 axis{{2.0 / 3, -1.0 / 3, 2.0 / 3}};
            w.particles.angular_velocity[0] = spin * axis;
            w.prepare();
            w.run(steps);
            const real half = 0.5 * spin * dt * steps;
            const auto& q = w.particles.orientation[0];
            // The turn, folded into one revolution of the quaternion (period 4 pi in the angle).
            EXPECT_NEAR(q[0], std::cos(half), 1e-9) << "w dt " << w_dt;
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(q[k + 1], std::sin(half) * axis[k], 1e-9) << "w dt " << w_dt;
            EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-14) << "w dt " << w_dt;
        }
    }
}

namespace {

/// A pinned particle (constraint "pinned": the centre fixed, the rotation free) on a floor that slides along +x
/// with friction: each step its centre stays exactly where it was, its velocity is 0, and its spin grows by
/// the moment M of the floor's force about its centre over its moment of inertia, w^(n+1/2) = w^(n-1/2) + (M/I) dt.
template <int D>
void expect_pinned_particle_spins() {
    SmallWorldParams prm;
    prm.friction_coefficient = 0.5;
    World<D> w = small_world<D>(prm);
    const real r = 1e-3, overlap = 2e-6;
    Vec<D> centre{};
    centre[0] = 0.25e-3, centre[D - 1] = 0.5e-3;  // not at the origin: a displacement would show in every bit
    Vec<D> given_velocity{};
    given_velocity[0] = 1.0;  // refused for a pinned particle: its centre does not move
    add_ball<D>(w, centre, r, given_velocity, Constraint::Pinned);
    Vec<D> floor_point = centre, up{}, slide{};
    floor_point[D - 1] -= r - overlap, up[D - 1] = 1, slide[0] = 0.05;
    const Index floor = w.add_plane("floor", floor_point, up, 0);
    w.walls[floor].velocity = slide;
    w.prepare();  // the automatic step: from the particle's rotation alone
    const real dt = w.time_step(), inertia = w.particles.inertia[0];
    ASSERT_GT(dt, 0);
    Spin<D> spin = w.particles.angular_velocity[0];
    real largest_moment = 0, first_spin_about_z_or_minus_y = 0;
    for (int n = 0; n < 400; ++n) {
        w.step();
        const Spin<D> moment = w.particles.torque[0];
        const Spin<D> expected = spin + (moment * (1.0 / inertia)) * dt;  // Eqs. (7)-(8), no damping
        spin = w.particles.angular_velocity[0];
        ASSERT_EQ(spin, expected) << "step " << n;
        ASSERT_EQ(w.particles.position[0], centre) << "step " << n;
        ASSERT_EQ(w.particles.velocity[0], Vec<D>{}) << "step " << n;
        if (n == 0) {
            if constexpr (D == 2)
                first_spin_about_z_or_minus_y = spin;
            else
                first_spin_about_z_or_minus_y = -spin[1];
        }
        // The moment is that of the floor's tangential force F_x about the centre, at a lever between r - overlap
        // and r (the contact point lies in the overlap).
        const real fx = w.particles.force[0][0];
        real m = 0;
        if constexpr (D == 2) {
            m = moment;
        } else {
            m = -moment[1];
            EXPECT_EQ(moment[0], 0.0);
            EXPECT_EQ(moment[2], 0.0);
        }
        if (fx != 0) {
            EXPECT_GE(m / fx, (r - overlap) * (1 - 1e-12)) << "step " << n;  // the lever
            EXPECT_LE(m / fx, r * (1 + 1e-12)) << "step " << n;
        }
        largest_moment = std::max(largest_moment, std::abs(m));
    }
    EXPECT_GT(largest_moment, 0);
    // On the first step the floor drags the bottom of the particle along +x: it starts to turn counter-clockwise
    // seen from +z (2D), about -y (3D); then the tangential spring and the particle's inertia oscillate.
    EXPECT_GT(first_spin_about_z_or_minus_y, 0);
}

}  // namespace

TEST(Integrator, PinnedParticleSpinsWithMOverIAndStaysExactlyInPlace) {
    expect_pinned_particle_spins<2>();
    expect_pinned_particle_spins<3>();
}
