// World::bond_pairs, the explicit bonds in one merge with the contact list, gives the contact list that bonding
// the same pairs one by one gave (the insertion kept here as the reference: a copy of the whole list per bond),
// bit for bit, and so the same run; bad lists are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "support/same_state.hpp"
#include "support/world_builder.hpp"

namespace rockdem {
namespace {

using test::add_ball;
using test::small_world;
using test::v2;

/// The reference: bond a, b by inserting it into the sorted contact list in place, as World::add_bond did
/// before bond_pairs (quadratic in the bonds).
template <int D>
void insert_bond_one_by_one(World<D>& w, Index a, Index b) {
    if (a > b) std::swap(a, b);
    auto& c = w.contacts;
    std::size_t k = 0;
    while (k < c.size() && (c.i[k] < a || (c.i[k] == a && c.j[k] < b))) ++k;
    if (k < c.size() && c.i[k] == a && c.j[k] == b) {
        c.state[k] |= kBonded | kFresh;
    } else {
        ContactList<D> merged;
        for (std::size_t q = 0; q < k; ++q) merged.push_back_copy(c, q);
        const int pair = w.interactions.pair_index(w.particles.material[a], w.particles.material[b]);
        merged.push_back(a, b, pair, w.interactions.slot_state(pair));
        merged.state.back() = kBonded | kFresh;
        for (std::size_t q = k; q < c.size(); ++q) merged.push_back_copy(c, q);
        c = std::move(merged);
    }
    c.bond_length[k] = norm(w.particles.position[b] - w.particles.position[a]);
    c.shear_displacement[k] = Tangential<D>{};
}

template <int D>
void expect_same_contact_list(const ContactList<D>& a, const ContactList<D>& b) {
    ASSERT_EQ(a.size(), b.size());
    EXPECT_TRUE(test::same_bits(a.i, b.i));
    EXPECT_TRUE(test::same_bits(a.j, b.j));
    EXPECT_TRUE(test::same_bits(a.pair, b.pair));
    EXPECT_TRUE(test::same_bits(a.state, b.state));
    EXPECT_TRUE(test::same_bits(a.bond_length, b.bond_length));
    EXPECT_TRUE(test::same_bits(a.bond_strength_factor, b.bond_strength_factor));
    EXPECT_TRUE(test::same_bits(a.shear_displacement, b.shear_displacement));
    EXPECT_TRUE(test::same_bits(a.normal_force, b.normal_force));
    EXPECT_TRUE(test::same_bits(a.load, b.load));
}

/// 8 x 6 discs of r = 1 mm on a square grid 2.001 mm apart, squeezed by a little random jitter, partly bonded
/// by a gap tolerance, run for a few steps so that the contact list holds unbonded pairs with history.
World<2> specimen() {
    World<2> w = small_world<2>({.friction_coefficient = 0.5, .bond_tensile_strength = 1e5, .bond_shear_strength = 1e5});
    w.settings.time_step = 1e-8;
    std::uint64_t s = 12345;
    auto jitter = [&] {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        return 2e-6 * (real(s >> 11) / real(1ULL << 53) - 0.5);
    };
    for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 8; ++c) add_ball(w, v2(0.002001 * c + jitter(), 0.002001 * r + jitter()), 0.001, v2(jitter(), -jitter()));
    w.bond_touching_pairs(0.0);  // bonds only the pairs the jitter pushed into contact
    w.run(20);
    return w;
}

TEST(BondPairs, OneMergeGivesTheContactListOfBondingOneByOne) {
    World<2> reference = specimen(), merged = specimen();
    ASSERT_GT(reference.contacts.size(), reference.intact_bond_count()) << "the test needs unbonded slots";
    // Pairs of every kind, listed in no order, either way round: already bonded, unbonded slots with history,
    // new pairs that touch, and new ones across a gap (a row apart).
    std::vector<std::pair<Index, Index>> listed;
    for (std::size_t k = 0; k < reference.contacts.size(); k += 3) listed.push_back({reference.contacts.j[k], reference.contacts.i[k]});
    for (Index p = 0; p + 8 < 48; p += 5) listed.push_back({p, p + 8});
    for (Index p = 0; p + 16 < 48; p += 7) listed.push_back({p + 16, p});
    listed.push_back({47, 0});
    std::sort(listed.begin(), listed.end(), [](auto x, auto y) { return std::minmax(x.first, x.second) > std::minmax(y.first, y.second); });
    listed.erase(std::unique(listed.begin(), listed.end(), [](auto x, auto y) { return std::minmax(x.first, x.second) == std::minmax(y.first, y.second); }), listed.end());
    ASSERT_GT(listed.size(), 20u);

    for (auto [a, b] : listed) insert_bond_one_by_one(reference, a, b);
    std::vector<std::pair<Index, Index>> sorted;
    for (auto [a, b] : listed) sorted.push_back(std::minmax(a, b));
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(merged.bond_pairs(sorted), long(sorted.size()));
    expect_same_contact_list(reference.contacts, merged.contacts);

    // add_bond, one pair at a time (either order), is the same merge.
    World<2> by_add_bond = specimen();
    for (auto [a, b] : listed) by_add_bond.add_bond(a, b);
    expect_same_contact_list(reference.contacts, by_add_bond.contacts);

    // And the runs that follow are the same, bit for bit (the reference, like bond_pairs, asks for a new
    // neighbour list and time step).
    reference.prepare(), merged.prepare();
    reference.run(200), merged.run(200);
    test::expect_identical(reference, merged);
    EXPECT_GT(merged.intact_bond_count(), 20);
}

TEST(BondPairs, BondTouchingPairsIsTheSameMerge) {
    // bond_touching_pairs after a run: the grid's pairs merged into a list with history.
    World<2> reference = specimen(), merged = specimen();
    std::vector<std::pair<Index, Index>> pairs;
    CellGrid<2> grid;
    grid.find_pairs(reference.particles.position, reference.particles.radius, 1e-6, pairs);
    long made = 0;
    for (auto [a, b] : pairs)
        if (norm(reference.particles.position[b] - reference.particles.position[a]) - reference.particles.radius[a] - reference.particles.radius[b] <= 1e-6)
            insert_bond_one_by_one(reference, a, b), ++made;
    EXPECT_EQ(merged.bond_touching_pairs(1e-6), made);
    EXPECT_GT(made, 40);
    expect_same_contact_list(reference.contacts, merged.contacts);
}

TEST(BondPairs, RefusesPairsOutOfRangeUnsortedOrTwice) {
    World<2> w = specimen();
    const ContactList<2> before = w.contacts;
    auto refused = [&](std::vector<std::pair<Index, Index>> pairs, const std::string& part) {
        try {
            w.bond_pairs(pairs);
            ADD_FAILURE() << "accepted: " << part;
        } catch (const InputError& e) {
            EXPECT_EQ(e.key(), "bonds");
            EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
        }
        expect_same_contact_list(before, w.contacts);  // nothing bonded
    };
    refused({{0, 1}, {2, 48}}, "cannot bond particles 2 and 48 (pairs need 0 <= i < j <= 47)");
    refused({{-1, 3}}, "cannot bond particles -1 and 3");
    refused({{5, 5}}, "cannot bond particles 5 and 5");
    refused({{3, 2}}, "cannot bond particles 3 and 2");
    refused({{0, 9}, {0, 8}}, "sorted by (i, j) and distinct: [0, 8] follows [0, 9]");
    refused({{0, 8}, {0, 8}}, "[0, 8] follows [0, 8]");
    EXPECT_THROW(w.add_bond(4, 4), InputError);
    EXPECT_THROW(w.add_bond(0, 48), InputError);
    EXPECT_EQ(w.bond_pairs({}), 0);
}

}  // namespace
}  // namespace rockdem
