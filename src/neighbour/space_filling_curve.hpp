// Particle numbering along a space-filling curve (Morton / Z-order of cells about a particle wide). Particles
// with close numbers are then close in space, so that the contact list, which is sorted by particle number,
// walks the particle arrays nearly in order (cache locality), and each thread's contiguous share of the
// particles is a compact region whose contacts mostly join particles of that same share (without this, a
// randomly numbered specimen makes every thread read the positions the other one has just written, and two
// threads run slower than one). The specimen generator numbers its particles this way.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "core/vec.hpp"

namespace rockdem {

/// Bits per axis of a cell coordinate in the Morton code.
template <int D>
inline constexpr int kMortonBits = D == 2 ? 31 : 21;

/// Interleave the low bits of the cell coordinates q (Morton code): bit b of axis k goes to bit D*b + k.
template <int D>
inline std::uint64_t morton_code(const std::array<std::uint32_t, D>& q) {
    constexpr int kBits = kMortonBits<D>;
    std::uint64_t code = 0;
    for (int b = 0; b < kBits; ++b)
        for (int k = 0; k < D; ++k) code |= std::uint64_t((q[std::size_t(k)] >> b) & 1u) << (D * b + k);
    return code;
}

/// The permutation that sorts the points along the Z-order curve of a grid of the given cell size over their
/// bounding box: order[new number] = old number. Points in one cell keep their relative order, so the result
/// depends on the points only (deterministic).
template <int D>
std::vector<Index> space_filling_curve_order(const std::vector<Vec<D>>& x, real cell) {
    const std::size_t n = x.size();
    std::vector<Index> order(n);
    std::iota(order.begin(), order.end(), Index(0));
    if (n < 2 || !(cell > 0)) return order;
    Vec<D> lo;
    for (int k = 0; k < D; ++k) lo[k] = std::numeric_limits<real>::max();
    for (const auto& p : x)
        for (int k = 0; k < D; ++k) lo[k] = std::min(lo[k], p[k]);
    constexpr std::uint32_t kMax = (1u << kMortonBits<D>) - 1;  // farther cells share the border cell
    std::vector<std::uint64_t> key(n);
    for (std::size_t p = 0; p < n; ++p) {
        std::array<std::uint32_t, D> q{};
        for (int k = 0; k < D; ++k) {
            const real c = std::floor((x[p][k] - lo[k]) / cell);
            q[std::size_t(k)] = c >= real(kMax) ? kMax : std::uint32_t(std::max(real(0), c));
        }
        key[p] = morton_code<D>(q);
    }
    std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return key[std::size_t(a)] < key[std::size_t(b)]; });
    return order;
}

}  // namespace rockdem
