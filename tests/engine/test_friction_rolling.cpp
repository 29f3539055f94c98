// P5 and P6 of VALIDATION.md section 1: friction and rolling on a plane wall under gravity, with the
// incremental tangential spring capped at mu |F_n|. One ball on the plane x_D = 0 (normal +y in 2D, +z in
// 3D), started at the static overlap m g cos(theta)/k_n so that it does not bounce. An incline is made by
// rotating the gravity vector by theta in the plane of the motion; the wall stays fixed.
// 2D: disc r = 1 mm, rho = 2650, k_n = k_t = 2e10 Pa (per metre). 3D: sphere r = 1 mm, rho = 2650,
// k_n = k_t = 2e7 N/m (E ~ k/r = 20 GPa; the default 2e10 N/m would need ~30x more steps for the same time).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "support/world_builder.hpp"

using namespace rockdem;
using namespace rockdem::test;

namespace {

constexpr double kRadius = 1e-3;
constexpr double kGravity = 9.81;
constexpr double kDeg = std::numbers::pi / 180.0;

template <int D>
double default_stiffness() {
    return D == 2 ? 2e10 : 2e7;
}

/// A ball resting on the plane (normal n = e_D) with friction mu, gravity g (sin theta t - cos theta n), and
/// initial velocity v0 t (taken as v^(-1/2)). The tangent t is +x in 2D and a skew in-plane direction in 3D.
template <int D>
struct Floor {
    World<D> w;
    Vec<D> n{}, t{};
    double m = 0, inertia = 0, dt = 0, k_n = 0;

    Floor(double mu, double theta, double v0, bool rotation_locked) {
        SmallWorldParams params;
        params.normal_stiffness = params.shear_stiffness = k_n = default_stiffness<D>();
        params.friction_coefficient = mu;
        w = small_world<D>(params);
        n[D - 1] = 1;
        if constexpr (D == 2)
            t = v2(1, 0);
        else
            t = v3(0.6, 0.8, 0);
        w.add_plane("floor", Vec<D>{}, n, 0);
        ParticleSpec<D> s;
        s.radius = kRadius;
        s.velocity = v0 * t;
        s.rotation_locked = rotation_locked;
        s.position = n;  // placed below, once the mass is known
        w.add_particle(s);
        m = w.particles.mass[0];
        inertia = w.particles.inertia[0];
        w.particles.position[0] = (kRadius - m * kGravity * std::cos(theta) / k_n) * n;  // static overlap
        w.settings.gravity = kGravity * (std::sin(theta) * t - std::cos(theta) * n);
        w.settings.auto_time_step = false;
        // Half of the exact critical step of the tangential-rotational mode of a ball on a wall,
        // 2 / sqrt(k_t (1/m + R^2/I)), which is also the engine's estimate for one wall contact.
        dt = 0.5 * 2.0 / std::sqrt(k_n * (1.0 / m + kRadius * kRadius / inertia));
        w.settings.time_step = dt;
        w.prepare();
    }

    double speed() const { return dot(w.particles.velocity[0], t); }
    /// Angular velocity about the rolling axis n x t (positive when rolling forward along t).
    double spin() const {
        if constexpr (D == 2)
            return w.particles.angular_velocity[0] * cross(n, t);
        else
            return dot(w.particles.angular_velocity[0], cross(n, t));
    }
    /// Slip speed of the contact point along t: v - w R (the lever arm R - delta/2 differs by ~1e-9).
    double slip() const { return speed() - spin() * kRadius; }
    double along() const { return dot(w.particles.position[0], t); }
    /// Tangential force of the wall on the ball, along t [N] (2D: N/m).
    double friction_force() const {
        double f = 0;
        for (std::size_t k = 0; k < w.wall_contacts.size(); ++k) f += dot(w.wall_contacts.load[k].force, t);
        return f;
    }
};

/// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
    const double nn = double(x.size());
    double sx = 0, sy = 0;
    for (std::size_t k = 0; k < x.size(); ++k) sx += x[k], sy += y[k];
    const double mx = sx / nn, my = sy / nn;
    double sxy = 0, sxx = 0;
    for (std::size_t k = 0; k < x.size(); ++k) sxy += (x[k] - mx) * (y[k] - my), sxx += (x[k] - mx) * (x[k] - mx);
    return sxy / sxx;
}

struct SlideToRoll {
    double t_s = -1;          ///< time at which the slip first reaches zero [s]
    double v_f = 0, w_f = 0;  ///< window means after the transition [m/s], [rad/s]
    double energy_lost = 0;   ///< 1/2 m v0^2 - (E_kin + U) in the window [J] (2D: J/m)
    double dissipation = 0;   ///< sum of -F_t . slip dt over the run [J] (2D: J/m)
    double mass = 0;
};

