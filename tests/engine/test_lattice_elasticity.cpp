// A1 and A3 of VALIDATION.md: the elastic constants of regular bonded lattices of equal particles.
//
// A1, 2D hexagonal lattice (spacing 2R, per unit thickness):
//   E = 2 sqrt3 k_n (k_n + k_t) / (3 k_n + k_t),  nu = (k_n - k_t) / (3 k_n + k_t),
//   C11 = (sqrt3/4)(3 k_n + k_t), C12 = lambda = (sqrt3/4)(k_n - k_t), C66 = mu = (sqrt3/4)(k_n + k_t).
// A3, 3D FCC lattice (12 neighbours, R = radius):
//   C11 = (k_n + k_t)/(sqrt2 R), C12 = (k_n - k_t)/(2 sqrt2 R), C44 = (k_n + k_t)/(2 sqrt2 R).
//
// Stress of a particle p (Love / branch-vector formula): sigma_p = (1/V_p) sum_c F_c (x) a_c over its
// contacts, with F_c the force on p and a_c = c - x_p its lever arm to the contact point; V_p is the
// volume per particle of the lattice (2 sqrt3 R^2 per unit thickness in 2D, 4 sqrt2 R^3 in FCC). For a
// particle with a full shell of neighbours this is the lattice's stress, and under an affine deformation
// every interior particle sees exactly the same bond forces.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "support/world_builder.hpp"

using namespace rockdem;
using namespace rockdem::test;

namespace {

constexpr real kR = 1e-3;
constexpr real kK = 2e10;
constexpr real kStrong = 1e30;
const real kSqrt3 = std::sqrt(3.0), kSqrt2 = std::sqrt(2.0);

/// Single-threaded while in scope: far faster for these small worlds (the result does not depend on it).
struct SerialThreads {
#ifdef _OPENMP
    int saved = omp_get_max_threads();
    SerialThreads() { omp_set_num_threads(1); }
    ~SerialThreads() { omp_set_num_threads(saved); }
#endif
};

SmallWorldParams lattice_params(real kt, real damping = 0) {
    SmallWorldParams p;
    p.normal_stiffness = kK;
    p.shear_stiffness = kt;
    p.bond_tensile_strength = kStrong;
    p.bond_shear_strength = kStrong;
    p.damping = damping;
    return p;
}

template <int D>
using Tensor = std::array<std::array<real, D>, D>;

/// Hexagonal lattice positions: ny rows of nx along x, odd rows shifted by R.
std::vector<Vec2> hex_positions(int nx, int ny) {
    std::vector<Vec2> x;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) x.push_back(v2(2 * kR * i + (j % 2 ? kR : 0.0), kSqrt3 * kR * j));
    return x;
}

/// FCC positions: n x n x n cubic cells of edge 2 sqrt2 R.
std::vector<Vec3> fcc_positions(int n) {
    std::vector<Vec3> x;
    const real a = 2 * kSqrt2 * kR;
    const real basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k)
                for (auto& b : basis) x.push_back(v3(a * (i + b[0]), a * (j + b[1]), a * (k + b[2])));
    return x;
}

/// Mean Love stress of the selected particles, from the forces of the last step, which were computed at
/// the positions `x` (the positions before that step).
template <int D>
Tensor<D> mean_particle_stress(const World<D>& w, const std::vector<Vec<D>>& x, const std::vector<char>& selected,
                               real volume_per_particle) {
    Tensor<D> s{};
    long count = 0;
    for (char c : selected) count += c;
    for (std::size_t k = 0; k < w.contacts.size(); ++k) {
        const Index i = w.contacts.i[k], j = w.contacts.j[k];
        const Vec<D> d = x[j] - x[i];
        const real dist = norm(d);
        const real overlap = w.particles.radius[i] + w.particles.radius[j] - dist;
        const Vec<D> point = x[i] + (w.particles.radius[i] - 0.5 * overlap) * (d / dist);  // as the engine
        const Vec<D> f = w.contacts.load[k].force;  // on i
        for (int r = 0; r < D; ++r)
            for (int q = 0; q < D; ++q) {
                if (selected[i]) s[r][q] += f[r] * (point - x[i])[q];
                if (selected[j]) s[r][q] -= f[r] * (point - x[j])[q];
            }
    }
    for (auto& row : s)
        for (real& v : row) v /= volume_per_particle * real(count);
    return s;
}

