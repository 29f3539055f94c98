// The interaction range of the bonding (Scholtes & Donze 2013): World::bond_touching_pairs with gamma > 1
// bonds every pair with d <= gamma (r_i + r_j), and such a bond across a gap is topology: it outlives the
// neighbour-list rebuilds, carries k_n (d - d0) and breaks at R_n like a touching one (Eqs. 13-14); the
// critical time step counts it.
#include <gtest/gtest.h>

#include <cmath>

#include "support/world_builder.hpp"

namespace rockdem {
namespace {

using test::add_ball;
using test::small_world;
using test::v2;

/// nx x ny discs of r = 1 mm on a square grid 2.001 mm apart: the nearest neighbours are at d / (r_i + r_j) =
/// 1.0005, the diagonal ones at 1.0005 sqrt(2) = 1.41492, the next row but one at 2.001.
World<2> square_grid(int nx, int ny) {
    World<2> w = small_world<2>({.bond_tensile_strength = 1e5, .bond_shear_strength = 1e5});
    for (int r = 0; r < ny; ++r)
        for (int c = 0; c < nx; ++c) add_ball(w, v2(0.002001 * c, 0.002001 * r), 0.001);
    return w;
}

TEST(InteractionRange, BondsExactlyThePairsWithinGammaTimesTheRadiusSum) {
    const int nx = 7, ny = 5;
    const long sides = nx * (ny - 1) + ny * (nx - 1), diagonals = 2 * (nx - 1) * (ny - 1);
    struct Case {
        real gap_tolerance, gamma;
        long bonds;
    };
    for (const Case& c : {Case{2e-6, 1.0, sides},        // touching within the gap tolerance only
                          Case{0.0, 1.0, 0},             // 1 um apart: nothing touches
                          Case{0.0, 1.0006, sides},      // d / (r_i + r_j) = 1.0005 is within 1.0006
                          Case{0.0, 1.4149, sides},      // the diagonals (1.41492) are not yet within range
                          Case{0.0, 1.4150, sides + diagonals},
                          Case{2e-6, 2.0, sides + diagonals}}) {  // the row after next is at 2.001
        World<2> w = square_grid(nx, ny);
        EXPECT_EQ(w.bond_touching_pairs(c.gap_tolerance, c.gamma), c.bonds) << "gamma = " << c.gamma;
        EXPECT_EQ(w.intact_bond_count(), c.bonds);
        for (std::size_t k = 0; k < w.contacts.size(); ++k)  // stress-free: d0 is the distance at installation
            EXPECT_EQ(w.contacts.bond_length[k], norm(w.particles.position[w.contacts.j[k]] - w.particles.position[w.contacts.i[k]]));
    }
}

// Two discs 2.79 mm apart (d / (r_i + r_j) = 1.395; gap 0.79 mm, about eight Verlet skins), bonded by gamma = 1.4; disc j is pulled
// away at v = 1 m/s. Through the rebuilds its stretch passes (five skins before it breaks) the bond holds
// F_n = k_n (d - d0) and breaks at the first step with k_n v t > R_n; then the discs are apart, with no force.
TEST(InteractionRange, ABondAcrossAGapOutlivesTheRebuildsAndBreaksAtItsStrength) {
    const real kn = 2e10, rn = 1e7, v = 1.0, dt = 1e-8;
    World<2> w = small_world<2>({.normal_stiffness = kn, .bond_tensile_strength = rn, .bond_shear_strength = 1e9});
    w.settings.auto_time_step = false;
    w.settings.time_step = dt;
    add_ball(w, v2(0, 0), 0.001, v2(0, 0), Constraint::Fixed);
    add_ball(w, v2(0.00279, 0), 0.001, v2(v, 0), Constraint::PrescribedVelocity);
    ASSERT_EQ(w.bond_touching_pairs(0.0, 1.39), 0);
    ASSERT_EQ(w.bond_touching_pairs(0.0, 1.40), 1);
    w.prepare();
    const real d0 = w.contacts.bond_length[0];
    const long break_step = long(std::floor(rn / (kn * v * dt)));  // stretch v t: 5e-4 m = 5 skins at R_n
    w.run(break_step - 100);
    EXPECT_GE(w.neighbour_rebuilds(), 3) << "the stretch must have forced rebuilds";
    ASSERT_EQ(w.intact_bond_count(), 1);
    // The last step's force is of x^n; the positions are already x^(n+1) = x^n + v dt.
    const real d = norm(w.particles.position[1] - w.particles.position[0]) - v * dt;
    EXPECT_NEAR(w.contacts.normal_force[0], kn * (d - d0), 1e-9 * rn);  // Eq. (13), tension positive
    EXPECT_NEAR(d - d0, v * (w.time() - dt), 1e-12);
    w.run(200);
    ASSERT_EQ(w.broken_bond_count(), 1);
    EXPECT_EQ(w.broken_bonds[0].mode, BreakMode::Tensile);
    EXPECT_NEAR(w.broken_bonds[0].normal_force, rn, 2.01 * kn * v * dt);  // within two steps' increments of R_n
    EXPECT_NEAR(w.broken_bonds[0].time, rn / (kn * v), 2.01 * dt);
    EXPECT_EQ(w.touching_contact_count(), 0);
}

// The critical time step (Eqs. 10-11) counts the bonds across gaps: the diagonal bonds of gamma = 1.415 add
// contacts per particle and longer lever arms, and lower the estimate.
TEST(InteractionRange, TheTimeStepEstimateCountsTheLongerBonds) {
    World<2> touching = square_grid(6, 6), ranged = square_grid(6, 6);
    touching.bond_touching_pairs(2e-6, 1.0);
    ranged.bond_touching_pairs(2e-6, 1.415);
    touching.prepare();
    ranged.prepare();
    ASSERT_GT(ranged.intact_bond_count(), touching.intact_bond_count());
    EXPECT_LT(ranged.critical_time_step(), 0.95 * touching.critical_time_step());
}

}  // namespace
}  // namespace rockdem