/// P5: the ball starts sliding at v0 with w0 = 0 on a level floor and runs until it rolls.
template <int D>
SlideToRoll slide_to_roll(double mu, double v0, double expected_t_s) {
    Floor<D> f(mu, 0.0, v0, false);
    SlideToRoll out;
    out.mass = f.m;
    const long transition = long(expected_t_s / f.dt);
    const long window_start = transition + transition / 5, window = 4000;
    double s_prev = f.slip(), v_sum = 0, w_sum = 0, e_sum = 0;
    for (long step = 0; step < window_start + window; ++step) {
        const double slip_before = f.slip();  // v^(n-1/2): the slip the contact sees in this step
        f.w.step();
        out.dissipation += -f.friction_force() * slip_before * f.dt;
        const double s = f.slip();  // at t = (n + 1/2) dt
        if (out.t_s < 0 && s_prev > 0 && s <= 0) out.t_s = (double(step) - 0.5 + s_prev / (s_prev - s)) * f.dt;
        s_prev = s;
        if (step >= window_start) {
            v_sum += f.speed(), w_sum += f.spin();
            e_sum += f.w.kinetic_energy() + f.w.elastic_energy();
        }
    }
    out.v_f = v_sum / window, out.w_f = w_sum / window;
    out.energy_lost = 0.5 * f.m * v0 * v0 - e_sum / window;
    return out;
}

}  // namespace

// P5, disc: sliding at v0 = 0.1 m/s with w0 = 0 on a level floor (mu = 0.5) turns into rolling at
// t_s = v0/(3 mu g) with v_f = 2/3 v0, w_f = v_f/R, energy lost m v0^2/6, equal to the friction work
// mu F_n x slip. Tol: v_f 1e-4 relative, t_s 1%, energies 1%.
TEST(Rolling, SlidingDiscTurnsIntoRolling) {
    const double mu = 0.5, v0 = 0.1;
    const double t_s = v0 / (3 * mu * kGravity);
    const SlideToRoll r = slide_to_roll<2>(mu, v0, t_s);
    EXPECT_NEAR(r.t_s / t_s, 1.0, 0.01);
    EXPECT_NEAR(r.v_f / (2.0 / 3.0 * v0), 1.0, 1e-4);
    EXPECT_NEAR(r.w_f * kRadius / r.v_f, 1.0, 1e-4);
    const double lost = r.mass * v0 * v0 / 6;
    EXPECT_NEAR(r.energy_lost / lost, 1.0, 0.01);
    EXPECT_NEAR(r.dissipation / lost, 1.0, 0.01);
    std::printf("P5 disc: t_s err %9.2e, v_f err %9.2e, w_f R/v_f - 1 %9.2e, loss err %9.2e, "
                "friction work err %9.2e\n",
                r.t_s / t_s - 1, r.v_f / (2.0 / 3.0 * v0) - 1, r.w_f * kRadius / r.v_f - 1, r.energy_lost / lost - 1,
                r.dissipation / lost - 1);
}

// P5, sphere: t_s = 2 v0/(7 mu g), v_f = 5/7 v0, w_f = v_f/R, energy lost m v0^2/7 (moving along a skew
// direction of the floor). Tol: v_f 1e-4 relative, t_s 1%, energies 1%.
TEST(Rolling, SlidingSphereTurnsIntoRolling) {
    const double mu = 0.5, v0 = 0.1;
    const double t_s = 2 * v0 / (7 * mu * kGravity);
    const SlideToRoll r = slide_to_roll<3>(mu, v0, t_s);
    EXPECT_NEAR(r.t_s / t_s, 1.0, 0.01);
    EXPECT_NEAR(r.v_f / (5.0 / 7.0 * v0), 1.0, 1e-4);
    EXPECT_NEAR(r.w_f * kRadius / r.v_f, 1.0, 1e-4);
    const double lost = r.mass * v0 * v0 / 7;
    EXPECT_NEAR(r.energy_lost / lost, 1.0, 0.01);
    EXPECT_NEAR(r.dissipation / lost, 1.0, 0.01);
    std::printf("P5 sphere: t_s err %9.2e, v_f err %9.2e, w_f R/v_f - 1 %9.2e, loss err %9.2e, "
                "friction work err %9.2e\n",
                r.t_s / t_s - 1, r.v_f / (5.0 / 7.0 * v0) - 1, r.w_f * kRadius / r.v_f - 1,
                r.energy_lost / lost - 1, r.dissipation / lost - 1);
}

// ======================================================================================================
// P6: incline at angle theta, mu = 0.839 (the paper's value, arctan = 40.0 deg)
// ======================================================================================================

