#include <gtest/gtest.h>

#include "core/vec.hpp"

using namespace rockdem;

TEST(Vec, CrossProductsFollowTheRightHandRule) {
    EXPECT_DOUBLE_EQ(cross(Vec2{{1, 0}}, Vec2{{0, 1}}), 1.0);
    const Vec2 v = cross(2.0, Vec2{{1, 0}});  // w x r with w along +z
    EXPECT_DOUBLE_EQ(v[0], 0.0);
    EXPECT_DOUBLE_EQ(v[1], 2.0);
    const Vec3 z = cross(Vec3{{1, 0, 0}}, Vec3{{0, 1, 0}});
    EXPECT_DOUBLE_EQ(z[2], 1.0);
    EXPECT_DOUBLE_EQ(norm(Vec3{{3, 4, 12}}), 13.0);
}
