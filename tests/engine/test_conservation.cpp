// P12 and P13 of VALIDATION.md: momentum and energy of isolated bonded assemblies (no damping, walls or
// gravity).
//
// P12: linear momentum sum(m v^(n+1/2)) is conserved to round-off. Angular momentum
//   L = sum(m x^n x v^(n+1/2) + I w^(n+1/2))
// is exactly conserved as well, because x^(n+1) - x^n is parallel to v^(n+1/2) and both particles' torques
// use the same contact point c, T_i = (c - x_i) x F, so that x_i x F + T_i - x_j x F - T_j = 0 per contact.
// After World::step() the store holds x^(n+1) and v^(n+1/2); x^(n+1) x v^(n+1/2) = x^n x v^(n+1/2).
//
// P13: E_h = sum(1/2 m v^(n-1/2).v^(n+1/2) + 1/2 I w^(n-1/2).w^(n+1/2)) + U(x^n) (kinetic_energy() +
// elastic_energy()) is exactly invariant for a linear system. The engine's contact law is linear only at
// small amplitude, and its geometric nonlinearity shows in E_h (measured on these lattices at dt = 0.8 x
// estimate, 1e5 steps): A/r = 1e-6: 3e-7 (2D) and 5e-7 (3D); 1e-5: 3e-6 and 5e-6; 1e-4: 3.4e-4 and
// 8.5e-5, there as a steady upward drift that shrinks roughly as dt^2 at a fixed duration (the incremental
// tangential spring, advanced with v^(n-1/2) in the contact plane of x^n, is not time-reversible at
// nonlinear order; with k_t = 0 E_h only fluctuates). So P13's 1e-6 holds in the linear range: the lattice
// vibrates at A/r = 3e-7 (P13 asks A/r <= 1e-4), where E_h is constant to ~1.4e-7 and the round-off of the
// positions (ulp of x over A) is still small.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "support/world_builder.hpp"

using namespace rockdem;
using namespace rockdem::test;

namespace {

constexpr real kR = 1e-3;
constexpr real kK = 2e10;
constexpr real kStrong = 1e30;

struct Rng {
    std::uint64_t s;
    explicit Rng(std::uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 12345) {}
    real uniform() {  // [-1, 1)
        s ^= s << 13, s ^= s >> 7, s ^= s << 17;
        return real(s >> 11) / real(1ull << 52) - 1.0;
    }
};

SmallWorldParams bonded(real kt) {
    SmallWorldParams p;
    p.normal_stiffness = kK;
    p.shear_stiffness = kt;
    p.bond_tensile_strength = kStrong;
    p.bond_shear_strength = kStrong;
    return p;
}

template <int D>
Spin<D> random_spin(Rng& rng, real scale) {
    if constexpr (D == 2)
        return scale * rng.uniform();
    else
        return Vec3{{scale * rng.uniform(), scale * rng.uniform(), scale * rng.uniform()}};
}

/// An irregular bonded cluster around the origin: lattice sites (hexagonal in 2D, simple cubic in 3D)
/// jittered by up to 0.15 R, radii 0.75-1.0 R, every pair within a gap of 0.6 R bonded (stress-free, so the
/// bonds have gaps and the contact points are off the particle surfaces).
template <int D>
World<D> irregular_cluster(Rng& rng) {
    World<D> w = small_world<D>(bonded(0.6 * kK));
    const int n = D == 2 ? 6 : 3;
    const real a = 2 * kR;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < (D == 2 ? 1 : n); ++k) {
                Vec<D> x{};
                if constexpr (D == 2)
                    x = v2(a * (i + 0.5 * (j % 2)), a * std::sqrt(0.75) * j);
                else
                    x = v3(a * i, a * j, a * k);
                for (int c = 0; c < D; ++c) x[c] += 0.15 * kR * rng.uniform() - 0.5 * a * (n - 1);
                add_ball(w, x, kR * (0.875 + 0.125 * rng.uniform()));
            }
    w.bond_touching_pairs(0.6 * kR);
    return w;
}

template <int D>
struct Momenta {
    Vec<D> p{};
    Spin<D> l{};
    real p_scale = 0, l_scale = 0;
};

template <int D>
Momenta<D> momenta(const World<D>& w) {
    Momenta<D> m;
    const auto& q = w.particles;
    for (Index a = 0; a < q.size(); ++a) {
        m.p += q.mass[a] * q.velocity[a];
        m.l += q.mass[a] * cross(q.position[a], q.velocity[a]) + q.inertia[a] * q.angular_velocity[a];
        m.p_scale += q.mass[a] * norm(q.velocity[a]);
        m.l_scale += q.mass[a] * norm(q.position[a]) * norm(q.velocity[a]) + q.inertia[a] * norm(q.angular_velocity[a]);
    }
    return m;
}