namespace {

constexpr double kMu = 0.839;

struct InclineRun {
    double acceleration = 0;          ///< least-squares slope of v^(n+1/2) against t over the window [m/s^2]
    double angular_acceleration = 0;  ///< the same for the spin about n x t [rad/s^2]
    double drift = 0;                 ///< |x_end - x_window_start| along t [m]
    double max_tangential_speed = 0;  ///< largest |v| in the window [m/s]
};

/// Start at rest on the incline, let `transient` steps pass, then measure over `window` steps.
template <int D>
InclineRun incline(double theta, bool rotation_locked, long transient = 2000, long window = 10000) {
    Floor<D> f(kMu, theta, 0.0, rotation_locked);
    f.w.run(transient);
    std::vector<double> t, v, w;
    t.reserve(window), v.reserve(window), w.reserve(window);
    const double x0 = f.along();
    InclineRun out;
    for (long s = 0; s < window; ++s) {
        f.w.step();
        t.push_back(f.w.time() - 0.5 * f.dt);  // v^(n+1/2) belongs to t = (n + 1/2) dt
        v.push_back(f.speed());
        w.push_back(f.spin());
        out.max_tangential_speed = std::max(out.max_tangential_speed, std::abs(f.speed()));
    }
    out.acceleration = slope(t, v);
    out.angular_acceleration = slope(t, w);
    out.drift = std::abs(f.along() - x0);
    return out;
}

template <int D>
void expect_rotation_locked_incline() {
    // Sticks for tan(theta) <= mu: 37 deg (tan = 0.754). Drift after the transient < 1e-9 m.
    const InclineRun stick = incline<D>(37 * kDeg, true);
    EXPECT_LT(stick.drift, 1e-9) << "D = " << D;
    EXPECT_LT(std::abs(stick.acceleration), 1e-6 * kGravity);
    // Slides for tan(theta) > mu: 43 deg (tan = 0.933), a = g (sin - mu cos). Tol 0.5%.
    const double theta = 43 * kDeg;
    const InclineRun slide = incline<D>(theta, true);
    const double a = kGravity * (std::sin(theta) - kMu * std::cos(theta));
    EXPECT_NEAR(slide.acceleration / a, 1.0, 5e-3) << "D = " << D;
    EXPECT_EQ(slide.angular_acceleration, 0.0);
    std::printf("P6a D=%d: stick drift %.2e m; slide a err %9.2e\n", D, stick.drift, slide.acceleration / a - 1);
}

/// Free ball: rolls with a = g sin / (1 + I/(m R^2)) if tan(theta) <= (1 + m R^2/I) mu, else slides with
/// a = g (sin - mu cos) and angular acceleration mu g cos m R / I.
template <int D>
void expect_free_incline(double theta_roll, double theta_slide) {
    const double i_over_mr2 = D == 2 ? 0.5 : 0.4;
    const double threshold = (1 + 1 / i_over_mr2) * kMu;  // 3 mu (disc), 3.5 mu (sphere)
    ASSERT_LT(std::tan(theta_roll), threshold);
    ASSERT_GT(std::tan(theta_slide), threshold);

    const InclineRun roll = incline<D>(theta_roll, false);
    const double a_roll = kGravity * std::sin(theta_roll) / (1 + i_over_mr2);  // 2/3 or 5/7 g sin
    EXPECT_NEAR(roll.acceleration / a_roll, 1.0, 5e-3) << "D = " << D;
    EXPECT_NEAR(roll.angular_acceleration * kRadius / a_roll, 1.0, 5e-3) << "D = " << D;  // rolls: alpha R = a

    const InclineRun slide = incline<D>(theta_slide, false);
    const double a_slide = kGravity * (std::sin(theta_slide) - kMu * std::cos(theta_slide));
    const double alpha_slide = kMu * kGravity * std::cos(theta_slide) / (i_over_mr2 * kRadius);  // mu g cos mR/I
    EXPECT_NEAR(slide.acceleration / a_slide, 1.0, 5e-3) << "D = " << D;
    EXPECT_NEAR(slide.angular_acceleration / alpha_slide, 1.0, 5e-3) << "D = " << D;
    std::printf("P6b D=%d: roll %.0f deg a err %9.2e alpha R err %9.2e; slide %.0f deg a err %9.2e alpha err %9.2e\n",
                D, theta_roll / kDeg, roll.acceleration / a_roll - 1, roll.angular_acceleration * kRadius / a_roll - 1,
                theta_slide / kDeg, slide.acceleration / a_slide - 1, slide.angular_acceleration / alpha_slide - 1);
}

}  // namespace

// P6 (a), disc with its rotation locked: sticks if tan(theta) <= mu (drift < 1e-9 m after the transient),
// else slides with a = g (sin theta - mu cos theta). Tol 0.5%.
TEST(Incline, RotationLockedDiscSticksOrSlides) { expect_rotation_locked_incline<2>(); }

// P6 (a), the same for a sphere.
TEST(Incline, RotationLockedSphereSticksOrSlides) { expect_rotation_locked_incline<3>(); }

// P6 (b), free disc: rolls with a = 2/3 g sin(theta) if tan(theta) <= 3 mu (threshold 68.3 deg; 65 deg
// tested), else slides with a = g (sin - mu cos) and angular acceleration 2 mu g cos / R (72 deg). Tol 0.5%.
TEST(Incline, FreeDiscRollsOrSlides) { expect_free_incline<2>(65 * kDeg, 72 * kDeg); }

// P6 (b), free sphere: rolls with a = 5/7 g sin(theta) if tan(theta) <= 3.5 mu (threshold 71.2 deg; 68 deg
// tested), else slides with a = g (sin - mu cos) and angular acceleration 5/2 mu g cos / R (74 deg). Tol 0.5%.
TEST(Incline, FreeSphereRollsOrSlides) { expect_free_incline<3>(68 * kDeg, 74 * kDeg); }
