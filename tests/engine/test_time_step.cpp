// P7 and A6 of VALIDATION.md: the critical time step.
//
// The true critical step of the leapfrog (4)-(9) on a linear system M q'' = -K q is dt_cr = 2 / w_max,
// Eq. (11). The tests compare the code's estimate World::critical_time_step() (the element eigenvalue bound
// of A6) with dt_cr from the closed-form results of P7 and with w_max computed inside the test: the
// engine's contact law is linearised about the (stress-free) reference state, K and M are assembled in the
// particles' translations and rotations, and the largest eigenvalue of M^-1/2 K M^-1/2 is found by Lanczos
// with full reorthogonalisation. The linearisation is exact for the engine's scheme: a bond's normal force
// is k_n (|d| - d0) and its tangential spring is the sum of the relative contact-point displacements
// v_rel^(n-1/2) dt = x^n - x^(n-1), so the engine integrates exactly this K at small amplitude.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "support/world_builder.hpp"

using namespace rockdem;
using namespace rockdem::test;

namespace {

constexpr real kR = 1e-3;       // radius [m]
constexpr real kRho = 2650.0;   // density
constexpr real kK = 2e10;       // k_n
constexpr real kStrong = 1e30;  // bond strengths: nothing breaks

template <int D>
real mass_of(real r = kR) {
    real m = 0, inertia = 0;
    disc_or_sphere_mass<D>(kRho, r, 1.0, m, inertia);
    return m;
}

template <int D>
SmallWorldParams bonded_params(real kt) {
    SmallWorldParams p;
    p.normal_stiffness = kK;
    p.shear_stiffness = kt;
    p.bond_tensile_strength = kStrong;
    p.bond_shear_strength = kStrong;
    return p;
}

// ---- tiny deterministic RNG (portable across standard libraries) -------------------------------------
struct Rng {
    std::uint64_t s = 0x9E3779B97F4A7C15ull;
    explicit Rng(std::uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 12345) {}
    real uniform() {  // [-1, 1)
        s ^= s << 13, s ^= s >> 7, s ^= s << 17;
        return real(s >> 11) / real(1ull << 52) - 1.0;
    }
};

// ---- the linearised model ----------------------------------------------------------------------------
template <int D>
constexpr int kSpinDofs = D == 2 ? 1 : 3;

template <int D>
Spin<D> spin_from(const std::vector<real>& q, int at) {
    if constexpr (D == 2)
        return q[at];
    else
        return Vec3{{q[at], q[at + 1], q[at + 2]}};
}
template <int D>
void add_spin(std::vector<real>& q, int at, const Spin<D>& s) {
    if constexpr (D == 2)
        q[at] += s;
    else
        for (int k = 0; k < 3; ++k) q[at + k] += s[k];
}

/// K and M of the engine's contact law linearised about the current (stress-free) configuration, in the
/// free degrees of freedom (Fixed and prescribed particles have none; a locked rotation has none).
template <int D>
struct LinearModel {
    struct Element {
        Index i = 0, j = -1;  // j = -1: a wall (infinite mass)
        Vec<D> n{}, arm_i{}, arm_j{};
        real kn = 0, kt = 0;
    };
    std::vector<int> translation, rotation;  // first dof per particle, -1 if none
    std::vector<real> inv_sqrt_mass;         // per dof
    std::vector<Element> elements;
    int dofs = 0;

    LinearModel() = default;

    /// Free degrees of freedom of a particle of mass m and inertia inertia.
    void add_particle(bool translates, bool rotates, real m, real inertia) {
        translation.push_back(translates ? dofs : -1);
        if (translates) {
            for (int k = 0; k < D; ++k) inv_sqrt_mass.push_back(1 / std::sqrt(m));
            dofs += D;
        }
        rotation.push_back(translates && rotates ? dofs : -1);
        if (translates && rotates) {
            for (int k = 0; k < kSpinDofs<D>; ++k) inv_sqrt_mass.push_back(1 / std::sqrt(inertia));
            dofs += kSpinDofs<D>;
        }
    }

