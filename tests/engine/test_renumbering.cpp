// Renumbering the particles along the space-filling curve (World::renumber_along_curve): it is a relabelling
// and nothing else. Every particle keeps its state bit for bit under its input number (particles.id), every
// contact keeps its history (with its tangential spring and force reversed when its two ends trade places),
// the lists are sorted again, and a run that renumbers stays with the run that does not to rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <numeric>

#include "core/error.hpp"
#include "core/random.hpp"
#include "specimen/packing.hpp"
#include "support/world_builder.hpp"

using namespace rockdem;

namespace {

template <typename T>
bool same_bits(const T& a, const T& b) {
    return std::memcmp(&a, &b, sizeof(T)) == 0;
}

/// A bonded packing numbered at random, resting on a plane, every particle thrown at up to `speed`: bonds
/// break, particles hit the plane and each other, the lists are rebuilt.
template <int D>
World<D> shuffled_bonded_world(long count, real speed) {
    // Bond strengths [N/m in 2D, N in 3D] that the impacts overcome here and there.
    World<D> w = test::small_world<D>({2650.0, 2e10, 2e10, 0.5, D == 2 ? 5e4 : 300.0, D == 2 ? 1e5 : 600.0, 0.0});
    PackingSpec<D> s;
    for (int k = 0; k < D; ++k) s.size[k] = D == 2 ? 0.03 : 0.015;
    s.radius_min = D == 2 ? 0.0006 : 0.0008;
    s.radius_max = D == 2 ? 0.0009 : 0.0012;
    s.count = count;
    s.seed = 5;
    const Packing<D> pk = generate_packing(s);
    std::vector<std::size_t> order(pk.radius.size());
    std::iota(order.begin(), order.end(), 0);
    Random rng(11);
    for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[std::size_t(rng.uniform() * real(k))]);
    for (std::size_t k : order) {
        Vec<D> v;
        for (int c = 0; c < D; ++c) v[c] = rng.uniform(-speed, speed);
        test::add_ball<D>(w, pk.position[k], pk.radius[k], v);
    }
    w.bond_touching_pairs(1e-5);
    Vec<D> point{}, normal{};
    point[D - 1] = 5e-5, normal[D - 1] = 1.0;  // the lowest particles touch it from the start
    w.add_plane("floor", point, normal, 0);
    w.settings.gravity[D - 1] = -9.81;
    return w;
}

/// Slot of pair (a, b) (a < b), or -1.
template <int D>
long slot_of(const ContactList<D>& c, Index a, Index b) {
    for (std::size_t k = 0; k < c.size(); ++k)
        if (c.i[k] == a && c.j[k] == b) return long(k);
    return -1;
}

