// Bitwise comparison of simulation states, for the tests that demand the same bits: two thread counts, a
// checkpoint and restart, the SIMD lanes against the scalar law.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <utility>
#include <vector>

#include "engine/world.hpp"
#include "scenario/experiment.hpp"

namespace rockdem::test {

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
template <typename T>
bool same_value_bits(const T& a, const T& b) {
    return std::memcmp(&a, &b, sizeof(T)) == 0;
}

/// Every state array, the walls, the energies, the counters, the crack log and the notices of two worlds: the same
/// bits.
template <int D>
void expect_identical(const World<D>& a, const World<D>& b) {
    EXPECT_EQ(a.step_count(), b.step_count());
    EXPECT_TRUE(same_value_bits(a.time(), b.time()));
    EXPECT_TRUE(same_value_bits(a.time_step(), b.time_step()));
    EXPECT_TRUE(same_bits(a.particles.position, b.particles.position));
    EXPECT_TRUE(same_bits(a.particles.velocity, b.particles.velocity));
    EXPECT_TRUE(same_bits(a.particles.angular_velocity, b.particles.angular_velocity));
    EXPECT_TRUE(same_bits(a.particles.orientation, b.particles.orientation));
    EXPECT_TRUE(same_bits(a.particles.force, b.particles.force));
    EXPECT_TRUE(same_bits(a.particles.torque, b.particles.torque));
    // Both contact lists, every field each declares (model/contact_list.hpp: the shared fields, the couples and
    // every model's history in use).
    for (const auto& [x, y] : {std::pair{&a.contacts, &b.contacts}, std::pair{&a.wall_contacts, &b.wall_contacts}}) {
        ASSERT_EQ(x->size(), y->size());
        ASSERT_EQ(x->used_groups(), y->used_groups());
        x->for_each_field_with(*y, [&](const auto& f, const auto& mine, const auto& theirs) {
            EXPECT_TRUE(same_bits(mine.*f.array, theirs.*f.array)) << (x == &a.contacts ? "contacts." : "wall_contacts.") << f.name;
        });
    }
    ASSERT_EQ(a.walls.size(), b.walls.size());
    for (std::size_t k = 0; k < a.walls.size(); ++k) {
        EXPECT_TRUE(same_value_bits(a.walls[k].force, b.walls[k].force));
        EXPECT_TRUE(same_value_bits(a.walls[k].displacement, b.walls[k].displacement));
        EXPECT_TRUE(same_value_bits(a.walls[k].work, b.walls[k].work));
    }
    for (std::size_t q = 0; q < a.primitives.size(); ++q)
        EXPECT_TRUE(same_value_bits(a.primitives[q].vertex, b.primitives[q].vertex));
    const real ka = a.kinetic_energy(), kb = b.kinetic_energy();
    EXPECT_TRUE(same_value_bits(ka, kb));
    EXPECT_EQ(a.neighbour_rebuilds(), b.neighbour_rebuilds());
    ASSERT_EQ(a.broken_bonds.size(), b.broken_bonds.size());
    for (std::size_t k = 0; k < a.broken_bonds.size(); ++k) {
        const auto &x = a.broken_bonds[k], &y = b.broken_bonds[k];
        EXPECT_EQ(x.step, y.step);
        EXPECT_EQ(x.i, y.i);
        EXPECT_EQ(x.j, y.j);
        EXPECT_EQ(x.mode, y.mode);
        EXPECT_TRUE(same_value_bits(x.normal_force, y.normal_force));
        EXPECT_TRUE(same_value_bits(x.point, y.point));
    }
    EXPECT_EQ(a.notices, b.notices);
}

/// `steps` steps of a world driven by an experiment, its hooks in the run loop's order (scenario/experiment.hpp):
/// before_step, World::step, renumber when the step renumbered, after_step.
template <int D>
void run_steps(World<D>& world, Experiment<D>& experiment, long steps) {
    for (long k = 0; k < steps; ++k) {
        experiment.before_step(world);
        const long renumbered = world.renumber_count();
        world.step();
        if (world.renumber_count() != renumbered) experiment.renumber(world.renumbering());
        experiment.after_step(world);
    }
}

}  // namespace rockdem::test