    /// The model of a prepared World: its bonds, its compressed contacts and its plane-wall contacts.
    explicit LinearModel(const World<D>& w) {
        const auto& p = w.particles;
        for (Index a = 0; a < p.size(); ++a)
            add_particle(p.constraint[a] == Constraint::Free, !p.rotation_locked[a], p.mass[a], p.inertia[a]);
        for (std::size_t k = 0; k < w.contacts.size(); ++k) {
            const Index i = w.contacts.i[k], j = w.contacts.j[k];
            const Vec<D> d = p.position[j] - p.position[i];
            const real dist = norm(d);
            const real overlap = p.radius[i] + p.radius[j] - dist;
            if (!w.contacts.bonded(k) && overlap <= 0) continue;  // no spring
            const ContactParams& c = w.interactions.by_pair_index(w.contacts.pair[k]);
            Element e;
            e.i = i, e.j = j, e.n = d / dist, e.kn = c.normal_stiffness, e.kt = c.shear_stiffness;
            const Vec<D> point = p.position[i] + (p.radius[i] - 0.5 * overlap) * e.n;  // as the engine
            e.arm_i = point - p.position[i], e.arm_j = point - p.position[j];
            elements.push_back(e);
        }
        for (std::size_t k = 0; k < w.wall_contacts.size(); ++k) {
            const Index i = w.wall_contacts.i[k];
            const auto& pr = w.primitives[w.wall_contacts.j[k]];
            if (pr.kind != PrimitiveKind::Plane) continue;  // the tests use planes only
            const real distance = dot(p.position[i] - pr.vertex[0], pr.normal);
            const real overlap = p.radius[i] - distance;
            if (overlap < 0) continue;
            const ContactParams& c = w.interactions.by_pair_index(w.wall_contacts.pair[k]);
            Element e;
            e.i = i, e.j = -1, e.n = -1.0 * pr.normal, e.kn = c.normal_stiffness, e.kt = c.shear_stiffness;
            e.arm_i = (p.radius[i] - 0.5 * overlap) * e.n;
            elements.push_back(e);
        }
    }

    /// An infinite lattice of equal touching particles, sampled by a periodic supercell (box lengths
    /// `box`): the k-vectors that fit the supercell, including k = 0 (the uniform spin mode).
    static LinearModel periodic(const std::vector<Vec<D>>& x, const Vec<D>& box, real r, real kn, real kt) {
        LinearModel model;
        real m = 0, inertia = 0;
        disc_or_sphere_mass<D>(kRho, r, 1.0, m, inertia);
        for (std::size_t a = 0; a < x.size(); ++a) model.add_particle(true, true, m, inertia);
        for (std::size_t a = 0; a < x.size(); ++a)
            for (std::size_t b = a + 1; b < x.size(); ++b) {
                Vec<D> d = x[b] - x[a];
                for (int k = 0; k < D; ++k) d[k] -= box[k] * std::round(d[k] / box[k]);  // minimum image
                if (std::abs(norm(d) - 2 * r) > 1e-6 * r) continue;
                Element e;
                e.i = Index(a), e.j = Index(b), e.n = d / norm(d), e.kn = kn, e.kt = kt;
                e.arm_i = r * e.n, e.arm_j = -r * e.n;
                model.elements.push_back(e);
            }
        return model;
    }

    Vec<D> displacement(const std::vector<real>& u, Index a, const Vec<D>& arm) const {
        Vec<D> d{};
        if (a < 0) return d;
        if (translation[a] >= 0)
            for (int k = 0; k < D; ++k) d[k] = u[translation[a] + k];
        if (rotation[a] >= 0) d += cross(spin_from<D>(u, rotation[a]), arm);
        return d;
    }
    void add_force(std::vector<real>& out, Index a, const Vec<D>& arm, const Vec<D>& g) const {
        if (a < 0) return;
        if (translation[a] >= 0)
            for (int k = 0; k < D; ++k) out[translation[a] + k] += g[k];
        if (rotation[a] >= 0) add_spin<D>(out, rotation[a], cross(arm, g));
    }

