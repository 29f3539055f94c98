#include "core/limits.hpp"

#include <algorithm>

#include <unistd.h>

#include <fmt/format.h>

#include "core/error.hpp"

namespace rockdem {

std::uintmax_t run_memory_limit() {
    constexpr std::uintmax_t cap = std::uintmax_t(32) << 30;
    const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page_size <= 0) return cap;
    return std::min(cap, std::uintmax_t(pages) / 4 * 3 * std::uintmax_t(page_size));
}

std::uintmax_t bytes_per_particle(int dimension) { return dimension == 2 ? 1024 : 2560; }

long max_particles_in_memory(int dimension) { return long(run_memory_limit() / bytes_per_particle(dimension)); }

void check_run_memory(real particles, int dimension, const std::string& file, const std::string& key) {
    const real need = particles * real(bytes_per_particle(dimension));
    const real limit = real(run_memory_limit());
    if (!(need <= limit))
        throw InputError(file, key,
                         fmt::format("{:.3g} {} would need about {:.3g} GB of memory ({} bytes each with their bonds), "
                                     "more than the limit of {:.3g} GB (3/4 of this machine's memory, at most 32 GiB)",
                                     particles, dimension == 2 ? "discs" : "spheres", need / 1e9,
                                     bytes_per_particle(dimension), limit / 1e9));
}

}  // namespace rockdem
