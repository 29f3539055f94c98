// Particle numbering along the Z-order curve (neighbour/space_filling_curve.hpp): the code itself, and that
// the order keeps space together, which is what the threads and the caches need.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "neighbour/space_filling_curve.hpp"
#include "specimen/packing.hpp"

namespace rockdem::test {
namespace {

TEST(SpaceFillingCurve, MortonCodeInterleavesTheBits) {
    EXPECT_EQ(morton_code<2>({1u, 0u}), 1u);
    EXPECT_EQ(morton_code<2>({0u, 1u}), 2u);
    EXPECT_EQ(morton_code<2>({3u, 3u}), 15u);
    EXPECT_EQ(morton_code<2>({4u, 0u}), 16u);
    EXPECT_EQ(morton_code<3>({1u, 1u, 1u}), 7u);
    EXPECT_EQ(morton_code<3>({0u, 0u, 2u}), 32u);
    EXPECT_EQ(morton_code<3>({(1u << 21) - 1, (1u << 21) - 1, (1u << 21) - 1}), (std::uint64_t(1) << 63) - 1);
}

/// Sum of the distances between particles numbered one after the other.
template <int D>
real path_length(const std::vector<Vec<D>>& x, const std::vector<Index>& order) {
    real s = 0;
    for (std::size_t k = 1; k < order.size(); ++k) s += norm(x[std::size_t(order[k])] - x[std::size_t(order[k - 1])]);
    return s;
}

template <int D>
void expect_order_keeps_space_together(unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<real> u(0.0, 0.1);
    std::vector<Vec<D>> x(4000);
    for (auto& p : x)
        for (int k = 0; k < D; ++k) p[k] = u(rng);
    const auto order = space_filling_curve_order<D>(x, 2e-3);
    // A permutation.
    std::vector<Index> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], Index(k));
    // The path through the particles in the new order is many times shorter than in the random one
    // (measured: 2D 0.045, 3D 0.13 of it).
    std::vector<Index> identity(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) identity[k] = Index(k);
    EXPECT_LT(path_length<D>(x, order), (D == 2 ? 0.1 : 0.3) * path_length<D>(x, identity));
    // Deterministic.
    EXPECT_EQ(order, space_filling_curve_order<D>(x, 2e-3));
}

TEST(SpaceFillingCurve, OrderKeepsSpaceTogether2D) { expect_order_keeps_space_together<2>(3); }
TEST(SpaceFillingCurve, OrderKeepsSpaceTogether3D) { expect_order_keeps_space_together<3>(4); }

TEST(SpaceFillingCurve, GeneratedSpecimenIsNumberedAlongTheCurve) {
    PackingSpec<2> s;
    s.size = Vec2{{0.06, 0.06}};
    s.radius_min = 1e-3, s.radius_max = 1.5e-3;
    s.count = 500;
    s.growth_sweeps = s.relaxation_sweeps = 300;
    const Packing<2> pk = generate_packing(s);
    // Each half of the numbers (one thread's share on 2 threads) is a compact region: the two halves'
    // centres are far apart compared with the size of the specimen.
    Vec2 first{}, second{};
    const std::size_t n = pk.position.size(), half = n / 2;
    for (std::size_t k = 0; k < n; ++k) (k < half ? first : second) += pk.position[k] / real(k < half ? half : n - half);
    EXPECT_GT(norm(second - first), 0.3 * 0.06);  // measured 0.027 m; a random numbering: about 0
    std::vector<Index> identity(n);
    for (std::size_t k = 0; k < n; ++k) identity[k] = Index(k);
    EXPECT_LT(path_length<2>(pk.position, identity), 0.2 * 0.06 * real(n));  // measured 0.072; random ~0.52
}

}  // namespace
}  // namespace rockdem::test