template <int D>
void isolated_cluster_conserves_momenta(long steps) {
    Rng rng(D);
    World<D> w = irregular_cluster<D>(rng);
    ASSERT_GT(w.intact_bond_count(), w.particles.size());
    real m = 0, inertia = 0;
    disc_or_sphere_mass<D>(2650.0, kR, 1.0, m, inertia);
    const real v = 1e-3 * kR * std::sqrt(kK / m);  // vibration amplitude ~ 1e-3 R, plus drift and spin
    for (Index a = 0; a < w.particles.size(); ++a) {
        for (int c = 0; c < D; ++c) w.particles.velocity[a][c] = v * rng.uniform();
        w.particles.angular_velocity[a] = random_spin<D>(rng, v / kR);
    }
    w.prepare();
    w.step();
    const Momenta<D> m0 = momenta(w);
    real dp = 0, dl = 0;
    for (long s = 1; s < steps; ++s) {
        w.step();
        if (s % 100 != 0 && s != steps - 1) continue;
        const Momenta<D> m1 = momenta(w);
        dp = std::max(dp, norm(m1.p - m0.p) / m0.p_scale);
        dl = std::max(dl, norm(m1.l - m0.l) / m0.l_scale);
    }
    EXPECT_EQ(w.broken_bond_count(), 0);
    EXPECT_LE(dp, 1e-13);
    EXPECT_LE(dl, 1e-13);
    std::printf("P12 %dD: %ld steps, %ld bonds: |dP|/sum m|v| = %.2e, |dL|/sum(m|x||v| + I|w|) = %.2e\n", D, steps,
                w.intact_bond_count(), dp, dl);
}

}  // namespace

// P12: isolated irregular bonded cluster, random velocities and spins: P and L conserved to <= 1e-13
// relative (here relative to sum m|v| and sum(m|x||v| + I|w|), the cluster centred on the origin).
TEST(Conservation, IsolatedClusterMomentum2D) { isolated_cluster_conserves_momenta<2>(100000); }
TEST(Conservation, IsolatedClusterMomentum3D) { isolated_cluster_conserves_momenta<3>(30000); }

namespace {

/// A free bonded lattice (hexagonal patch in 2D, FCC block in 3D) centred on the origin, with random
/// velocities and spins of amplitude A/r = amplitude, its net momentum and angular momentum removed.
template <int D>
World<D> vibrating_lattice(real amplitude) {
    World<D> w = small_world<D>(bonded(kK));
    std::vector<Vec<D>> x;
    if constexpr (D == 2) {
        for (int j = 0; j < 5; ++j)
            for (int i = 0; i < 5; ++i) x.push_back(v2(2 * kR * i + (j % 2 ? kR : 0.0), std::sqrt(3.0) * kR * j));
    } else {
        const real a = 2 * std::sqrt(2.0) * kR;
        const real basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j)
                for (int k = 0; k < 2; ++k)
                    for (auto& b : basis) x.push_back(v3(a * (i + b[0]), a * (j + b[1]), a * (k + b[2])));
    }
    Vec<D> c{};
    for (auto& p : x) c += p / real(x.size());
    for (auto& p : x) add_ball(w, p - c, kR);
    w.bond_touching_pairs(1e-6 * kR);
    Rng rng(11 + D);
    const real m = w.particles.mass[0];
    const real v = amplitude * kR * std::sqrt(kK / m);
    auto& q = w.particles;
    Vec<D> p{};
    for (Index a = 0; a < q.size(); ++a) {
        for (int k = 0; k < D; ++k) q.velocity[a][k] = v * rng.uniform();
        q.angular_velocity[a] = random_spin<D>(rng, v / kR);
        p += q.velocity[a] / real(q.size());
    }
    for (Index a = 0; a < q.size(); ++a) q.velocity[a] -= p;
    // remove the rigid rotation: L = J omega (2D: J scalar; 3D: solve with the inertia tensor)
    Spin<D> l{};
    for (Index a = 0; a < q.size(); ++a) l += m * cross(q.position[a], q.velocity[a]) + q.inertia[a] * q.angular_velocity[a];
    if constexpr (D == 2) {
        real j = 0;
        for (Index a = 0; a < q.size(); ++a) j += m * norm2(q.position[a]) + q.inertia[a];
        for (Index a = 0; a < q.size(); ++a) q.velocity[a] -= cross(l / j, q.position[a]), q.angular_velocity[a] -= l / j;
    } else {
        real t[3][3] = {};
        for (Index a = 0; a < q.size(); ++a)
            for (int r = 0; r < 3; ++r)
                for (int s = 0; s < 3; ++s)
                    t[r][s] += m * ((r == s ? norm2(q.position[a]) : 0) - q.position[a][r] * q.position[a][s]) +
                               (r == s ? q.inertia[a] : 0);
        // solve t omega = l (Cramer)
        auto det = [](real c3[3][3]) {
            return c3[0][0] * (c3[1][1] * c3[2][2] - c3[1][2] * c3[2][1]) - c3[0][1] * (c3[1][0] * c3[2][2] - c3[1][2] * c3[2][0]) +
                   c3[0][2] * (c3[1][0] * c3[2][1] - c3[1][1] * c3[2][0]);
        };
        Vec3 omega{};
        for (int k = 0; k < 3; ++k) {
            real c3[3][3];
            for (int r = 0; r < 3; ++r)
                for (int s = 0; s < 3; ++s) c3[r][s] = s == k ? l[r] : t[r][s];
            omega[k] = det(c3) / det(t);
        }
        for (Index a = 0; a < q.size(); ++a) q.velocity[a] -= cross(omega, q.position[a]), q.angular_velocity[a] -= omega;
    }
    return w;
}