    /// out = M^-1/2 K M^-1/2 q
    void apply(const std::vector<real>& q, std::vector<real>& out) const {
        std::vector<real> u(q.size());
        for (std::size_t k = 0; k < q.size(); ++k) u[k] = q[k] * inv_sqrt_mass[k];
        std::vector<real> f(q.size(), 0.0);
        for (const auto& e : elements) {
            const Vec<D> delta = displacement(u, e.j, e.arm_j) - displacement(u, e.i, e.arm_i);
            const real dn = dot(delta, e.n);
            const Vec<D> force = e.kn * dn * e.n + e.kt * (delta - dn * e.n);  // on i; dE/d(delta)
            add_force(f, e.i, e.arm_i, -1.0 * force);
            add_force(f, e.j, e.arm_j, force);
        }
        out.resize(q.size());
        for (std::size_t k = 0; k < q.size(); ++k) out[k] = f[k] * inv_sqrt_mass[k];
    }

    /// Largest eigenvalue w_max^2 (Lanczos, full reorthogonalisation; exact when steps >= dofs).
    real max_frequency_squared(int steps = 200) const {
        const int n = dofs;
        steps = std::min(steps, n);
        std::vector<std::vector<real>> v;
        std::vector<real> alpha, beta;
        std::vector<real> x(static_cast<std::size_t>(n), 0.0);
        Rng rng(7);
        for (auto& c : x) c = rng.uniform();
        auto normalise = [](std::vector<real>& a) {
            real s = 0;
            for (real c : a) s += c * c;
            s = std::sqrt(s);
            for (real& c : a) c /= s;
            return s;
        };
        normalise(x);
        v.push_back(x);
        std::vector<real> wv;
        for (int j = 0; j < steps; ++j) {
            apply(v[j], wv);
            real a = 0;
            for (int k = 0; k < n; ++k) a += wv[k] * v[j][k];
            alpha.push_back(a);
            for (int pass = 0; pass < 2; ++pass)
                for (auto& vi : v) {
                    real c = 0;
                    for (int k = 0; k < n; ++k) c += wv[k] * vi[k];
                    for (int k = 0; k < n; ++k) wv[k] -= c * vi[k];
                }
            real b = 0;
            for (real c : wv) b += c * c;
            b = std::sqrt(b);
            if (j + 1 == steps || b <= 1e-10 * std::abs(alpha[0] + 1e-300)) break;
            beta.push_back(b);
            for (real& c : wv) c /= b;
            v.push_back(wv);
        }
        // Largest eigenvalue of the tridiagonal matrix by bisection on the Sturm count.
        const int m = int(alpha.size());
        real lo = 0, hi = 0;
        for (int k = 0; k < m; ++k) {
            const real r = (k > 0 ? beta[k - 1] : 0) + (k + 1 < m ? beta[k] : 0);
            hi = std::max(hi, alpha[k] + r);
        }
        auto count_below = [&](real s) {
            int c = 0;
            real d = 1;
            for (int k = 0; k < m; ++k) {
                d = alpha[k] - s - (k > 0 ? beta[k - 1] * beta[k - 1] / d : 0);
                if (d == 0) d = -1e-300;
                if (d < 0) ++c;
            }
            return c;
        };
        for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
            const real mid = 0.5 * (lo + hi);
            if (count_below(mid) == m) hi = mid; else lo = mid;
        }
        return hi;
    }
    real critical_time_step() const { return 2 / std::sqrt(max_frequency_squared()); }
};

template <int D>
real true_critical_time_step(const World<D>& w) {
    return LinearModel<D>(w).critical_time_step();
}

// ---- lattices ----------------------------------------------------------------------------------------
/// Hexagonal (triangular) patch: ny rows of nx discs along x, spacing 2R, odd rows shifted by R.
World<2> hex_patch(int nx, int ny, real kt) {
    World<2> w = small_world<2>(bonded_params<2>(kt));
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            add_ball(w, v2(2 * kR * i + (j % 2 ? kR : 0.0), std::sqrt(3.0) * kR * j), kR);
    w.bond_touching_pairs(1e-6 * kR);
    return w;
}