/// Particles whose bonds form a full shell (interior of the lattice).
template <int D>
std::vector<char> full_shell(const World<D>& w, int z) {
    const std::vector<int> bonds = w.intact_bonds_per_particle();
    std::vector<char> sel(bonds.size());
    for (std::size_t p = 0; p < bonds.size(); ++p) sel[p] = bonds[p] == z;
    return sel;
}

/// A block of particles all moving with the affine velocity v = G (X - centre), rotations held at zero
/// (the rigid rotation of a symmetric G). Runs `steps` steps and returns the mean interior stress of the
/// last one together with the strain epsilon = (G + G^T)/2 * t at which it was computed.
template <int D>
Tensor<D> affine_stress(const std::vector<Vec<D>>& x0, real kt, const Tensor<D>& g, int z, real volume,
                        Tensor<D>& strain, int steps = 50) {
    World<D> w = small_world<D>(lattice_params(kt));
    Vec<D> centre{};
    for (auto& x : x0) centre += x / real(x0.size());
    for (auto& x : x0) {
        Vec<D> v{};
        for (int r = 0; r < D; ++r)
            for (int q = 0; q < D; ++q) v[r] += g[r][q] * (x - centre)[q];
        add_ball(w, x, kR, v, Constraint::PrescribedVelocity);
    }
    w.bond_touching_pairs(1e-6 * kR);
    w.settings.auto_time_step = false;  // every particle is kinematic: no critical step to estimate
    w.settings.time_step = 1e-7;
    w.prepare();
    std::vector<Vec<D>> before;
    for (int s = 0; s < steps; ++s) {
        before = w.particles.position;
        w.step();
    }
    const real t = (steps - 1) * w.time_step();  // the last forces were computed at x^(steps-1)
    for (int r = 0; r < D; ++r)
        for (int q = 0; q < D; ++q) strain[r][q] = 0.5 * (g[r][q] + g[q][r]) * t;
    return mean_particle_stress(w, before, full_shell(w, z), volume);
}

}  // namespace

// A1, the test trick for k_t = k_n (nu = 0): the affine uniaxial strain is the exact equilibrium, free
// sides included. Every particle gets v_y = edot (y - y_c) as v^(-1/2); the bottom and top rows are
// prescribed at that velocity. The platen force is then E eps W_eff at every step, with E = sqrt3 k and
// W_eff = (2 nx - 1) R: each of the 2 nx - 1 bonds that cross a horizontal section carries sigma times R,
// the spacing of the crossings. Tol 1e-3 at strain <= 1e-4 (geometric nonlinearity ~ strain). The free
// particles must stay on the affine path.
TEST(LatticeElasticity, HexPlatenForceIsEStrainWidthForEqualStiffnesses) {
    const int nx = 12, ny = 12, steps = 100;
    const real max_strain = 1e-4;
    World<2> w = small_world<2>(lattice_params(kK));
    const auto x0 = hex_positions(nx, ny);
    const real h0 = kSqrt3 * kR * (ny - 1), yc = 0.5 * h0;
    for (std::size_t p = 0; p < x0.size(); ++p) {
        const bool end_row = p < std::size_t(nx) || p >= std::size_t(nx * (ny - 1));
        add_ball(w, x0[p], kR, {}, end_row ? Constraint::PrescribedVelocity : Constraint::Free);
    }
    w.bond_touching_pairs(1e-6 * kR);
    w.prepare();
    const real edot = max_strain / (steps * w.time_step());
    for (Index p = 0; p < w.particles.size(); ++p) {
        w.particles.velocity[p] = v2(0, edot * (x0[p][1] - yc));
        w.particles.prescribed_velocity[p] = w.particles.velocity[p];
    }
    const real e_modulus = kSqrt3 * kK, w_eff = (2 * nx - 1) * kR;
    real worst = 0;
    for (int s = 0; s < steps; ++s) {
        const real strain = (w.particles.position[nx * ny - 1][1] - w.particles.position[0][1]) / h0 - 1;
        w.step();
        if (s == 0) continue;
        real top = 0, bottom = 0;  // force of the bonds on the top and bottom rows
        for (int i = 0; i < nx; ++i) bottom += w.particles.force[i][1], top += w.particles.force[nx * (ny - 1) + i][1];
        const real expected = e_modulus * strain * w_eff;
        worst = std::max({worst, std::abs(-top / expected - 1), std::abs(bottom / expected - 1)});
    }
    EXPECT_LT(worst, 1e-3);
    // the free particles followed the affine path: no force on them, free sides included
    real off_path = 0;
    const real t = steps * w.time_step();
    for (Index p = nx; p < nx * (ny - 1); ++p) {
        const Vec2 affine = x0[p] + v2(0, edot * (x0[p][1] - yc) * t);
        off_path = std::max(off_path, norm(w.particles.position[p] - affine));
    }
    EXPECT_LT(off_path, 1e-3 * max_strain * 0.5 * h0);
    std::printf("A1 k_t = k_n platen: max |F/(E eps W) - 1| = %.3g, max off-path / max displacement = %.3g\n", worst,
                off_path / (max_strain * 0.5 * h0));
}

