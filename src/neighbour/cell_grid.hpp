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

    /// After find_pairs, for the particle `self` at x (radius r) of that search: a lower bound on its gap
    /// |x_j - x| - r - r_j to every other particle j for which `skip(j)` is false. The cells within `rings`
    /// cells of x's cell are searched: the smallest gap found there, or rings * cell - r - r_max (no particle
    /// beyond those cells can be closer), whichever is smaller. The World uses it to let a particle flying
    /// alone go many steps without a rebuild (see World::update_neighbour_list).
    template <class Skip>
    real clearance(const Vec<D>& x, real r, Index self, int rings, Skip skip) const;

private:
    std::array<long, D> cell_of(const Vec<D>& x) const;           ///< cell coordinates of a point
    static std::uint64_t cell_key(const std::array<long, D>& q);   ///< the coordinates packed, kCoordBits each
    long bucket_of(const std::array<long, D>& q) const;            ///< linear index (dense) or hash of the key

    std::vector<Index> cell_start_, particle_cell_, fill_, row_start_;
    std::vector<Index> sorted_id_;             ///< particle numbers in bucket order
    std::vector<std::uint64_t> sorted_key_;    ///< their cell keys (the coordinates, kCoordBits each)
    std::vector<Vec<D>> sorted_position_;
    std::vector<real> sorted_radius_;
    std::vector<std::pair<Index, Index>> unsorted_;
    std::array<long, D> dims_{};
    bool hashed_ = false;
    int hash_bits_ = 0;
    Vec<D> lo_{};           ///< corner of the grid (lowest particle coordinates at the last search)
    real cell_ = 0, inv_cell_ = 0, max_radius_ = 0;
};

template <int D>
template <class Skip>
real CellGrid<D>::clearance(const Vec<D>& x, real r, Index self, int rings, Skip skip) const {
    real gap = rings * cell_ - r - max_radius_;  // any particle outside the searched block is farther
    if (sorted_id_.empty()) return gap;
    const std::array<long, D> base = cell_of(x);
    std::array<long, D> o{};
    for (int k = 0; k < D; ++k) o[k] = -rings;
    while (true) {
        std::array<long, D> q{};
        bool inside = true;
        for (int k = 0; k < D; ++k) {
            q[k] = base[k] + o[k];
            inside = inside && q[k] >= 0 && q[k] < dims_[k];
        }
        if (inside) {
            // Every particle of the bucket: in a hashed table other cells' particles too, which can only
            // lower the bound.
            const long id = bucket_of(q);
            for (std::size_t t = std::size_t(cell_start_[std::size_t(id)]); t < std::size_t(cell_start_[std::size_t(id) + 1]); ++t) {
                const Index j = sorted_id_[t];
                if (j == self || skip(j)) continue;
                gap = std::min(gap, norm(sorted_position_[t] - x) - r - sorted_radius_[t]);
            }
        }
        int k = 0;  // next offset of the block, odometer order
        while (k < D && ++o[std::size_t(k)] > rings) o[std::size_t(k++)] = -rings;
        if (k == D) break;
    }
    return gap;
}

/// The O(N^2) reference search the grid is tested against.
template <int D>
void brute_force_pairs(const std::vector<Vec<D>>& position, const std::vector<real>& radius, real skin,
                       std::vector<std::pair<Index, Index>>& pairs);

}  // namespace rockdem
