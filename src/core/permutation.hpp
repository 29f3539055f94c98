// Permutations of particle numbers: the one place where an order is applied to an array and inverted.
// An order lists old numbers by new number: order[new] = old (what World::reorder_particles takes);
// its inverse maps old to new (World::renumbering()).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/vec.hpp"

namespace rockdem {

/// a in the given order: result[k] = a[order[k]].
template <typename T>
std::vector<T> permuted(const std::vector<T>& a, const std::vector<Index>& order) {
    std::vector<T> out;
    out.reserve(order.size());
    for (Index old : order) out.push_back(a[std::size_t(old)]);
    return out;
}

/// The inverse of p (inverse[p[k]] = k), or nothing when p does not hold each of 0..size-1 exactly once.
inline std::optional<std::vector<Index>> inverse_permutation(const std::vector<Index>& p) {
    const Index n = Index(p.size());
    std::vector<Index> inverse(p.size(), -1);
    for (Index k = 0; k < n; ++k) {
        const Index v = p[std::size_t(k)];
        if (v < 0 || v >= n || inverse[std::size_t(v)] >= 0) return std::nullopt;
        inverse[std::size_t(v)] = k;
    }
    return inverse;
}

}  // namespace rockdem
