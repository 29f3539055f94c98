// Deterministic, seeded dense packings for the benchmarks (a stand-in until the real random packing
// generator of issue 4 exists).
//
// WHAT IT IS: sequential deposition under gravity with rolling ("drop and roll", the Visscher-Bolsterli
// algorithm, Nature 239 (1972) 504; Jullien & Meakin). Particles are taken one at a time with a radius
// drawn uniformly from [r_min, r_max], dropped from above at a random horizontal position, and moved
// purely geometrically (no dynamics, no overlap ever): fall vertically to the first contact, roll on that
// particle downhill to the next contact, roll on two particles (3D) to the next, and stop where the
// particle is statically supported by non-negative contact forces (2 supports in 2D, 3 in 3D) or by the
// floor. Every contact made is exact (gap ~1e-16 m), so each new particle brings 2 (2D) or 3 (3D)
// touching contacts: the coordination of the settled packing is close to 4 (2D) and 6 (3D), less at the
// free top and on the floor. The box is periodic horizontally during the deposition (x in 2D, x and y in
// 3D), so there are no side-wall effects; the result is then used as a NON-periodic block (pairs across
// the period are simply not neighbours any more). A drop that would come to rest with its top above
// `height` is discarded, and the deposition stops after `max_consecutive_rejects` discards in a row.
//
// Solid fractions (see docs/performance.md, "The cases"): about 0.80-0.82 in 2D and 0.57-0.58 in 3D; loose in 3D
// compared with a compacted specimen (0.62-0.64), but bonded by construction.
//
// Vertical axis: y in 2D, z in 3D. 2D centres are stored with z = 0.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec.hpp"

namespace rockdem::bench {

struct PackingSpec {
    int dim = 2;                  ///< 2: discs in the x-y plane (vertical y); 3: spheres (vertical z)
    real r_min = 1.0e-3;          ///< [m]
    real r_max = 1.5e-3;          ///< [m]
    real width = 0.109;           ///< horizontal period: x in 2D, x and y in 3D [m]
    real height = 0.109;          ///< no particle top above this [m]; the floor is at 0
    std::uint64_t seed = 1;
    long max_consecutive_rejects = 300;
};

struct Packing {
    int dim = 2;
    std::vector<Vec3> centre;     ///< 2D: z = 0
    std::vector<real> radius;
    real width = 0, height = 0;
    long drops = 0;               ///< particles dropped
    long rejected_high = 0;       ///< discarded: would rest above `height`
    long rejected_stuck = 0;      ///< discarded: the roll did not settle within the move limit
    long odd_rests = 0;           ///< accepted on a marginal support test (numerically degenerate)
    double build_seconds = 0;
};

Packing deposit(const PackingSpec& spec);

struct PackingStats {
    long n = 0;
    real solid_fraction = 0;      ///< particle area (2D) / volume (3D) over width^(D-1) x (top - bottom)
    real bottom = 0, top = 0;     ///< extremes along the vertical axis (min of x_v - r, max of x_v + r) [m]
    long pairs_within_tolerance = 0;  ///< pairs with gap <= tolerance: the bonds the benchmark installs
    real bonds_per_particle = 0;  ///< 2 x pairs / n (the bonded coordination)
    real max_overlap = 0;         ///< largest r_i + r_j - |x_j - x_i| over all pairs (should be ~0) [m]
    real rattler_fraction = 0;    ///< particles with fewer than 2 such pairs
};

/// Statistics of the packing as a non-periodic block (the benchmark's specimen).
PackingStats packing_stats(const Packing& p, real gap_tolerance);

}  // namespace rockdem::bench
