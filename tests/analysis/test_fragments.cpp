// Fragments are the connected components of the intact bond graph.
#include <gtest/gtest.h>

#include "analysis/fragments.hpp"

using namespace rockdem;

TEST(Fragments, ConnectedComponentsOfIntactBondsOnly) {
    ContactList<2> c;
    auto bond = [&](Index i, Index j, bool intact) {
        c.push_back(i, j, 0);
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
