// The parallel bond (contact/parallel_bond.hpp) in the engine, 2D and 3D, against exact answers:
//   the rotational period of a bonded disc/sphere on its bending (and twisting) spring;
//   a straight chain of bonded discs/spheres as a cantilever under a tip load and under a tip moment, against the
//   exact solution of the discrete beam (each bond a shear spring at the contact point and a bending spring);
//   energy conservation of an undamped vibrating bonded lattice;
//   1 thread against 2 threads, bitwise;
//   a pair computed by the engine as by the kernel.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "contact/parallel_bond.hpp"
#include "core/threads.hpp"
#include "support/same_state.hpp"
#include "support/world_builder.hpp"

namespace rockdem::test {
namespace {

constexpr real kR = 1e-3;          // radius [m]
constexpr real kDensity = 2650;    // [kg/m^3]
constexpr real kBondKn = 2.5e13;   // kb_n [Pa/m]
constexpr real kBondKs = 1.0e13;   // kb_s [Pa/m]

ParallelBondParams bond_params(real contact_kn = 1e9) {
    ParallelBondParams p;
    p.normal_stiffness = contact_kn;
    p.shear_stiffness = 0.5 * contact_kn;
    p.friction_coefficient = 0.5;
    p.radius_multiplier = 1.0;
    p.bond_normal_stiffness = kBondKn;
    p.bond_shear_stiffness = kBondKs;
    p.bond_tensile_strength = 1e12;  // unbreakable unless a test says otherwise
    p.bond_cohesion = 1e12;
    p.bond_friction_angle = 30 * std::numbers::pi / 180;
    p.moment_contribution = 1.0;
    return ParallelBond::prepared(p);
}

/// A world of one material ("rock", `density`, damping alpha) whose rock-rock pair is the parallel bond p.
template <int D>
World<D> pbond_world(const ParallelBondParams& p, real damping = 0.0, real density = kDensity) {
    SmallWorldParams s;
    s.density = density;
    s.damping = damping;
    World<D> w = small_world<D>(s);
    w.interactions.template set_model<ParallelBond>(0, 0, p);
    return w;
}

template <int D>
Vec<D> along_x(real x) {
    Vec<D> v{};
    v[0] = x;
    return v;
}

/// The last bond's patch section (both radii kR).
template <int D>
BondSection section() {
    return bond_section<D>(1.0, kR, kR);
}

// ---- the rotational period ------------------------------------------------------------------------------

/// Disc/sphere A fixed at the origin, B pinned (centre held, rotation free) at distance d on +x, bonded across a
/// gap (no linear contact), B spinning at w0 about `axis`. Returns the period of B's spin from its zero crossings.
template <int D>
real measured_period(const Spin<D>& w0, real dt, int periods_wanted, real expected_period) {
    const real d = 2 * kR * (1 + 1e-3);
    World<D> w = pbond_world<D>(bond_params());
    add_ball<D>(w, Vec<D>{}, kR, {}, Constraint::Fixed);
    ParticleSpec<D> b;
    b.position = along_x<D>(d);
    b.radius = kR;
    b.constraint = Constraint::Pinned;
    b.angular_velocity = w0;
    w.add_particle(b);
    w.add_bond(0, 1);
    w.settings.auto_time_step = false;
    w.settings.time_step = dt;
    w.prepare();
    auto spin = [&] {
        if constexpr (D == 2)
            return w.particles.angular_velocity[1];
        else
            return dot(w.particles.angular_velocity[1], w0) / norm(w0);
    };
    // w^(n+1/2) after step n is the spin over ((n + 1/2) dt - ...): crossings of its sign, interpolated linearly,
    // at half steps; the differences of their times cancel any offset.
    std::vector<real> down;  // times of the + to - crossings
    real last = spin();
    const long steps = long(std::ceil((periods_wanted + 1.5) * expected_period / dt));
    for (long n = 0; n < steps; ++n) {
        w.step();
        const real now = spin();
        if (last > 0 && now <= 0) down.push_back((real(n) - 0.5 + last / (last - now)) * dt);
        last = now;
    }
    EXPECT_GE(int(down.size()), periods_wanted + 1);
    return (down.back() - down.front()) / real(down.size() - 1);
}

/// The period of the central-difference oscillator of natural frequency omega at step dt: 2 pi / Omega with
/// sin(Omega dt / 2) = omega dt / 2 (exact for the discrete scheme).
real discrete_period(real omega, real dt) { return 2 * std::numbers::pi * dt / (2 * std::asin(0.5 * omega * dt)); }

TEST(ParallelBondEngine, RotationalPeriodOfABondedDiscOnItsBendingSpring) {
    // B turning about its centre bends the bond (kb_n I theta) and shears it at the contact point, a = d/2 from
    // B's centre (kb_s A (a theta) at the arm a): K = kb_n I + kb_s A a^2, T = 2 pi sqrt(I_B / K).
    const BondSection s = section<2>();
    const real a = kR * (1 + 1e-3);
    const real inertia = 0.5 * kDensity * std::numbers::pi * kR * kR * kR * kR;  // 1/2 m r^2, per metre
    const real stiffness = kBondKn * s.inertia + kBondKs * s.area * a * a;
    const real omega = std::sqrt(stiffness / inertia), dt = 0.05 / omega;
    const real t = measured_period<2>(1.0, dt, 5, 2 * std::numbers::pi / omega);
    EXPECT_NEAR(t / discrete_period(omega, dt), 1.0, 1e-6);
}

TEST(ParallelBondEngine, RotationalPeriodOfABondedSphereInBendingAndInTwist) {
    const BondSection s = section<3>();
    const real a = kR * (1 + 1e-3);
    const real inertia = 0.4 * (4.0 / 3.0) * kDensity * std::numbers::pi * kR * kR * kR * kR * kR;  // 2/5 m r^2
    // Bending, about z: K = kb_n I + kb_s A a^2.
    const real kb = kBondKn * s.inertia + kBondKs * s.area * a * a, ob = std::sqrt(kb / inertia), dtb = 0.05 / ob;
    EXPECT_NEAR(measured_period<3>(Vec3{{0, 0, 1.0}}, dtb, 5, 2 * std::numbers::pi / ob) / discrete_period(ob, dtb), 1.0, 1e-6);
    // Twist, about the normal x: K = kb_s J (a spin about n moves the contact point along nothing).
    const real kt = kBondKs * s.polar, ot = std::sqrt(kt / inertia), dtt = 0.05 / ot;
    EXPECT_NEAR(measured_period<3>(Vec3{{1.0, 0, 0}}, dtt, 5, 2 * std::numbers::pi / ot) / discrete_period(ot, dtt), 1.0, 1e-6);
}

// ---- the cantilever ---------------------------------------------------------------------------------------

/// The exact static solution of the discrete beam: particles 0..N-1 along x at spacing L (0 clamped), bond k
/// between k and k+1 a shear spring K_s at its contact point (mid-way) and a bending spring K_b; transverse loads
/// P_l (y) on the particles and a rotation theta_tip imposed on the last one (when `tip_rotation` is set, with no
/// transverse load). Bond k carries the shear V_k = sum_{l>k} P_l and the moment M_k = sum_{l>k} P_l (x_l - c_k)
/// (or, with the tip turned, the uniform M = K_b theta_tip / (N - 1)); then
///   theta_{k+1} - theta_k = M_k / K_b,   y_{k+1} - y_k = V_k / K_s + (L/2) (theta_k + theta_{k+1}).
struct BeamSolution {
    std::vector<real> y, theta;
    real tip_moment = 0;  ///< M of the last bond (the moment on the tip is -M)
};

BeamSolution discrete_beam(int n, real spacing, real ks, real kb, const std::vector<real>& load, real theta_tip, bool tip_rotation) {
    BeamSolution b;
    b.y.assign(std::size_t(n), 0), b.theta.assign(std::size_t(n), 0);
    for (int k = 0; k + 1 < n; ++k) {
        real v = 0, m = 0;
        if (tip_rotation) {
            m = kb * theta_tip / real(n - 1);
        } else {
            const real c = (real(k) + 0.5) * spacing;
            for (int l = k + 1; l < n; ++l) v += load[std::size_t(l)], m += load[std::size_t(l)] * (real(l) * spacing - c);
        }
        b.theta[std::size_t(k + 1)] = b.theta[std::size_t(k)] + m / kb;
        b.y[std::size_t(k + 1)] = b.y[std::size_t(k)] + v / ks + 0.5 * spacing * (b.theta[std::size_t(k)] + b.theta[std::size_t(k + 1)]);
        b.tip_moment = m;
    }
    return b;
}

/// The rotation of particle p about z (2D: its angle; 3D: from its quaternion, about z).
template <int D>
real rotation_about_z(const World<D>& w, Index p) {
    if constexpr (D == 2)
        return w.particles.orientation[std::size_t(p)];
    else
        return 2 * std::atan2(w.particles.orientation[std::size_t(p)][3], w.particles.orientation[std::size_t(p)][0]);
}

constexpr int kChain = 6;
constexpr real kSpacing = 2 * kR * (1 + 1e-3);  // a small gap: the bonds alone, no linear contact

/// A clamped chain (particle 0 fixed) with damping, for the static solutions.
template <int D>
World<D> chain(real tip_density) {
    World<D> w = pbond_world<D>(bond_params(), 0.7);
    Material tip;
    tip.name = "tip";
    tip.density = tip_density;
    tip.translational_damping = tip.rotational_damping = 0.7;
    w.add_material(tip);
    w.interactions.template set_model<ParallelBond>(0, 0, bond_params());
    w.interactions.template set_model<ParallelBond>(0, 1, bond_params());
    w.interactions.template set_model<ParallelBond>(1, 1, bond_params());
    for (int k = 0; k < kChain; ++k) {
        ParticleSpec<D> s;
        s.position = along_x<D>(k * kSpacing);
        s.radius = kR;
        s.material = k == kChain - 1 ? 1 : 0;
        s.constraint = k == 0 ? Constraint::Fixed : Constraint::Free;
        w.add_particle(s);
        if (k > 0) w.add_bond(k - 1, k);
    }
    return w;
}

template <int D>
void expect_cantilever_under_a_tip_load() {
    // Gravity on a chain whose last particle is 100 times denser: a tip load and the chain's own small weight,
    // both in the exact solution. Small enough (rotations ~1e-7 rad) that the geometry stays linear to 1e-6.
    // 3D: the chain bends about z, the bending spring and the shear at the lever arms as in 2D (no twist).
    World<D> w = chain<D>(100 * kDensity);
    w.settings.gravity[1] = -0.1;
    w.prepare();
    // The damped chain settles geometrically, its slowest mode more slowly in 3D: 40,000 steps in 2D; in 3D the
    // tip's rotation is 5e-3 off after 40,000 steps, 1.5e-5 after 80,000, 2e-7 after 120,000.
    w.run(D == 2 ? 40000 : 120000);
    std::vector<real> load;
    for (int k = 0; k < kChain; ++k) load.push_back(w.particles.mass[std::size_t(k)] * -0.1);
    const BondSection s = section<D>();
    const BeamSolution b = discrete_beam(kChain, kSpacing, kBondKs * s.area, kBondKn * s.inertia, load, 0, false);
    const real tip = b.y.back();
    for (int k = 1; k < kChain; ++k) {
        EXPECT_NEAR(w.particles.position[std::size_t(k)][1], b.y[std::size_t(k)], 1e-5 * std::abs(tip)) << k;
        EXPECT_NEAR(rotation_about_z(w, k), b.theta[std::size_t(k)], 1e-5 * std::abs(b.theta.back())) << k;
    }
    EXPECT_LT(tip, 0);
    // The bending dominates: the shear springs alone would give only (N-1) P / K_s.
    EXPECT_GT(std::abs(tip), 10 * (kChain - 1) * std::abs(load.back()) / (kBondKs * s.area));
}

TEST(ParallelBondEngine, CantileverUnderATipLoad2D) { expect_cantilever_under_a_tip_load<2>(); }
TEST(ParallelBondEngine, CantileverUnderATipLoad3D) { expect_cantilever_under_a_tip_load<3>(); }

/// A chain along x turned about `axis` (2D: z; 3D: z or y, both perpendicular to the chain): the unit spin about
/// it, the direction e = axis x x in which a positive turn deflects the chain, and the rotation of particle p about
/// it (3D: from its quaternion (w, x, y, z), a rotation about that axis alone).
template <int D>
struct BendingAxis {
    int axis = 2;
    Spin<D> unit() const {
        if constexpr (D == 2) {
            return 1.0;
        } else {
            Vec3 a{};
            a[std::size_t(axis)] = 1;
            return a;
        }
    }
    real deflection(const World<D>& w, Index p) const {  // x_p . e, e = +y (about z) or -z (about y)
        const Vec<D>& x = w.particles.position[std::size_t(p)];
        if constexpr (D == 2) return x[1];
        return axis == 2 ? x[1] : -x[2];
    }
    real rotation(const World<D>& w, Index p) const {
        if constexpr (D == 2)
            return w.particles.orientation[std::size_t(p)];
        else
            return 2 * std::atan2(w.particles.orientation[std::size_t(p)][std::size_t(1 + axis)],
                                  w.particles.orientation[std::size_t(p)][0]);
    }
};

template <int D>
void expect_cantilever_under_a_tip_moment(const BendingAxis<D>& about) {
    // The tip's rotation is held (rotation_locked: its spin is never integrated, its translation is free): it is
    // turned at a constant spin to theta_tip, then stopped, and the chain settles under the damping. The tip then
    // carries the moment M0 = K_b theta_tip / (N - 1) and no transverse force: every bond carries the same moment
    // M0 and no shear, theta_k = k M0 / K_b and y_{k+1} - y_k = (L/2) (theta_k + theta_{k+1}). The turn starts
    // after the first step: a bond takes no increment in the step that installs it (kFresh), and the held tip's
    // spin of that step would be in its orientation but in no bond.
    World<D> w = chain<D>(kDensity);
    const Index tip = kChain - 1;
    w.particles.rotation_locked[std::size_t(tip)] = 1;
    w.prepare();
    w.step();  // installs the bonds
    constexpr int kTurn = 2000;
    const real target = 1e-6;  // rad: the geometry stays linear to ~1e-6
    w.particles.angular_velocity[std::size_t(tip)] = (target / (kTurn * w.time_step())) * about.unit();
    w.run(kTurn);
    w.particles.angular_velocity[std::size_t(tip)] = Spin<D>{};
    w.run(40000);
    const real theta_tip = about.rotation(w, tip);
    EXPECT_NEAR(theta_tip, target, 1e-9 * target);
    const BondSection s = section<D>();
    const real kb = kBondKn * s.inertia;
    const BeamSolution b = discrete_beam(kChain, kSpacing, kBondKs * s.area, kb, {}, theta_tip, true);
    const real m0 = kb * theta_tip / (kChain - 1);
    EXPECT_NEAR(b.tip_moment, m0, 1e-15 * m0);
    for (int k = 1; k < kChain; ++k) {
        EXPECT_NEAR(about.deflection(w, k), b.y[std::size_t(k)], 1e-5 * b.y.back()) << k;
        EXPECT_NEAR(about.rotation(w, k), k * m0 / kb, 1e-5 * theta_tip) << k;
    }
    // Each bond's moment on its i is M0 about the axis (3D: nothing about the other axes, no twist), no shear force.
    const auto& h = std::get<model_number<ParallelBond>()>(w.contacts.history);
    const real shear_scale = m0 / kSpacing;
    for (std::size_t c = 0; c + 1 < std::size_t(kChain); ++c) {
        if constexpr (D == 2) {
            EXPECT_NEAR(h.bond_bending_moment[c], m0, 1e-5 * m0) << c;
            EXPECT_NEAR(h.bond_shear_force[c], 0, 1e-5 * shear_scale) << c;
        } else {
            EXPECT_NEAR(dot(h.bond_bending_moment[c], about.unit()), m0, 1e-5 * m0) << c;
            EXPECT_NEAR(norm(h.bond_bending_moment[c] - m0 * about.unit()), 0, 1e-5 * m0) << c;
            EXPECT_NEAR(h.bond_twist_moment[c], 0, 1e-9 * m0) << c;
            EXPECT_NEAR(norm(h.bond_shear_force[c]), 0, 1e-5 * shear_scale) << c;
        }
    }
    EXPECT_GT(b.y.back(), 0);  // a positive turn deflects the chain along e
}

TEST(ParallelBondEngine, CantileverUnderATipMoment2D) { expect_cantilever_under_a_tip_moment<2>({}); }
TEST(ParallelBondEngine, CantileverUnderATipMoment3D) {
    expect_cantilever_under_a_tip_moment<3>({2});  // bent in the x-y plane
    expect_cantilever_under_a_tip_moment<3>({1});  // and in the x-z plane
}


// ---- a vibrating lattice: energy, threads -----------------------------------------------------------------

/// A square lattice n x n (x n in 3D) of free particles, bonded to their lattice neighbours across a small gap,
/// with random small velocities and spins (seeded), no damping, no gravity.
template <int D>
World<D> vibrating_lattice(int n, unsigned seed, real contact_kn = 1e9) {
    World<D> w = pbond_world<D>(bond_params(contact_kn));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<real> u(-1, 1);
    const int nz = D == 3 ? n : 1;
    auto index = [&](int i, int j, int k) { return Index((k * n + j) * n + i); };
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                ParticleSpec<D> s;
                s.position[0] = i * kSpacing, s.position[1] = j * kSpacing;
                if constexpr (D == 3) s.position[2] = k * kSpacing;
                s.radius = kR;
                for (int c = 0; c < D; ++c) s.velocity[c] = 1e-3 * u(rng);
                if constexpr (D == 2)
                    s.angular_velocity = 1.0 * u(rng);
                else
                    s.angular_velocity = Vec3{{u(rng), u(rng), u(rng)}};
                w.add_particle(s);
            }
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                if (i + 1 < n) w.add_bond(index(i, j, k), index(i + 1, j, k));
                if (j + 1 < n) w.add_bond(index(i, j, k), index(i, j + 1, k));
                if (D == 3 && k + 1 < nz) w.add_bond(index(i, j, k), index(i, j, k + 1));
            }
    return w;
}