/// FCC block of n x n x n cubic cells (cube edge 2 sqrt2 R), 4 spheres per cell.
World<3> fcc_block(int n, real kt) {
    World<3> w = small_world<3>(bonded_params<3>(kt));
    const real a = 2 * std::sqrt(2.0) * kR;
    const real basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k)
                for (auto& b : basis) add_ball(w, v3(a * (i + b[0]), a * (j + b[1]), a * (k + b[2])), kR);
    w.bond_touching_pairs(1e-6 * kR);
    return w;
}

template <int D>
void fixed_step(World<D>& w, real dt, bool allow) {
    w.settings.auto_time_step = false;
    w.settings.time_step = dt;
    w.settings.allow_unstable_time_step = allow;
}

template <int D>
void expect_estimate_safe(const World<D>& w, real exact, const std::string& what) {
    const real estimate = w.critical_time_step();
    const real computed = true_critical_time_step(w);
    SCOPED_TRACE(what);
    EXPECT_NEAR(computed / exact, 1.0, 1e-9) << "eigen-solver vs closed form";
    EXPECT_LE(estimate, exact * (1 + 1e-12)) << "A6 estimate above the true critical step";
}

}  // namespace

// P7: particle on a wall spring. Normal mode w^2 = k_n/m: dt_cr = 2 sqrt(m/k). With k_t the tangential
// mode couples the slip of the contact point to the spin: w^2 = k_t (1/m + r^2/I) (3 k_t/m disc,
// 3.5 k_t/m sphere). A6 is exact for a single contact.
template <int D>
void particle_on_wall(real kt) {
    World<D> w = small_world<D>(bonded_params<D>(kt));
    Vec<D> x{};
    x[1] = kR - 1e-9 * kR;  // touching the wall y = 0 (a hair of overlap so that the spring is active)
    add_ball(w, x, kR);
    Vec<D> origin{}, up{};
    up[1] = 1;
    w.add_plane("floor", origin, up, 0);
    w.prepare();
    ASSERT_EQ(w.wall_contacts.size(), 1u);
    real m = 0, inertia = 0;
    disc_or_sphere_mass<D>(kRho, kR, 1.0, m, inertia);
    const real wn2 = kK / m, wt2 = kt * (1 / m + kR * kR / inertia);
    const real exact = 2 / std::sqrt(std::max(wn2, wt2));
    if (kt == 0) {
        EXPECT_NEAR(exact, 2 * std::sqrt(m / kK), 1e-15 * exact);
    }
    expect_estimate_safe(w, exact, "particle on wall");
    EXPECT_NEAR(w.critical_time_step() / exact, 1.0, 1e-9);  // one contact: the bound is exact
}

TEST(TimeStep, ParticleOnWallSpring) {
    particle_on_wall<2>(0.0);
    particle_on_wall<2>(kK);
    particle_on_wall<3>(0.0);
    particle_on_wall<3>(kK);
}

// P7: free equal pair. Normal: w^2 = 2k/m, dt_cr = sqrt(2m/k). Tangential with rotation:
// w^2 = k_t (2/m + 2 r^2/I): dt_cr = 2 sqrt(m/(6 k_t)) for discs, 2 sqrt(m/(7 k_t)) for spheres.
// A disc bonded to a fixed disc: w^2 = max(k_n/m, k_t (1/m + r^2/I)).
template <int D>
void free_pair(real kt, bool fix_first) {
    World<D> w = small_world<D>(bonded_params<D>(kt));
    Vec<D> a{}, b{};
    b[0] = 2 * kR;
    add_ball(w, a, kR, {}, fix_first ? Constraint::Fixed : Constraint::Free);
    add_ball(w, b, kR);
    w.add_bond(0, 1);
    w.prepare();
    const real m = mass_of<D>();
    const real r2_over_i = D == 2 ? 2.0 / m : 2.5 / m;
    real exact;
    if (fix_first)
        exact = 2 / std::sqrt(std::max(kK / m, kt * (1 / m + r2_over_i)));
    else if (kt == 0)
        exact = std::sqrt(2 * m / kK);
    else
        exact = 2 * std::sqrt(m / ((D == 2 ? 6.0 : 7.0) * kt));  // above the normal mode for k_t = k_n
    expect_estimate_safe(w, exact, fix_first ? "bonded to a fixed particle" : "free pair");
    EXPECT_NEAR(w.critical_time_step() / exact, 1.0, 1e-9);
}

