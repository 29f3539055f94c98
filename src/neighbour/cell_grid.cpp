#include "neighbour/cell_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace rockdem {

namespace {

// Cell coordinates are clamped to [0, kMaxCoord]: clamping is monotone and moves two coordinates closer, never
// apart, so two particles within one cell width still land in the same or adjacent cells (the search stays
// exact); only particles flung absurdly far share the border cells.
constexpr long kCoordBits = 21;
constexpr long kMaxCoord = (1L << kCoordBits) - 1;

}  // namespace

template <int D>
std::array<long, D> CellGrid<D>::cell_of(const Vec<D>& x) const {
    std::array<long, D> q{};
    for (int k = 0; k < D; ++k) q[k] = std::clamp(long((x[k] - lo_[k]) * inv_cell_), 0L, dims_[k] - 1);
    return q;
}

template <int D>
std::uint64_t CellGrid<D>::cell_key(const std::array<long, D>& q) {
    std::uint64_t key = 0;
    for (int k = D - 1; k >= 0; --k) key = (key << kCoordBits) | std::uint64_t(q[k]);
    return key;
}

template <int D>
long CellGrid<D>::bucket_of(const std::array<long, D>& q) const {
    if (!hashed_) {
        long id = 0;
        for (int k = D - 1; k >= 0; --k) id = id * dims_[k] + q[k];
        return id;
    }
    return long((cell_key(q) * 0x9E3779B97F4A7C15ULL) >> (64 - hash_bits_));
}