template <int D>
void renumbering_is_a_relabelling() {
    World<D> a = shuffled_bonded_world<D>(D == 2 ? 380 : 350, 5.0);
    a.prepare();
    a.run(300);
    ASSERT_GT(a.broken_bond_count(), 0) << "the test must carry broken bonds through the renumbering";
    ASSERT_GT(a.wall_contacts.size(), 0u) << "the test must carry wall contacts through the renumbering";
    World<D> b = a;
    ASSERT_TRUE(b.renumber_along_curve());
    EXPECT_EQ(b.renumber_count(), 1);
    const Index n = a.particles.size();

    // The map is a permutation, the ids follow it, and the new numbering is in curve order (a second call
    // changes nothing).
    std::vector<Index> seen(std::size_t(n), 0);
    for (Index old = 0; old < n; ++old) {
        const Index now = b.renumbering()[std::size_t(old)];
        ASSERT_GE(now, 0);
        ASSERT_LT(now, n);
        ++seen[std::size_t(now)];
        EXPECT_EQ(b.particles.id[std::size_t(now)], a.particles.id[std::size_t(old)]);
    }
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), n);
    const std::vector<Index> index_of_id = b.index_of_id();
    for (Index k = 0; k < n; ++k) EXPECT_EQ(index_of_id[std::size_t(b.particles.id[std::size_t(k)])], k);
    World<D> again = b;
    EXPECT_FALSE(again.renumber_along_curve());

    // Locality: the mean index distance of the pairs drops far below the random numbering's.
    auto mean_span = [](const ContactList<D>& c) {
        real s = 0;
        for (std::size_t k = 0; k < c.size(); ++k) s += real(c.j[k] - c.i[k]);
        return s / real(c.size());
    };
    EXPECT_LT(mean_span(b.contacts), (D == 2 ? 0.25 : 0.4) * mean_span(a.contacts))
        << "random numbering " << mean_span(a.contacts) << ", renumbered " << mean_span(b.contacts);

    // Every particle: the same state, bit for bit, under its id (a's ids are its indices: never renumbered).
    for (Index k = 0; k < n; ++k) {
        const std::size_t now = std::size_t(k), old = std::size_t(b.particles.id[now]);
        ASSERT_EQ(a.particles.id[old], Index(old));
        EXPECT_TRUE(same_bits(b.particles.position[now], a.particles.position[old]));
        EXPECT_TRUE(same_bits(b.particles.velocity[now], a.particles.velocity[old]));
        EXPECT_TRUE(same_bits(b.particles.angular_velocity[now], a.particles.angular_velocity[old]));
        EXPECT_TRUE(same_bits(b.particles.orientation[now], a.particles.orientation[old]));
        EXPECT_TRUE(same_bits(b.particles.initial_position[now], a.particles.initial_position[old]));
        EXPECT_EQ(b.particles.radius[now], a.particles.radius[old]);
        EXPECT_EQ(b.particles.mass[now], a.particles.mass[old]);
    }

    // Every particle pair: sorted by (i, j) with i < j, and the same history under its ids.
    ASSERT_EQ(b.contacts.size(), a.contacts.size());
    long swapped = 0;
    for (std::size_t k = 0; k < b.contacts.size(); ++k) {
        const Index i = b.contacts.i[k], j = b.contacts.j[k];
        ASSERT_LT(i, j);
        if (k > 0) {
            ASSERT_TRUE(std::pair(b.contacts.i[k - 1], b.contacts.j[k - 1]) < std::pair(i, j));
        }
        const Index id_i = b.particles.id[std::size_t(i)], id_j = b.particles.id[std::size_t(j)];
        const long q = slot_of(a.contacts, std::min(id_i, id_j), std::max(id_i, id_j));
        ASSERT_GE(q, 0);
        const std::size_t s = std::size_t(q);
        EXPECT_EQ(b.contacts.state[k], a.contacts.state[s]);
        EXPECT_EQ(b.contacts.pair[k], a.contacts.pair[s]);
        EXPECT_EQ(b.contacts.bond_length[k], a.contacts.bond_length[s]);
        EXPECT_EQ(b.contacts.bond_strength_factor[k], a.contacts.bond_strength_factor[s]);
        EXPECT_EQ(b.contacts.normal_force[k], a.contacts.normal_force[s]);
        const real sign = id_i < id_j ? 1.0 : -1.0;  // the ends traded places: the spring and force reverse
        swapped += sign < 0;
        // A 3D spring reverses; a 2D one is its length along t, and t reverses with it: the number stays.
        const real spring_sign = D == 2 ? 1.0 : sign;
        EXPECT_TRUE(same_bits(b.contacts.shear_displacement[k], Tangential<D>(spring_sign * a.contacts.shear_displacement[s])));
        EXPECT_TRUE(same_bits(b.contacts.load[k].force, Vec<D>(sign * a.contacts.load[s].force)));
        EXPECT_TRUE(same_bits(b.contacts.load[k].torque_on(0), sign > 0 ? a.contacts.load[s].torque_on(0) : a.contacts.load[s].torque_on(1)));
        EXPECT_TRUE(same_bits(b.contacts.load[k].torque_on(1), sign > 0 ? a.contacts.load[s].torque_on(1) : a.contacts.load[s].torque_on(0)));
    }
    EXPECT_GT(swapped, 0) << "the test must exercise pairs whose ends trade places";

    // Wall pairs: sorted by (particle, primitive), the same history under the particle's id.
    ASSERT_EQ(b.wall_contacts.size(), a.wall_contacts.size());
    for (std::size_t k = 0; k < b.wall_contacts.size(); ++k) {
        if (k > 0) {
            ASSERT_TRUE(std::pair(b.wall_contacts.i[k - 1], b.wall_contacts.j[k - 1]) <
                        std::pair(b.wall_contacts.i[k], b.wall_contacts.j[k]));
        }
        const Index id = b.particles.id[std::size_t(b.wall_contacts.i[k])];
        const long q = slot_of(a.wall_contacts, id, b.wall_contacts.j[k]);
        ASSERT_GE(q, 0);
        EXPECT_TRUE(same_bits(b.wall_contacts.shear_displacement[k], a.wall_contacts.shear_displacement[std::size_t(q)]));
        EXPECT_EQ(b.wall_contacts.normal_force[k], a.wall_contacts.normal_force[std::size_t(q)]);
        EXPECT_EQ(b.wall_contacts.state[k], a.wall_contacts.state[std::size_t(q)]);
        EXPECT_TRUE(same_bits(b.wall_contacts.load[k].force, a.wall_contacts.load[std::size_t(q)].force));
    }

    // The crack log names the same pairs.
    ASSERT_EQ(b.broken_bonds.size(), a.broken_bonds.size());
    for (std::size_t e = 0; e < b.broken_bonds.size(); ++e) {
        const Index bi = b.particles.id[std::size_t(b.broken_bonds[e].i)], bj = b.particles.id[std::size_t(b.broken_bonds[e].j)];
        EXPECT_EQ(std::min(bi, bj), a.broken_bonds[e].i);
        EXPECT_EQ(std::max(bi, bj), a.broken_bonds[e].j);
    }

    // Stepping on: the two runs add the same forces in other orders, so they agree to rounding. The
    // tolerance, 1e-9 of the smallest radius, is far below what any one misplaced force would move a
    // particle by in these steps (a reversed spring moves it by 1e-6 of a radius and more).
    a.run(200), b.run(200);
    real r_min = a.particles.radius[0], worst = 0;
    for (real r : a.particles.radius) r_min = std::min(r_min, r);
    for (Index k = 0; k < n; ++k)
        worst = std::max(worst, norm(b.particles.position[std::size_t(k)] - a.particles.position[std::size_t(b.particles.id[std::size_t(k)])]));
    EXPECT_LT(worst, 1e-9 * r_min);
    EXPECT_EQ(b.broken_bond_count(), a.broken_bond_count());
    EXPECT_NEAR(b.elastic_energy(), a.elastic_energy(), 1e-9 * a.elastic_energy());
    EXPECT_NEAR(b.kinetic_energy(), a.kinetic_energy(), 1e-9 * a.kinetic_energy());
}