// A1 for k_t != k_n: a 30x30 free-sided hex patch between two frictionless plane walls, compressed by
// 1e-4 and relaxed with local damping (alpha = 0.7) to static equilibrium. In the central region (the
// middle 60% in both directions, away from the side surface layers) the strain comes from a least-squares
// affine fit of the particle displacements and the stress from the Love formula; E and nu follow from the
// plane relations eps_xx = (s_xx - nu s_yy)/E, eps_yy = (s_yy - nu s_xx)/E (exact for any residual s_xx),
// and also from the uniaxial reading E = s_yy/eps_yy, nu = -eps_xx/eps_yy and the platen force over W_eff.
// Tol: 2% on E, 0.01 absolute on nu.
namespace {
void relaxed_patch(real kt) {
    SerialThreads serial;
    const int nx = 30, ny = 30;
    World<2> w = small_world<2>(lattice_params(kt, 0.7));
    const auto x0 = hex_positions(nx, ny);
    for (auto& x : x0) add_ball(w, x, kR);
    w.bond_touching_pairs(1e-6 * kR);
    const real h0 = kSqrt3 * kR * (ny - 1), width = 2 * kR * nx;
    const real squeeze = 1e-4 * (h0 + 2 * kR);  // wall displacement
    w.add_plane("bottom", v2(0, -kR), v2(0, 1), 0);
    w.add_plane("top", v2(0, h0 + kR - squeeze), v2(0, -1), 0);  // starts pressed into the top row
    w.prepare();
    std::vector<Vec2> before;
    for (int s = 0; s < 2000; ++s) {
        before = w.particles.position;
        w.step();
    }
    // static: no kinetic energy left, no resultant force on any particle
    real max_force = 0, max_bond = 0;
    for (Index p = 0; p < w.particles.size(); ++p) max_force = std::max(max_force, norm(w.particles.force[p]));
    for (std::size_t k = 0; k < w.contacts.size(); ++k) max_bond = std::max(max_bond, norm(w.contacts.load[k].force));
    EXPECT_LT(max_force, 1e-6 * max_bond);
    EXPECT_LT(w.kinetic_energy(), 1e-10 * w.elastic_energy());

    const real xc = kR * (nx - 0.5), yc = 0.5 * h0;
    std::vector<char> sel(x0.size());
    // least-squares fit u = a + G (X - Xc) over the central region
    real m[3][3] = {}, bx[3] = {}, by[3] = {};
    for (std::size_t p = 0; p < x0.size(); ++p) {
        const real X = x0[p][0] - xc, Y = x0[p][1] - yc;
        sel[p] = std::abs(X) <= 0.3 * width && std::abs(Y) <= 0.3 * h0;
        if (!sel[p]) continue;
        const real basis[3] = {1, X, Y};
        const Vec2 u = before[p] - x0[p];
        for (int r = 0; r < 3; ++r) {
            for (int q = 0; q < 3; ++q) m[r][q] += basis[r] * basis[q];
            bx[r] += basis[r] * u[0], by[r] += basis[r] * u[1];
        }
    }
    auto solve3 = [](real a[3][3], real b[3]) {  // Cramer
        auto det = [](real c[3][3]) {
            return c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) - c[0][1] * (c[1][0] * c[2][2] - c[1][2] * c[2][0]) +
                   c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0]);
        };
        std::array<real, 3> out{};
        const real d = det(a);
        for (int k = 0; k < 3; ++k) {
            real c[3][3];
            for (int r = 0; r < 3; ++r)
                for (int q = 0; q < 3; ++q) c[r][q] = q == k ? b[r] : a[r][q];
            out[k] = det(c) / d;
        }
        return out;
    };
    const auto gx = solve3(m, bx), gy = solve3(m, by);
    const real exx = gx[1], eyy = gy[2];
    const Tensor<2> s = mean_particle_stress(w, before, sel, 2 * kSqrt3 * kR * kR);
    const real sxx = s[0][0], syy = s[1][1];
    // exx E + nu syy = sxx, eyy E + nu sxx = syy
    const real det = exx * sxx - syy * eyy;
    const real e_fit = (sxx * sxx - syy * syy) / det, nu_fit = (exx * syy - eyy * sxx) / det;

    const real e_exact = 2 * kSqrt3 * kK * (kK + kt) / (3 * kK + kt), nu_exact = (kK - kt) / (3 * kK + kt);
    const real platen = -w.walls[1].force[1] / ((2 * nx - 1) * kR);  // sigma_yy (< 0), W_eff as above
    EXPECT_NEAR(e_fit / e_exact, 1.0, 0.02);
    EXPECT_NEAR(nu_fit, nu_exact, 0.01);
    EXPECT_NEAR(syy / eyy / e_exact, 1.0, 0.02);
    EXPECT_NEAR(-exx / eyy, nu_exact, 0.01);
    EXPECT_NEAR(platen / eyy / e_exact, 1.0, 0.02);
    EXPECT_NEAR(eyy, -1e-4, 0.2e-4);  // the walls' contact springs take a little of the squeeze
    std::printf("A1 k_t/k_n = %.2f relaxed: E/E_exact - 1 = %.2e (uniaxial %.2e, platen %.2e), nu - nu_exact = "
                "%.2e (uniaxial %.2e), eps_yy = %.3e\n",
                kt / kK, e_fit / e_exact - 1, syy / eyy / e_exact - 1, platen / eyy / e_exact - 1, nu_fit - nu_exact,
                -exx / eyy - nu_exact, eyy);
}
}  // namespace