template <int D>
void CellGrid<D>::find_pairs(const std::vector<Vec<D>>& position, const std::vector<real>& radius, real skin,
                             std::vector<std::pair<Index, Index>>& pairs) {
    pairs.clear();
    const Index n = Index(position.size());
    if (n < 2) {
        sorted_id_.clear();  // clearance() then sees no particle
        return;
    }

    Vec<D> lo, hi;
    for (int k = 0; k < D; ++k) lo[k] = std::numeric_limits<real>::max(), hi[k] = -lo[k];
    real max_radius = 0;
    for (Index p = 0; p < n; ++p) {
        for (int k = 0; k < D; ++k) lo[k] = std::min(lo[k], position[p][k]), hi[k] = std::max(hi[k], position[p][k]);
        max_radius = std::max(max_radius, radius[p]);
    }
    // A cell at least as wide as the largest possible pair distance, so that neighbours are in adjacent cells.
    const real cell = std::max(2 * max_radius + skin, std::numeric_limits<real>::min());
    const real inv_cell = 1.0 / cell;
    // Dense grid (cell id = linear index) when the bounding box needs at most ~2 cells per particle; otherwise
    // (a few particles flung far from the rest) the cells are hashed into a table of ~2N buckets, so that the
    // cell stays small and the search O(N) whatever the spread. Two cells may then share a bucket: the
    // distance test below is exact, and duplicates are removed per row.
    double total = 1;
    for (int k = 0; k < D; ++k) {
        dims_[k] = std::min(kMaxCoord, long(std::floor((hi[k] - lo[k]) * inv_cell))) + 1;
        total *= double(dims_[k]);
    }
    hashed_ = total > 2.0 * n + 64;
    long bucket_count = 1;
    if (hashed_) {
        hash_bits_ = 6;
        while ((1L << hash_bits_) < 2L * n) ++hash_bits_;
        bucket_count = 1L << hash_bits_;
    } else {
        for (int k = 0; k < D; ++k) bucket_count *= dims_[k];
    }
    lo_ = lo, cell_ = cell, inv_cell_ = inv_cell, max_radius_ = max_radius;  // for cell_of and clearance()

    // Counting sort of the particles by bucket (ascending particle number inside a bucket), into contiguous
    // copies of what the search reads: particle number, cell key, position, radius.
    particle_cell_.resize(std::size_t(n));
    cell_start_.assign(std::size_t(bucket_count) + 1, 0);
    for (Index p = 0; p < n; ++p) {
        const long id = bucket_of(cell_of(position[std::size_t(p)]));
        particle_cell_[std::size_t(p)] = Index(id);
        ++cell_start_[std::size_t(id) + 1];
    }
    for (long c = 0; c < bucket_count; ++c) cell_start_[std::size_t(c) + 1] += cell_start_[std::size_t(c)];
    sorted_id_.resize(std::size_t(n)), sorted_key_.resize(std::size_t(n));
    sorted_position_.resize(std::size_t(n)), sorted_radius_.resize(std::size_t(n));
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (Index p = 0; p < n; ++p) {
        const std::size_t t = std::size_t(fill_[std::size_t(particle_cell_[std::size_t(p)])]++);
        sorted_id_[t] = p, sorted_key_[t] = cell_key(cell_of(position[std::size_t(p)]));
        sorted_position_[t] = position[std::size_t(p)], sorted_radius_[t] = radius[std::size_t(p)];
    }

    // Each pair once: a particle meets the later particles of its own cell and all particles of the "forward"
    // half of the adjacent cells (4 of 8 in 2D, 13 of 26 in 3D). In a hashed table a bucket may hold other
    // cells too: only the particles whose cell key is the wanted one are taken.
    constexpr int kForward = D == 2 ? 4 : 13;
    std::array<std::array<long, D>, kForward> forward{};
    {
        int f = 0;
        const int all = D == 2 ? 9 : 27;
        for (int m = 0; m < all; ++m) {
            std::array<long, D> o{};
            int mm = m;
            for (int k = 0; k < D; ++k) o[k] = (mm % 3) - 1, mm /= 3;
            bool later = false;  // lexicographically after (0, 0, 0), the highest axis first
            for (int k = D - 1; k >= 0; --k)
                if (o[k] != 0) {
                    later = o[k] > 0;
                    break;
                }
            if (later) forward[std::size_t(f++)] = o;
        }
    }
    const bool hashed = hashed_;
    // The search is split over the threads in contiguous ranges of the sorted particles, each thread into a
    // buffer of its own (kept between calls); the pairs are then put in (i, j) order, which does not depend on
    // how the work was split: the list is the same for any thread count.
    auto search = [&](std::size_t s_begin, std::size_t s_end, std::vector<std::pair<Index, Index>>& out) {
        out.clear();
        auto test = [&](std::size_t s, std::size_t t, const Vec<D>& xs, real rs) {
            const real reach = rs + sorted_radius_[t] + skin;
            if (norm2(sorted_position_[t] - xs) < reach * reach) {
                const Index a = sorted_id_[s], b = sorted_id_[t];
                out.emplace_back(std::min(a, b), std::max(a, b));
            }
        };
        for (std::size_t s = s_begin; s < s_end; ++s) {
            const Vec<D> xs = sorted_position_[s];
            const real rs = sorted_radius_[s];
            const std::uint64_t key = sorted_key_[s];
            std::array<long, D> base{};
            for (int k = 0; k < D; ++k) base[k] = long((key >> (kCoordBits * k)) & std::uint64_t(kMaxCoord));
            {  // own cell: the later particles of it
                const long id = bucket_of(base);
                for (std::size_t t = s + 1; t < std::size_t(cell_start_[std::size_t(id) + 1]); ++t)
                    if (!hashed || sorted_key_[t] == key) test(s, t, xs, rs);
            }
            for (const auto& o : forward) {
                std::array<long, D> q{};
                bool inside = true;
                for (int k = 0; k < D; ++k) {
                    q[k] = base[k] + o[k];
                    inside = inside && q[k] >= 0 && q[k] < dims_[k];
                }
                if (!inside) continue;
                const long id = bucket_of(q);
                const std::uint64_t want = cell_key(q);
                for (std::size_t t = std::size_t(cell_start_[std::size_t(id)]); t < std::size_t(cell_start_[std::size_t(id) + 1]); ++t)
                    if (!hashed || sorted_key_[t] == want) test(s, t, xs, rs);
            }
        }
    };
    constexpr int kMaxParts = 64;
    std::array<std::vector<std::pair<Index, Index>>*, kMaxParts> part{};
    int parts = 1;
    part[0] = &unsorted_;
#ifdef _OPENMP
    if (n >= 1024 && omp_get_max_threads() > 1 && !omp_in_parallel()) {
#pragma omp parallel
        {
            static thread_local std::vector<std::pair<Index, Index>> own;  // reused: no allocation once warm
            const int threads = std::min(omp_get_num_threads(), kMaxParts), me = omp_get_thread_num();
            if (me < threads) {
                const std::size_t chunk = (std::size_t(n) + std::size_t(threads) - 1) / std::size_t(threads);
                const std::size_t b0 = std::min(std::size_t(n), std::size_t(me) * chunk);
                std::vector<std::pair<Index, Index>>& out = me == 0 ? unsorted_ : own;
                search(b0, std::min(std::size_t(n), b0 + chunk), out);
                part[std::size_t(me)] = &out;
            }
#pragma omp single
            parts = threads;
        }
    } else
#endif
        search(0, std::size_t(n), unsorted_);

    // Sorted by (i, j): counting sort by i, then each (short) row by j.
    row_start_.assign(std::size_t(n) + 1, 0);
    std::size_t total_pairs = 0;
    for (int t = 0; t < parts; ++t) {
        total_pairs += part[std::size_t(t)]->size();
        for (const auto& pr : *part[std::size_t(t)]) ++row_start_[std::size_t(pr.first) + 1];
    }
    for (Index p = 0; p < n; ++p) row_start_[std::size_t(p) + 1] += row_start_[std::size_t(p)];
    pairs.resize(total_pairs);
    fill_.assign(row_start_.begin(), row_start_.end() - 1);
    for (int t = 0; t < parts; ++t)
        for (const auto& pr : *part[std::size_t(t)]) pairs[std::size_t(fill_[std::size_t(pr.first)]++)] = pr;
    for (Index p = 0; p < n; ++p) {
        auto first = pairs.begin() + row_start_[std::size_t(p)], last = pairs.begin() + row_start_[std::size_t(p) + 1];
        for (auto it = first + (first != last ? 1 : 0); it < last; ++it)  // insertion sort: rows hold a few pairs
            for (auto jt = it; jt > first && (jt - 1)->second > jt->second; --jt) std::iter_swap(jt - 1, jt);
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