template <int D>
void expect_energy_conserved() {
    // E_h = kinetic (the scheme's 1/2 m v^(n-1/2).v^(n+1/2)) + the springs' energy at x^n. The normal force and
    // the linear springs are functions of the positions; the bond's shear force and moments are accumulated from
    // increments, whose lever arms and normals change with the motion, so E_h is conserved to the second order of
    // the (here ~1e-6 rad) rotations rather than exactly: within 1e-6 of E over 20,000 steps, with no drift.
    World<D> w = vibrating_lattice<D>(D == 2 ? 6 : 4, 3);
    w.prepare();
    w.run(10);  // the first step installs the bonds (fresh: no increment), the next ones load them
    const real e0 = w.kinetic_energy() + w.elastic_energy();
    ASSERT_GT(w.elastic_energy(), 0);
    real worst = 0;
    for (int n = 0; n < 20000; ++n) {
        w.step();
        worst = std::max(worst, std::abs(w.kinetic_energy() + w.elastic_energy() - e0));
    }
    EXPECT_EQ(w.broken_bond_count(), 0);
    EXPECT_LT(worst, 1e-6 * e0);
}

TEST(ParallelBondEngine, UndampedVibratingLatticeConservesEnergy2D) { expect_energy_conserved<2>(); }
TEST(ParallelBondEngine, UndampedVibratingLatticeConservesEnergy3D) { expect_energy_conserved<3>(); }