TEST(TimeStep, FreeEqualPairNormal) {
    free_pair<2>(0.0, false);
    free_pair<3>(0.0, false);
}

TEST(TimeStep, FreePairTangentialWithRotation) {
    free_pair<2>(kK, false);
    free_pair<3>(kK, false);
    free_pair<2>(kK, true);
    free_pair<3>(kK, true);
}

// A6 with a bond installed across a gap g (bond_touching_pairs with a gap tolerance, or add_bond): the
// contact point is in the middle of the gap, so the lever arms are r + g/2 and the tangential-rotational
// mode is w^2 = k_t (2/m + 2 (r + g/2)^2/I), above the w^2 = k_t (2/m + 2 r^2/I) of touching particles.
// Equal discs, g = 0.5 r: w^2 = (2 + 6.25) k_t/m, dt_cr = 0.696 sqrt(m/k) (the radius gives 0.816).
template <int D>
void pair_across_gap() {
    World<D> w = small_world<D>(bonded_params<D>(kK));
    const real gap = 0.5 * kR;
    add_ball(w, Vec<D>{}, kR);
    Vec<D> b{};
    b[0] = 2 * kR + gap;
    add_ball(w, b, kR);
    w.add_bond(0, 1);
    w.prepare();
    real m = 0, inertia = 0;
    disc_or_sphere_mass<D>(kRho, kR, 1.0, m, inertia);
    const real arm = kR + 0.5 * gap;
    const real exact = 2 / std::sqrt(std::max(2 * kK / m, kK * (2 / m + 2 * arm * arm / inertia)));
    expect_estimate_safe(w, exact, "bond across a gap");
}

TEST(TimeStep, BondAcrossAGap) {
    pair_across_gap<2>();
    pair_across_gap<3>();
}

// A6 on irregular bonded clusters (jittered lattice sites, radii 0.75-1.0 r, bonds across gaps up to
// 0.6 r, k_t = 0.6 k_n): the estimate is below the true step of the cluster (eigen-solver).
template <int D>
void irregular_cluster_estimate(std::uint64_t seed) {
    World<D> w = small_world<D>(bonded_params<D>(0.6 * kK));
    Rng rng(seed);
    const int n = D == 2 ? 7 : 4;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < (D == 2 ? 1 : n); ++k) {
                Vec<D> x{};
                x[0] = 2 * kR * (i + (D == 2 ? 0.5 * (j % 2) : 0.0));
                x[1] = 2 * kR * (D == 2 ? std::sqrt(0.75) : 1.0) * j;
                if constexpr (D == 3) x[2] = 2 * kR * k;
                for (int c = 0; c < D; ++c) x[c] += 0.15 * kR * rng.uniform();
                add_ball(w, x, kR * (0.875 + 0.125 * rng.uniform()));
            }
    EXPECT_GT(w.bond_touching_pairs(0.6 * kR), w.particles.size());
    w.prepare();
    const real computed = true_critical_time_step(w), estimate = w.critical_time_step();
    EXPECT_LE(estimate, computed) << D << "D cluster, seed " << seed;
    std::printf("irregular %dD cluster (seed %d): estimate / true = %.3f\n", D, int(seed), estimate / computed);
}

TEST(TimeStep, IrregularBondedClusters) {
    for (std::uint64_t seed : {1, 2, 3}) {
        irregular_cluster_estimate<2>(seed);
        irregular_cluster_estimate<3>(seed);
    }
}

