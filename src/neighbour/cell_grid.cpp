#include "neighbour/cell_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace rockdem {

template <int D>
void CellGrid<D>::find_pairs(const std::vector<Vec<D>>& position, const std::vector<real>& radius, real skin,
                             std::vector<std::pair<Index, Index>>& pairs) {
    pairs.clear();
    const Index n = Index(position.size());
    if (n < 2) return;

    Vec<D> lo, hi;
    for (int k = 0; k < D; ++k) lo[k] = std::numeric_limits<real>::max(), hi[k] = -lo[k];
    real max_radius = 0;
    for (Index p = 0; p < n; ++p) {
        for (int k = 0; k < D; ++k) lo[k] = std::min(lo[k], position[p][k]), hi[k] = std::max(hi[k], position[p][k]);
        max_radius = std::max(max_radius, radius[p]);
    }
    // A cell at least as wide as the largest possible pair distance, so that neighbours are in adjacent cells;
    // widened if the bounding box would need more than ~2 cells per particle (scattered particles).
    real cell = std::max(2 * max_radius + skin, std::numeric_limits<real>::min());
    std::array<long, D> dims{};
    for (;;) {
        double total = 1;
        for (int k = 0; k < D; ++k) {
            dims[k] = long(std::floor((hi[k] - lo[k]) / cell)) + 1;
            total *= double(dims[k]);
        }
        if (total <= 2.0 * n + 64) break;
        cell *= 1.5;
    }
    long cell_count = 1;
    for (int k = 0; k < D; ++k) cell_count *= dims[k];

    auto cell_coord = [&](const Vec<D>& x, int k) {
        return std::min(dims[k] - 1, long((x[k] - lo[k]) / cell));
    };
    particle_cell_.resize(n);
    cell_start_.assign(std::size_t(cell_count) + 1, 0);
    for (Index p = 0; p < n; ++p) {
        long id = 0;
        for (int k = D - 1; k >= 0; --k) id = id * dims[k] + cell_coord(position[p], k);
        particle_cell_[p] = Index(id);
        ++cell_start_[std::size_t(id) + 1];
    }
    for (long c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_particles_.resize(n);
    {
        std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
        for (Index p = 0; p < n; ++p) cell_particles_[fill[particle_cell_[p]]++] = p;
    }

    for (Index p = 0; p < n; ++p) {
        row_.clear();
        std::array<long, D> base{};
        for (int k = 0; k < D; ++k) base[k] = cell_coord(position[p], k);
        const int neighbours = D == 2 ? 9 : 27;
        for (int m = 0; m < neighbours; ++m) {
            std::array<long, D> q{};
            int mm = m;
            bool inside = true;
            for (int k = 0; k < D; ++k) {
                q[k] = base[k] + (mm % 3) - 1;
                mm /= 3;
                inside = inside && q[k] >= 0 && q[k] < dims[k];
            }
            if (!inside) continue;
            long id = 0;
            for (int k = D - 1; k >= 0; --k) id = id * dims[k] + q[k];
            for (Index s = cell_start_[id]; s < cell_start_[id + 1]; ++s) {
                const Index o = cell_particles_[s];
                if (o <= p) continue;
                const real reach = radius[p] + radius[o] + skin;
                if (norm2(position[o] - position[p]) < reach * reach) row_.push_back(o);
            }
        }
        std::sort(row_.begin(), row_.end());
        for (Index o : row_) pairs.emplace_back(p, o);
    }
}

template <int D>
void brute_force_pairs(const std::vector<Vec<D>>& position, const std::vector<real>& radius, real skin,
                       std::vector<std::pair<Index, Index>>& pairs) {
    pairs.clear();
    const Index n = Index(position.size());
    for (Index p = 0; p < n; ++p)
        for (Index o = p + 1; o < n; ++o) {
            const real reach = radius[p] + radius[o] + skin;
            if (norm2(position[o] - position[p]) < reach * reach) pairs.emplace_back(p, o);
        }
}

template class CellGrid<2>;
template class CellGrid<3>;
template void brute_force_pairs<2>(const std::vector<Vec<2>>&, const std::vector<real>&, real,
                                   std::vector<std::pair<Index, Index>>&);
template void brute_force_pairs<3>(const std::vector<Vec<3>>&, const std::vector<real>&, real,
                                   std::vector<std::pair<Index, Index>>&);

}  // namespace rockdem
