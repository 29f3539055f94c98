// Sanity limits on what a scenario may ask for, shared by the readers (scenario, CSV, STL) and the specimen
// generator; docs/scenario_format.md ("Limits") states them.
#pragma once

#include <cstdint>
#include <string>

#include "core/vec.hpp"

namespace rockdem {

/// Sanity limit on every coordinate, length, size and velocity component read [m, m/s]: far beyond any rock
/// specimen, and small enough that differences and squares of positions cannot overflow (the neighbour grid
/// spans the bounding box of the particles).
inline constexpr real kMaxMagnitude = 1e9;

/// The most particles a specimen may hold (specimen.count, or the count a solid fraction implies).
inline constexpr long kMaxSpecimenCount = 50'000'000;

/// The memory a run may plan for [bytes]: the smaller of 3/4 of the physical memory (sysconf) and 32 GiB. The
/// fixed cap makes a scenario refused or accepted alike on every machine with more than 43 GB.
std::uintmax_t run_memory_limit();

/// Upper estimate of a run's memory per particle [bytes], with its share of bonds and contacts: 1 KiB per
/// disc, 2.5 KiB per sphere. Measured on lattices bonded at their highest coordination: 865 B per disc (1M
/// discs, 3 bonds each) and 2.1 KiB per sphere (131k spheres, 5.8 bonds each).
std::uintmax_t bytes_per_particle(int dimension);

/// The most particles that fit in run_memory_limit().
long max_particles_in_memory(int dimension);

/// Throws InputError(file, key, ...) giving the estimate and the limit when `particles` (a real, as a count
/// may be computed beyond any integer) would need more than run_memory_limit(). Call it before allocating.
void check_run_memory(real particles, int dimension, const std::string& file, const std::string& key);

}  // namespace rockdem