// P7: chain of N bonded discs along x, k_t = 0. Free-free chain: w_max^2 = (2k/m)(1 + cos(pi/N)), which
// tends to 4k/m (infinite chain, dt_cr = sqrt(m/k)) from below. A6 gives exactly sqrt(m/k) from the
// interior pairs (Z = 2): safe, and tight for the infinite chain. With k_t = k_n the eigen-solver decides.
TEST(TimeStep, Chain) {
    const int n = 24;
    for (real kt : {0.0, kK}) {
        World<2> w = small_world<2>(bonded_params<2>(kt));
        for (int i = 0; i < n; ++i) add_ball(w, v2(2 * kR * i, 0), kR);
        EXPECT_EQ(w.bond_touching_pairs(1e-6 * kR), n - 1);
        w.prepare();
        const real m = mass_of<2>();
        const real computed = true_critical_time_step(w);
        const real estimate = w.critical_time_step();
        if (kt == 0) {
            const real exact = 2 / std::sqrt(2 * kK / m * (1 + std::cos(std::numbers::pi / n)));
            EXPECT_NEAR(computed / exact, 1.0, 1e-9);
            EXPECT_NEAR(estimate / std::sqrt(m / kK), 1.0, 1e-12);
        }
        EXPECT_LE(estimate, computed);
        EXPECT_LE(estimate, std::sqrt(m / kK) * (1 + 1e-12));  // never above the infinite chain either
    }
}

// Periodic supercells standing in for the infinite lattices.
namespace {
LinearModel<2> infinite_hex(int n, real kt) {  // n x n discs, n even
    std::vector<Vec2> x;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) x.push_back(v2(2 * kR * i + (j % 2 ? kR : 0.0), std::sqrt(3.0) * kR * j));
    return LinearModel<2>::periodic(x, v2(2 * kR * n, std::sqrt(3.0) * kR * n), kR, kK, kt);
}
LinearModel<3> infinite_fcc(int n, real kt) {  // n x n x n cubic cells
    std::vector<Vec3> x;
    const real a = 2 * std::sqrt(2.0) * kR;
    const real basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k)
                for (auto& b : basis) x.push_back(v3(a * (i + b[0]), a * (j + b[1]), a * (k + b[2])));
    return LinearModel<3>::periodic(x, v3(a * n, a * n, a * n), kR, kK, kt);
}
}  // namespace

// P7/A6: hexagonal lattice. Infinite lattice: dt_cr = sqrt(m/(6k)) = 0.408 sqrt(m/k) for k_t = k_n (the
// uniform spin mode, w^2 = 24k/m) and sqrt(2m/(3k)) = 0.816 sqrt(m/k) for k_t = 0 (checked here on a
// periodic 6x6 supercell, which holds the Gamma, M and K points). A free finite patch has a slightly
// larger step (10x10: 0.413, 6x6: 0.421 for k_t = k_n [VALIDATION, power iteration]). A6 gives
// 2/6 = 0.333 and 2/sqrt(12) = 0.577 sqrt(m/k): below all of them.
TEST(TimeStep, HexLattice) {
    const real m = mass_of<2>();
    const real unit = std::sqrt(m / kK);
    EXPECT_NEAR(infinite_hex(6, kK).critical_time_step() / std::sqrt(m / (6 * kK)), 1.0, 1e-9);
    EXPECT_NEAR(infinite_hex(6, 0.0).critical_time_step() / std::sqrt(2 * m / (3 * kK)), 1.0, 1e-9);
    {
        World<2> w = hex_patch(10, 10, kK);
        w.prepare();
        const real computed = true_critical_time_step(w);
        EXPECT_NEAR(computed / unit, 0.413, 0.0005);
        EXPECT_GE(computed, std::sqrt(m / (6 * kK)));
        EXPECT_NEAR(w.critical_time_step() / unit, 1.0 / 3.0, 1e-9);
        EXPECT_LE(w.critical_time_step(), std::sqrt(m / (6 * kK)));
    }
    {
        World<2> w = hex_patch(6, 6, kK);
        w.prepare();
        EXPECT_NEAR(true_critical_time_step(w) / unit, 0.421, 0.0005);
        EXPECT_LE(w.critical_time_step(), true_critical_time_step(w));
    }
    {
        World<2> w = hex_patch(10, 10, 0.0);
        w.prepare();
        const real computed = true_critical_time_step(w);
        EXPECT_GE(computed, std::sqrt(2 * m / (3 * kK)) * (1 - 1e-9));
        EXPECT_LT(computed, 0.85 * unit);
        EXPECT_NEAR(w.critical_time_step() / unit, 2 / std::sqrt(12.0), 1e-9);
        EXPECT_LE(w.critical_time_step(), std::sqrt(2 * m / (3 * kK)));
    }
}

