// Neighbour search on a uniform cell grid (binning by counting sort): all pairs closer than the sum of
// their radii plus a Verlet skin, in O(N). The World keeps these candidate pairs as its contact list and
// rebuilds them only when some particle has moved more than half the skin.
#pragma once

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
    std::vector<Index> cell_start_, cell_particles_, particle_cell_;
    std::vector<Index> row_;
};

/// The O(N^2) reference search the grid is tested against.
template <int D>
void brute_force_pairs(const std::vector<Vec<D>>& position, const std::vector<real>& radius, real skin,
                       std::vector<std::pair<Index, Index>>& pairs);

}  // namespace rockdem
