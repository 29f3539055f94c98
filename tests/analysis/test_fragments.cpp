// Fragments are the connected components of the intact bond graph.
#include <gtest/gtest.h>

#include "analysis/fragments.hpp"

using namespace rockdem;

TEST(Fragments, ConnectedComponentsOfIntactBondsOnly) {
    ContactList<2> c;
    auto bond = [&](Index i, Index j, bool intact) {
        c.push_back(i, j, 0, 0);
        c.state.back() = intact ? kBonded : 0;
    };
    // 0-1-2 bonded (3), 3-4 bonded (2), 4-5 broken, 5 alone, 6 alone.
    bond(0, 1, true);
    bond(1, 2, true);
    bond(3, 4, true);
    bond(4, 5, false);
    const Fragments f = find_fragments<2>(7, c);
    ASSERT_EQ(f.count(), 4);
    EXPECT_EQ(f.size, (std::vector<Index>{3, 2, 1, 1}));
    EXPECT_EQ(f.fragment_of, (std::vector<Index>{0, 0, 0, 1, 1, 2, 3}));
}

// The failure-mode measure on a hand-built fragment set: the rock (held by a support particle), a loose chip
// of 3 particles, a loose pair and a loose single particle that broke off, and a loose single particle that
// never had a bond (it lost none: not removed rock). With chips of at least 3 particles, the chip holds
// 3 + 4 + 5 = 12 of the 12 + (6 + 7) + 8 = 33 units removed: chip_fraction = 12/33.
TEST(Fragments, RemovedMaterialSplitsChipsFromFines) {
    Fragments f;
    // Fragment 0 (the rock): particles 0, 1, 2, 3; fragment 1 (chip): 4, 5, 6; fragment 2 (pair): 7, 8;
    // fragments 3 and 4 (single): 9 (broke off), 10 (never bonded).
    f.fragment_of = {0, 0, 0, 0, 1, 1, 1, 2, 2, 3, 4};
    f.size = {4, 3, 2, 1, 1};
    const std::vector<std::uint8_t> supported{0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    const std::vector<std::uint8_t> broke{1, 0, 0, 1, 1, 0, 0, 0, 1, 1, 0};  // one particle of each broken-off fragment
    const std::vector<double> measure{100, 100, 100, 100, 3, 4, 5, 6, 7, 8, 50};
    const RemovedMaterial r = removed_material(f, supported, broke, measure, 3);
    EXPECT_DOUBLE_EQ(r.chips, 12.0);
    EXPECT_DOUBLE_EQ(r.fines, 21.0);
    EXPECT_EQ(r.chip_count, 1);
    EXPECT_EQ(r.fine_count, 2);
    EXPECT_DOUBLE_EQ(r.chip_fraction(), 12.0 / 33.0);
    // A larger chip threshold turns the chip into fines; a threshold of 2 makes the pair a chip too.
    EXPECT_DOUBLE_EQ(removed_material(f, supported, broke, measure, 4).chip_fraction(), 0.0);
    EXPECT_DOUBLE_EQ(removed_material(f, supported, broke, measure, 2).chip_fraction(), 25.0 / 33.0);
    // Had the unbonded particle lost a bond, it would count as fines: 12 / 83.
    std::vector<std::uint8_t> all_broke(11, 1);
    EXPECT_DOUBLE_EQ(removed_material(f, supported, all_broke, measure, 3).chip_fraction(), 12.0 / 83.0);
    // Nothing removed: the measure is 0, not a division by zero.
    const std::vector<std::uint8_t> all_held(11, 1);
    EXPECT_DOUBLE_EQ(removed_material(f, all_held, broke, measure, 3).chip_fraction(), 0.0);
}