TEST(LatticeElasticity, HexRelaxedPatchKtQuarterKn) { relaxed_patch(0.25 * kK); }
TEST(LatticeElasticity, HexRelaxedPatchKtZero) { relaxed_patch(0.0); }

// A1, exact interior check for any k_t/k_n: every particle of a 12x12 patch moves with the affine
// velocity (prescribed, spins held at the rigid rotation, zero for a symmetric strain), which is the exact
// equilibrium of the interior (centre of inversion; the torques cancel). The mean Love stress of the
// particles with six bonds gives C11, C12 (uniaxial eps_xx) and C66 (pure shear eps_xy): tol 1e-3.
TEST(LatticeElasticity, HexAffineInteriorElasticConstants) {
    const auto x0 = hex_positions(12, 12);
    const real rate = 1e-4 / (50 * 1e-7);  // 1e-4 strain over the 50 steps of 1e-7 s
    for (real kt : {kK, 0.25 * kK, 0.0}) {
        const real c11 = kSqrt3 / 4 * (3 * kK + kt), c12 = kSqrt3 / 4 * (kK - kt), c66 = kSqrt3 / 4 * (kK + kt);
        Tensor<2> eps{}, gamma{};
        const real area = 2 * kSqrt3 * kR * kR;
        const Tensor<2> s1 = affine_stress<2>(x0, kt, Tensor<2>{{{rate, 0}, {0, 0}}}, 6, area, eps);
        ASSERT_GT(eps[0][0], 1e-5);
        ASSERT_LT(eps[0][0], 2e-4);
        EXPECT_NEAR(s1[0][0] / (c11 * eps[0][0]), 1.0, 1e-3);
        EXPECT_NEAR(s1[1][1] / (c11 * eps[0][0]), c12 / c11, 1e-3);
        EXPECT_NEAR(s1[0][1] / (c11 * eps[0][0]), 0.0, 1e-3);
        const Tensor<2> s2 = affine_stress<2>(x0, kt, Tensor<2>{{{0, rate}, {rate, 0}}}, 6, area, gamma);
        EXPECT_NEAR(s2[0][1] / (2 * c66 * gamma[0][1]), 1.0, 1e-3);
        EXPECT_NEAR(s2[0][1], s2[1][0], 1e-6 * std::abs(s2[0][1]));
        // E and nu of A1 from the measured constants: E = (C11^2 - C12^2)/C11, nu = C12/C11
        const real c11m = s1[0][0] / eps[0][0], c12m = s1[1][1] / eps[0][0];
        std::printf("A1 affine k_t/k_n = %.2f: C11 %.2e, C12/C11 %.2e, C66 %.2e (errors)\n", kt / kK, c11m / c11 - 1,
                    c12m / c11m - c12 / c11, s2[0][1] / (2 * c66 * gamma[0][1]) - 1);
        EXPECT_NEAR((c11m * c11m - c12m * c12m) / c11m / (2 * kSqrt3 * kK * (kK + kt) / (3 * kK + kt)), 1.0, 1e-3);
        EXPECT_NEAR(c12m / c11m, (kK - kt) / (3 * kK + kt), 1e-3);
    }
}

