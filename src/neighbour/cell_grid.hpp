// Neighbour search on a uniform cell grid (binning by counting sort): all pairs closer than the sum of
// their radii plus a Verlet skin, in O(N). The grid is dense over the particles' bounding box, or hashed
// into ~2N buckets when that box is mostly empty (particles flung far away), so the cost stays O(N). The World keeps these candidate pairs as its contact list and
// rebuilds them only when some particle has moved more than half the skin.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/vec.hpp"

namespace rockdem {

template <int D>
class CellGrid {
public:
    /// Candidate pairs (i < j) with |x_j - x_i| < r_i + r_j + skin, sorted by (i, j).
    void find_pairs(const std::vector<Vec<D>>& position, const std::vector<real>& radius, real skin,
                    std::vector<std::pair<Index, Index>>& pairs);

private:
    std::vector<Index> cell_start_, particle_cell_, fill_, row_start_;
    std::vector<Index> sorted_id_;             ///< particle numbers in bucket order
    std::vector<std::uint64_t> sorted_key_;    ///< their cell keys (the coordinates, kCoordBits each)
    std::vector<Vec<D>> sorted_position_;
    std::vector<real> sorted_radius_;
    std::vector<std::pair<Index, Index>> unsorted_;
    std::array<long, D> dims_{};
    bool hashed_ = false;
    int hash_bits_ = 0;
};

/// The O(N^2) reference search the grid is tested against.
template <int D>
void brute_force_pairs(const std::vector<Vec<D>>& position, const std::vector<real>& radius, real skin,
                       std::vector<std::pair<Index, Index>>& pairs);

}  // namespace rockdem