// A6 on the FCC lattice (3D, Z = 12 inside). Estimate: 2/sqrt(84) = 0.218 sqrt(m/k) for k_t = k_n
// (w_t^2 = k(24/m + 24 * 2.5/m)) and 2/sqrt(24) = 0.408 for k_t = 0 (w_n^2 = 24 k/m). True steps: the
// free 3x3x3-cell block (eigen-solver) and the infinite lattice, sampled by a periodic 4x4x4-cell supercell
// (Gamma, X, L, W, K). For k_t = k_n the uniform spin mode alone has w^2 = 40 k_t/m (the 12 neighbours
// give sum |theta x n|^2 = 8 theta^2), so the infinite lattice's step is at most 2/sqrt(40) = 0.316, and
// on the supercell it is exactly that; for k_t = 0 the supercell gives w_max^2 = 8 k/m (0.707).
TEST(TimeStep, FccLattice) {
    const real m = mass_of<3>();
    const real unit = std::sqrt(m / kK);
    for (real kt : {kK, 0.0}) {
        World<3> w = fcc_block(3, kt);
        w.prepare();
        const real block = true_critical_time_step(w);
        const real infinite = infinite_fcc(4, kt).critical_time_step();
        const real estimate = w.critical_time_step();
        EXPECT_LE(estimate, block);
        EXPECT_LE(estimate, infinite);
        EXPECT_LE(infinite, block * (1 + 1e-9));  // a free block is the lattice with bonds removed
        if (kt > 0) {
            EXPECT_NEAR(estimate / unit, 2 / std::sqrt(84.0), 1e-9);
            EXPECT_LE(infinite, 2 / std::sqrt(40.0) * unit * (1 + 1e-9));
            EXPECT_NEAR(infinite / unit, 2 / std::sqrt(40.0), 1e-6);  // the spin mode is the highest here
        } else {
            EXPECT_NEAR(estimate / unit, 2 / std::sqrt(24.0), 1e-9);
            EXPECT_NEAR(infinite / unit, std::sqrt(0.5), 1e-6);  // w_max^2 = 8 k/m on the supercell
        }
        std::printf("FCC k_t/k_n = %g: estimate %.4f, true: block %.4f, infinite %.4f sqrt(m/k)\n", kt / kK,
                    estimate / unit, block / unit, infinite / unit);
    }
}

// P7: a free 6x6 bonded hex patch (k_t = k_n), no damping, random small velocities and spins. At 0.95 x
// its true dt_cr (0.421 sqrt(m/k), computed here) the run stays bounded over 1e5 steps (E_h constant to
// 1e-5: the amplitude A/r ~ 1e-6 makes the geometric nonlinearity small); at 1.05 x the energy grows more
// than 1e3 times within 1e5 steps (or the positions become non-finite: RunError).
namespace {
World<2> agitated_patch(real dt_factor, real& dt_true) {
    World<2> w = hex_patch(6, 6, kK);
    w.prepare();
    dt_true = true_critical_time_step(w);
    Rng rng(42);
    const real m = mass_of<2>();
    const real v = 1e-6 * kR * std::sqrt(kK / m);  // amplitude ~ 1e-6 r
    for (Index p = 0; p < w.particles.size(); ++p) {
        w.particles.velocity[p] = v2(v * rng.uniform(), v * rng.uniform());
        w.particles.angular_velocity[p] = v / kR * rng.uniform();
    }
    fixed_step(w, dt_factor * dt_true, true);
    w.prepare();
    return w;
}
real positive_energy(const World<2>& w) {
    real e = w.elastic_energy();
    for (Index p = 0; p < w.particles.size(); ++p)
        e += 0.5 * w.particles.mass[p] * norm2(w.particles.velocity[p]) +
             0.5 * w.particles.inertia[p] * w.particles.angular_velocity[p] * w.particles.angular_velocity[p];
    return e;
}
}  // namespace