// A3: FCC (3D). A 4x4x4-cell block moves with a prescribed affine velocity (spins held at zero, the rigid
// rotation of a symmetric strain; in the interior this is also the exact equilibrium: inversion symmetry
// cancels the forces, and the torques sum to 4 e_ijk eps_kj R^2 k_t = 0 because sum n n^T = 4 I over the
// 12 neighbours). The mean Love stress of the particles with 12 bonds over V_p = 4 sqrt2 R^3 gives C11,
// C12 (uniaxial eps_xx) and C44 (pure shear eps_xy, sigma_xy = 2 C44 eps_xy). Tol 1% (C12 relative to C11,
// nu<100> 0.003 absolute, as both vanish for k_t = k_n); also
// E<100> = sqrt2 k_n (k_n + 3k_t)/(R(3k_n + k_t)), nu<100> = (k_n - k_t)/(3k_n + k_t).
TEST(LatticeElasticity, FccAffineInteriorElasticConstants) {
    SerialThreads serial;
    const auto x0 = fcc_positions(4);
    const real rate = 1e-4 / (50 * 1e-7);
    const real volume = 4 * kSqrt2 * kR * kR * kR;
    for (real kt : {kK, 0.25 * kK}) {
        const real c11 = (kK + kt) / (kSqrt2 * kR), c12 = (kK - kt) / (2 * kSqrt2 * kR),
                   c44 = (kK + kt) / (2 * kSqrt2 * kR);
        Tensor<3> eps{}, gamma{};
        const Tensor<3> s1 = affine_stress<3>(x0, kt, Tensor<3>{{{rate, 0, 0}, {0, 0, 0}, {0, 0, 0}}}, 12, volume, eps);
        ASSERT_GT(eps[0][0], 1e-5);
        ASSERT_LT(eps[0][0], 2e-4);
        const real c11m = s1[0][0] / eps[0][0], c12m = s1[1][1] / eps[0][0];
        EXPECT_NEAR(c11m / c11, 1.0, 0.01);
        EXPECT_NEAR(c12m / c11, c12 / c11, 0.01);
        EXPECT_NEAR(s1[2][2] / s1[1][1], 1.0, 1e-6);
        const Tensor<3> s2 = affine_stress<3>(x0, kt, Tensor<3>{{{0, rate, 0}, {rate, 0, 0}, {0, 0, 0}}}, 12, volume, gamma);
        const real c44m = s2[0][1] / (2 * gamma[0][1]);
        EXPECT_NEAR(c44m / c44, 1.0, 0.01);
        const real e100 = (c11m - c12m) * (c11m + 2 * c12m) / (c11m + c12m), nu100 = c12m / (c11m + c12m);
        EXPECT_NEAR(e100 / (kSqrt2 * kK * (kK + 3 * kt) / (kR * (3 * kK + kt))), 1.0, 0.01);
        EXPECT_NEAR(nu100, (kK - kt) / (3 * kK + kt), 0.003);
        std::printf("A3 k_t/k_n = %.2f: C11 %.2e, C12/C11 %.2e, C44 %.2e (errors); Zener %.4f (exact %.4f)\n",
                    kt / kK, c11m / c11 - 1, c12m / c11m - c12 / c11, c44m / c44 - 1, 2 * c44m / (c11m - c12m),
                    2 * (kK + kt) / (kK + 3 * kt));
    }
}