template <int D>
void expect_one_and_two_threads_identical() {
    // A lattice large enough for the pair loop to run in parallel: 1 and 2 threads, the same bits.
    const int before = thread_count();
    auto run = [](int threads) {
        set_thread_count(threads);
        World<D> w = vibrating_lattice<D>(D == 2 ? 24 : 9, 5);
        w.prepare();
        w.run(100);
        return w;
    };
    const World<D> one = run(1), two = run(2);
    set_thread_count(before);
    ASSERT_GT(one.intact_bond_count(), 1000);
    expect_identical(one, two);
}

TEST(ParallelBondEngine, OneAndTwoThreadsGiveTheSameBits2D) { expect_one_and_two_threads_identical<2>(); }
TEST(ParallelBondEngine, OneAndTwoThreadsGiveTheSameBits3D) { expect_one_and_two_threads_identical<3>(); }

// ---- the engine and the kernel ----------------------------------------------------------------------------

/// The kinematics of pair (0, 1) at the present state, as the engine computes them (PairKinematics).
template <int D>
PairKinematics<D> kinematics_now(const World<D>& w, real d0) {
    const auto& P = w.particles;
    PairKinematics<D> k;
    const Vec<D> d = P.position[1] - P.position[0];
    k.distance = norm(d);
    k.normal = d / k.distance;
    k.contact_distance = std::min(P.radius[0] + P.radius[1], d0);
    const real overlap = P.radius[0] + P.radius[1] - k.distance;
    k.lever_i = P.radius[0] - 0.5 * overlap, k.lever_j = P.radius[1] - 0.5 * overlap;
    const Spin<D> lever_spin = k.lever_i * P.angular_velocity[0] + k.lever_j * P.angular_velocity[1];
    k.tangential_increment =
        (tangential_part(P.velocity[1] - P.velocity[0], k.normal) - spin_cross_normal(lever_spin, k.normal)) * w.time_step();
    k.rotation_increment = (P.angular_velocity[1] - P.angular_velocity[0]) * w.time_step();
    return k;
}