TEST(TimeStep, BondedHexPatchStableBelowAndUnstableAboveTrueStep) {
    const real unit = std::sqrt(mass_of<2>() / kK);
    {
        real dt_true = 0;
        World<2> w = agitated_patch(0.95, dt_true);
        EXPECT_NEAR(dt_true / unit, 0.421, 0.0005);
        w.step();
        const real e0 = w.kinetic_energy() + w.elastic_energy();
        const real p0 = positive_energy(w);
        real worst = 0, largest = 0;
        for (int s = 1; s < 100000; ++s) {
            w.step();
            worst = std::max(worst, std::abs(w.kinetic_energy() + w.elastic_energy() - e0));
            largest = std::max(largest, positive_energy(w));
        }
        EXPECT_LT(worst, 1e-5 * e0) << "E_h not constant at 0.95 dt_cr";
        EXPECT_LT(largest, 1e2 * p0) << "not bounded at 0.95 dt_cr";
        std::printf("0.95 dt_cr: max |E_h - E_h0| / E_h0 = %.3g, max energy / initial = %.3g over 1e5 steps\n",
                    worst / e0, largest / p0);
    }
    {
        real dt_true = 0;
        World<2> w = agitated_patch(1.05, dt_true);
        w.step();
        const real e0 = positive_energy(w);
        long blew_up_at = -1;
        try {
            for (long s = 1; s < 100000; ++s) {
                w.step();
                if (!(positive_energy(w) < 1e3 * e0)) {
                    blew_up_at = s;
                    break;
                }
            }
        } catch (const RunError&) {
            blew_up_at = w.step_count();
        }
        EXPECT_GT(blew_up_at, 0) << "no blow-up at 1.05 dt_cr";
        std::printf("1.05 dt_cr: energy x1e3 after %ld steps\n", blew_up_at);
    }
}

// prepare(): a fixed step above the estimate is refused with an InputError naming simulation.time_step
// (and the refused step is not used by a later step()), accepted with allow_unstable_time_step (and a
// notice is recorded); "auto" uses time_step_safety x estimate.
TEST(TimeStep, PrepareChecksTheFixedStepAndAutoUsesSafetyTimesEstimate) {
    World<2> w = hex_patch(4, 4, kK);
    w.prepare();
    const real estimate = w.critical_time_step();
    EXPECT_NEAR(w.time_step(), 0.8 * estimate, 1e-15 * estimate);  // default: auto, safety 0.8

    w.settings.time_step_safety = 0.5;
    w.prepare();
    EXPECT_NEAR(w.time_step(), 0.5 * estimate, 1e-15 * estimate);

    fixed_step(w, 1.01 * estimate, false);
    try {
        w.prepare();
        ADD_FAILURE() << "prepare() accepted dt above the estimate";
    } catch (const InputError& e) {
        EXPECT_EQ(e.key(), "simulation.time_step");
        EXPECT_NE(std::string(e.what()).find("simulation.time_step"), std::string::npos);
    }
    EXPECT_THROW(w.step(), InputError);  // the refused step is not run either
    EXPECT_EQ(w.step_count(), 0);

    fixed_step(w, 0.99 * estimate, false);
    EXPECT_NO_THROW(w.prepare());
    EXPECT_EQ(w.time_step(), 0.99 * estimate);
    EXPECT_TRUE(w.notices.empty());

    fixed_step(w, 1.01 * estimate, true);
    EXPECT_NO_THROW(w.prepare());
    EXPECT_EQ(w.time_step(), 1.01 * estimate);
    ASSERT_EQ(w.notices.size(), 1u);
    EXPECT_NE(w.notices[0].find("allow_unstable_time_step"), std::string::npos);
    EXPECT_NE(w.notices[0].find("simulation.time_step"), std::string::npos);
    w.step();
    EXPECT_EQ(w.time_step(), 1.01 * estimate);
}
