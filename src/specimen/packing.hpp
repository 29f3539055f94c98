// Specimen generation: a dense random packing of discs (2D) or spheres (3D) with radii uniform in
// [r_min, r_max], in a box, a circle (2D) or a cylinder (3D, axis z), deterministic for a given seed.
//
// Method (geometric compaction, in the spirit of radius expansion, PFC's material genesis, done without
// dynamics): place the particles at random with shrunk radii, then grow all radii together to their drawn
// size while repeatedly projecting overlapping pairs apart (each pair moves apart by half its overlap, a
// Jacobi sweep) and clamping particles inside the domain. Growth is slow enough that the assembly stays
// near mechanical equilibrium; a final relaxation removes what overlap it can. Above random close packing
// (2D ~0.84-0.86 for r_max/r_min = 1.5) the packing jams and keeps small overlaps, spread evenly; the
// statistics report them. Bonds installed on the result are stress-free (d0 = current distance), so the
// overlaps carry no pre-stress.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace rockdem {

enum class SpecimenShape : std::uint8_t { Box, Cylinder };  ///< 2D: rectangle or circle; 3D: box or z-cylinder

template <int D>
struct PackingSpec {
    SpecimenShape shape = SpecimenShape::Box;
    Vec<D> size{};            ///< box: edge lengths [m]; cylinder: size[0] = diameter, (3D) size[2] = height
    Vec<D> origin{};          ///< box: lower corner; cylinder: centre of the base (2D: centre) [m]
    real radius_min = 0;      ///< [m]
    real radius_max = 0;      ///< [m]
    long count = 0;           ///< number of particles; 0: derive it from solid_fraction
    real solid_fraction = 0;  ///< target sum of particle areas/volumes over the domain's, used when count == 0
    std::uint64_t seed = 1;
    long growth_sweeps = 3000;      ///< Jacobi sweeps while the radii grow
    long relaxation_sweeps = 3000;  ///< sweeps at the final size
};

template <int D>
struct PackingStats {
    long count = 0;
    real solid_fraction = 0;       ///< sum of particle areas (volumes) / domain area (volume), overlaps counted
    real mean_overlap = 0;         ///< mean overlap of overlapping pairs / mean radius
    real max_overlap = 0;          ///< largest overlap / the smaller radius of its pair
    long overlapping_pairs = 0;
    real seconds = 0;              ///< wall time of the generation
};

template <int D>
struct Packing {
    std::vector<Vec<D>> position;
    std::vector<real> radius;
    PackingStats<D> stats;
};

/// Throws InputError (key "specimen....") for impossible requests: r_min > r_max, a domain smaller than a
/// particle, a count or fraction that cannot fit (solid fraction above 0.95 in 2D, 0.75 in 3D).
template <int D>
Packing<D> generate_packing(const PackingSpec<D>& spec);

/// Area (2D) or volume (3D) of the specimen domain.
template <int D>
real domain_measure(const PackingSpec<D>& spec);

}  // namespace rockdem