template <int D>
void expect_engine_as_kernel() {
    // Two free particles, bonded while overlapping slightly (the linear contact carries force too), moving and
    // spinning: for 2000 steps the engine's force and torque on both are the kernel's (the bond's strength factor
    // 0.5 handed to both; should it break, at the same step and with the same crack-log record).
    ParallelBondParams p = bond_params();
    p.bond_tensile_strength = 30e6, p.bond_cohesion = 60e6;
    p.moment_contribution = 0.7;
    World<D> w = pbond_world<D>(p);
    Vec<D> xb{}, vb{};
    xb[0] = 1.85e-3, xb[1] = 0.2e-3;  // 40 um of overlap: the linear springs carry force once the pair closes in
    vb[0] = -0.005, vb[1] = 0.01;
    Spin<D> wa{}, wb{};
    if constexpr (D == 2)
        wa = 3.0, wb = -50.0;
    else
        wa = Vec3{{1.0, 3.0, -2.0}}, wb = Vec3{{-20.0, 5.0, -50.0}};
    ParticleSpec<D> a, b;
    a.radius = kR, a.angular_velocity = wa;
    b.radius = 0.9 * kR, b.position = xb, b.velocity = vb, b.angular_velocity = wb;
    w.add_particle(a);
    w.add_particle(b);
    w.add_bond(0, 1);
    w.contacts.bond_strength_factor[0] = 0.5f;
    w.prepare();
    const real d0 = w.contacts.bond_length[0];
    Tangential<D> u{};
    std::uint8_t state = w.contacts.state[0];
    ParallelBondHistory<D> h{};
    bool broke = false;
    for (int n = 0; n < 2000 && !broke; ++n) {
        const PairKinematics<D> k = kinematics_now(w, d0);
        const ParallelBondUpdate<D> c = parallel_bond_contact<D>(p, k, kR, 0.9 * kR, d0, 0.5, u, state, h);
        u = c.shear_displacement, state = c.state, h = c.bond;
        w.step();
        const ContactResponse<D>& r = c.response.contact;
        for (int q = 0; q < D; ++q) {
            EXPECT_NEAR(w.particles.force[0][q], r.force_on_i[q], 1e-12 * norm(r.force_on_i)) << n;
            EXPECT_NEAR(w.particles.force[1][q], -r.force_on_i[q], 1e-12 * norm(r.force_on_i)) << n;
        }
        Spin<D> ti{}, tj{};
        if constexpr (D == 2) {
            ti = k.lever_i * r.shear_force + c.response.couple_on_i;
            tj = k.lever_j * r.shear_force - c.response.couple_on_i;
        } else {
            ti = k.lever_i * cross(k.normal, r.force_on_i) + c.response.couple_on_i;
            tj = k.lever_j * cross(k.normal, r.force_on_i) - c.response.couple_on_i;
        }
        EXPECT_LT(norm(w.particles.torque[0] - ti), 1e-12 * (norm(ti) + norm(tj)) + 1e-30) << n;
        EXPECT_LT(norm(w.particles.torque[1] - tj), 1e-12 * (norm(ti) + norm(tj)) + 1e-30) << n;
        broke = r.broke != BreakMode::None;
        EXPECT_EQ(w.broken_bond_count(), broke ? 1 : 0) << n;
        if (broke) {
            EXPECT_GT(c.response.stress.tensile, 0.5 * p.bond_tensile_strength);
            EXPECT_EQ(w.broken_bonds[0].mode, r.broke);
            EXPECT_NEAR(w.broken_bonds[0].normal_force, r.normal_force_at_break, 1e-12 * std::abs(r.normal_force_at_break));
        }
    }
}

TEST(ParallelBondEngine, APairIsComputedByTheEngineAsByTheKernel2D) { expect_engine_as_kernel<2>(); }
TEST(ParallelBondEngine, APairIsComputedByTheEngineAsByTheKernel3D) { expect_engine_as_kernel<3>(); }

}  // namespace
}  // namespace rockdem::test
