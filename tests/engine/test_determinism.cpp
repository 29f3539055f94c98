// Determinism: the same input gives the same bits whatever the thread count (forces are written per contact
// slot and summed per particle in a fixed order; no atomics, no order-dependent reductions).
#include <gtest/gtest.h>

#include <cstring>

#include "core/threads.hpp"
#include "neighbour/cell_grid.hpp"
#include "scenario/cutting.hpp"
#include "specimen/packing.hpp"
#include "support/same_state.hpp"
#include "support/world_builder.hpp"

using namespace rockdem;

namespace {

using test::same_bits;

/// A bonded packing of ~2,000 discs cut by a tool: contacts form, bonds break, the contact list is rebuilt.
struct CutRun {
    World<2> world;
    std::unique_ptr<CuttingTest<2>> cut;
};

CutRun cutting_run(int threads, long steps, long renumber_interval = 0) {
    set_thread_count(threads);
    CutRun r;
    r.world = test::small_world<2>({2650.0, 2e10, 2e10, 0.839, 1e5, 1e6, 0.2});
    PackingSpec<2> s;
    s.size = Vec2{{0.05, 0.05}};
    s.radius_min = 0.0006;
    s.radius_max = 0.0009;
    s.count = 1100;
    s.seed = 7;
    const Packing<2> pk = generate_packing(s);
    for (std::size_t k = 0; k < pk.radius.size(); ++k) test::add_ball<2>(r.world, pk.position[k], pk.radius[k]);
    r.world.bond_touching_pairs(1e-5);
    r.world.settings.renumber_interval = renumber_interval;
    CuttingSpec c;
    c.depth = 0.015;
    c.speed = 20.0;        // fast, so that the tool breaks bonds within the test
    c.start_gap = 1e-5;    // m: the tool starts at the rock face
    r.cut = std::make_unique<CuttingTest<2>>(c);
    r.cut->setup(r.world);
    r.world.prepare();
    test::run_steps(r.world, *r.cut, steps);
    return r;
}

}  // namespace

void expect_one_and_two_threads_identical(long renumber_interval) {
    const int before = thread_count();
    const long steps = 600;
    CutRun one = cutting_run(1, steps, renumber_interval);
    CutRun two = cutting_run(2, steps, renumber_interval);
    set_thread_count(before);
    ASSERT_GT(one.world.broken_bond_count(), 0) << "the test must exercise bond breakage";
    ASSERT_GT(one.world.neighbour_rebuilds(), 1) << "the test must exercise neighbour rebuilds";
    if (renumber_interval > 0) {
        ASSERT_GT(one.world.renumber_count(), 1) << "the test must exercise renumbering";
    }
    EXPECT_EQ(one.world.renumber_count(), two.world.renumber_count());
    EXPECT_EQ(one.world.particles.id, two.world.particles.id);
    EXPECT_EQ(one.world.broken_bond_count(), two.world.broken_bond_count());
    EXPECT_TRUE(same_bits(one.world.particles.position, two.world.particles.position));
    EXPECT_TRUE(same_bits(one.world.particles.velocity, two.world.particles.velocity));
    EXPECT_TRUE(same_bits(one.world.particles.angular_velocity, two.world.particles.angular_velocity));
    EXPECT_TRUE(same_bits(one.world.contacts.load, two.world.contacts.load));
    EXPECT_TRUE(same_bits(one.world.contacts.shear_displacement, two.world.contacts.shear_displacement));
    EXPECT_EQ(std::memcmp(&one.world.walls[0].force, &two.world.walls[0].force, sizeof(Vec2)), 0);
    const real e1 = one.world.kinetic_energy(), e2 = two.world.kinetic_energy();
    EXPECT_EQ(std::memcmp(&e1, &e2, sizeof(real)), 0);
}

TEST(Determinism, OneAndTwoThreadsGiveIdenticalBits) { expect_one_and_two_threads_identical(0); }

// The same with the particles renumbered along the curve every 100 steps (at the next rebuild).
TEST(Determinism, OneAndTwoThreadsGiveIdenticalBitsWhileRenumbering) { expect_one_and_two_threads_identical(100); }

TEST(Determinism, NeighbourSearchIsTheSameForAnyThreadCountAndSpread) {
    // 3,000 discs in a 60 mm square (above the threaded search's 1,024) plus a few flung 2 m away, so that
    // the grid is hashed: 1 and 2 threads must give exactly the brute-force list.
    const int before = thread_count();
    std::vector<Vec2> x;
    std::vector<real> r;
    std::uint64_t state = 12345;
    auto uniform = [&state] {  // splitmix64
        state += 0x9E3779B97F4A7C15ULL;
        std::uint64_t z = state;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    };
    for (int k = 0; k < 3000; ++k) x.push_back(Vec2{{0.06 * uniform(), 0.06 * uniform()}}), r.push_back(0.0005 + 0.0005 * uniform());
    for (int k = 0; k < 3; ++k) x.push_back(Vec2{{2.0 + 0.001 * k, -1.5}}), r.push_back(0.0008);
    std::vector<std::pair<Index, Index>> reference, one, two;
    brute_force_pairs<2>(x, r, 1e-4, reference);
    CellGrid<2> grid;
    set_thread_count(1);
    grid.find_pairs(x, r, 1e-4, one);
    set_thread_count(2);
    grid.find_pairs(x, r, 1e-4, two);
    set_thread_count(before);
    ASSERT_GT(reference.size(), 3000u);
    EXPECT_EQ(one, reference);
    EXPECT_EQ(two, reference);
}