/// With WorldSettings::renumber_interval the World renumbers itself at rebuilds, and the run stays with the
/// one that never renumbers. The difference starts at the rounding (4e-17 m after the first renumbering) and
/// grows by about e every 40 steps in this violent 2D run (chaos): 1e-14 m after 300 steps. A misplaced
/// force would show at once: a reversed tangential spring moves a disc by ~1e-8 m in one step.
template <int D>
void periodic_renumbering_follows_the_plain_run() {
    World<D> a = shuffled_bonded_world<D>(D == 2 ? 300 : 250, 20.0);
    World<D> b = a;
    b.settings.renumber_interval = 40;
    a.prepare(), b.prepare();
    EXPECT_EQ(b.renumber_count(), 0) << "prepare() keeps the caller's numbering";
    long last = 0, renumbered_at_rebuild = 0;
    real r_min = a.particles.radius[0];
    for (real r : a.particles.radius) r_min = std::min(r_min, r);
    for (int s = 0; s < (D == 2 ? 300 : 500); ++s) {
        const long rebuilds = b.neighbour_rebuilds();
        a.step(), b.step();
        if (b.renumber_count() != last) {
            last = b.renumber_count();
            renumbered_at_rebuild += b.neighbour_rebuilds() > rebuilds;
        }
    }
    EXPECT_GE(b.renumber_count(), D == 2 ? 3 : 1);
    EXPECT_EQ(renumbered_at_rebuild, b.renumber_count()) << "renumbering happens only at a rebuild";
    EXPECT_EQ(a.renumber_count(), 0);
    real worst = 0;
    for (Index k = 0; k < b.particles.size(); ++k)
        worst = std::max(worst, norm(b.particles.position[std::size_t(k)] - a.particles.position[std::size_t(b.particles.id[std::size_t(k)])]));
    EXPECT_LT(worst, 1e-9 * r_min);
    EXPECT_EQ(b.broken_bond_count(), a.broken_bond_count());
    EXPECT_NEAR(b.elastic_energy(), a.elastic_energy(), 1e-9 * a.elastic_energy());
}

}  // namespace

TEST(Renumbering, IsARelabellingOfDiscs) { renumbering_is_a_relabelling<2>(); }
TEST(Renumbering, IsARelabellingOfSpheres) { renumbering_is_a_relabelling<3>(); }
TEST(Renumbering, PeriodicRenumberingFollowsThePlainRunDiscs) { periodic_renumbering_follows_the_plain_run<2>(); }
TEST(Renumbering, PeriodicRenumberingFollowsThePlainRunSpheres) { periodic_renumbering_follows_the_plain_run<3>(); }

// An order that is not a permutation is refused, and the world is left as it was.
TEST(Renumbering, BadOrderIsRefusedAndChangesNothing) {
    World<2> w = test::small_world<2>();
    for (int k = 0; k < 4; ++k) test::add_ball<2>(w, test::v2(0.003 * k, 0.0), 0.001);
    w.add_bond(0, 1);
    const World<2> before = w;
    EXPECT_THROW(w.reorder_particles({0, 1, 2}), InputError);     // too short
    EXPECT_THROW(w.reorder_particles({0, 1, 1, 3}), InputError);  // twice
    EXPECT_THROW(w.reorder_particles({0, 1, 2, 4}), InputError);  // out of range
    EXPECT_EQ(w.renumber_count(), 0);
    EXPECT_TRUE(w.renumbering().empty());
    EXPECT_EQ(w.particles.id, before.particles.id);
    EXPECT_TRUE(w.particles.position == before.particles.position);
    EXPECT_EQ(w.contacts.i, before.contacts.i);
    w.reorder_particles({3, 2, 1, 0});
    EXPECT_EQ(w.renumbering(), (std::vector<Index>{3, 2, 1, 0}));
    EXPECT_EQ(w.particles.id, (std::vector<Index>{3, 2, 1, 0}));
    ASSERT_EQ(w.contacts.size(), 1u);
    EXPECT_EQ(w.contacts.i[0], 2);  // the bond 0-1 is now 3-2, stored as (2, 3)
    EXPECT_EQ(w.contacts.j[0], 3);
}