template <int D>
void lattice_energy_is_constant(long steps) {
    World<D> w = vibrating_lattice<D>(3e-7);
    w.prepare();  // auto: dt = 0.8 x estimate
    const real dt_over_estimate = w.time_step() / w.critical_time_step();
    std::vector<Vec<D>> v_before;
    std::vector<Spin<D>> w_before;
    w.step();
    const real e0 = w.kinetic_energy() + w.elastic_energy();
    const long window = steps / 20;
    real worst = 0, first_mean = 0, last_mean = 0, worst_avg = 0;
    for (long s = 1; s < steps; ++s) {
        const bool check_avg = s % 97 == 0;
        if (check_avg) v_before = w.particles.velocity, w_before = w.particles.angular_velocity;
        w.step();
        const real e = w.kinetic_energy() + w.elastic_energy();
        worst = std::max(worst, std::abs(e - e0));
        if (s <= window) first_mean += (e - e0) / window;
        if (s > steps - 1 - window) last_mean += (e - e0) / window;
        if (check_avg) {
            // E_avg with v_n = (v^(n-1/2) + v^(n+1/2))/2: it exceeds E_h by sum 1/2 m |a dt|^2/4 >= 0,
            // at most (w_max dt)^2/4 of the energy, and w_max <= 2/estimate (A6)
            real e_avg = w.elastic_energy();
            for (Index a = 0; a < w.particles.size(); ++a) {
                const Vec<D> vn = 0.5 * (v_before[a] + w.particles.velocity[a]);
                const Spin<D> wn = 0.5 * (w_before[a] + w.particles.angular_velocity[a]);
                e_avg += 0.5 * w.particles.mass[a] * norm2(vn) + 0.5 * w.particles.inertia[a] * dot(wn, wn);
            }
            worst_avg = std::max(worst_avg, (e_avg - e0) / e0);
            EXPECT_GE(e_avg - e, -1e-12 * e0);
        }
    }
    EXPECT_LT(worst, 1e-6 * e0) << "E_h not constant";
    EXPECT_LT(std::abs(last_mean - first_mean), 1e-6 * e0) << "E_h drifts";
    EXPECT_LE(worst_avg, dt_over_estimate * dt_over_estimate + 1e-6);
    std::printf("P13 %dD: %ld steps at %.2f x estimate: max |E_h - E_h0|/E_h0 = %.2e, window-mean drift %.2e, "
                "E_avg swing %.2e\n",
                D, steps, dt_over_estimate, worst / e0, (last_mean - first_mean) / e0, worst_avg);
}

}  // namespace

// P13: bonded lattice vibrating at A/r ~ 3e-7, alpha = 0: E_h constant to 1e-6 relative over 1e5 steps,
// and the means of the first and last 5% of the run agree to 1e-6 (no drift).
TEST(Conservation, VibratingLatticeEnergy2D) { lattice_energy_is_constant<2>(100000); }
TEST(Conservation, VibratingLatticeEnergy3D) { lattice_energy_is_constant<3>(100000); }
