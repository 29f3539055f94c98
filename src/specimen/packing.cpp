#include "specimen/packing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/limits.hpp"
#include "core/random.hpp"
#include "neighbour/cell_grid.hpp"
#include "neighbour/space_filling_curve.hpp"

namespace rockdem {

namespace {

template <int D>
real particle_measure(real r) {
    return D == 2 ? std::numbers::pi * r * r : 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

/// Mean of r^D for r uniform in [a, b]: area (volume) of the mean particle / (pi or 4/3 pi).
template <int D>
real mean_measure(real a, real b) {
    if (b - a < 1e-15 * b) return particle_measure<D>(a);
    const real mean_power = (std::pow(b, D + 1) - std::pow(a, D + 1)) / ((D + 1) * (b - a));
    return (D == 2 ? std::numbers::pi : 4.0 / 3.0 * std::numbers::pi) * mean_power;
}

/// Keep a particle of radius r inside the domain.
template <int D>
void clamp_inside(const PackingSpec<D>& s, Vec<D>& x, real r) {
    if (s.shape == SpecimenShape::Box) {
        for (int k = 0; k < D; ++k) x[k] = std::clamp(x[k], s.origin[k] + r, s.origin[k] + s.size[k] - r);
        return;
    }
    const real limit = 0.5 * s.size[0] - r;
    const real dx = x[0] - s.origin[0], dy = x[1] - s.origin[1];
    const real rho = std::sqrt(dx * dx + dy * dy);
    if (rho > limit) {
        x[0] = s.origin[0] + dx * (limit / rho);
        x[1] = s.origin[1] + dy * (limit / rho);
    }
    if constexpr (D == 3) x[2] = std::clamp(x[2], s.origin[2] + r, s.origin[2] + s.size[2] - r);
}

template <int D>
Vec<D> random_point_inside(const PackingSpec<D>& s, real r, Random& rng) {
    Vec<D> x;
    if (s.shape == SpecimenShape::Box) {
        for (int k = 0; k < D; ++k) x[k] = rng.uniform(s.origin[k] + r, s.origin[k] + s.size[k] - r);
        return x;
    }
    const real limit = 0.5 * s.size[0] - r;
    for (;;) {  // rejection sampling in the disc
        const real u = rng.uniform(-1, 1), v = rng.uniform(-1, 1);
        if (u * u + v * v > 1) continue;
        x[0] = s.origin[0] + u * limit;
        x[1] = s.origin[1] + v * limit;
        break;
    }
    if constexpr (D == 3) x[2] = rng.uniform(s.origin[2] + r, s.origin[2] + s.size[2] - r);
    return x;
}

}  // namespace

template <int D>
real domain_measure(const PackingSpec<D>& s) {
    if (s.shape == SpecimenShape::Box) {
        real m = 1;
        for (int k = 0; k < D; ++k) m *= s.size[k];
        return m;
    }
    const real area = std::numbers::pi * 0.25 * s.size[0] * s.size[0];
    if constexpr (D == 3) return area * s.size[2];
    return area;
}

template <int D>
Packing<D> generate_packing(const PackingSpec<D>& s) {
    const auto start = std::chrono::steady_clock::now();
    if (!(s.radius_min > 0)) throw InputError("", "specimen.radius_min", fmt::format("{:g} m must be > 0", s.radius_min));
    if (!(s.radius_max >= s.radius_min))
        throw InputError("", "specimen.radius_max",
                         fmt::format("r_max = {:g} m is smaller than r_min = {:g} m", s.radius_max, s.radius_min));
    const int extent_dims = s.shape == SpecimenShape::Box ? D : (D == 3 ? 2 : 1);
    for (int k = 0; k < D; ++k) {
        const bool used = s.shape == SpecimenShape::Box || k == 0 || (D == 3 && k == 2);
        if (used && !(s.size[k] > 2 * s.radius_max))
            throw InputError("", "specimen.size",
                             fmt::format("the specimen ({:g} m) is too small for particles of radius {:g} m", s.size[k], s.radius_max));
    }
    (void)extent_dims;
    const real domain = domain_measure(s);
    const real max_fraction = D == 2 ? 0.95 : 0.75;
    long n = s.count;
    if (n <= 0) {
        if (!(s.solid_fraction > 0 && s.solid_fraction <= max_fraction))
            throw InputError("", "specimen.solid_fraction",
                             fmt::format("{:g} is outside (0, {:g}] (give specimen.count or a reachable solid fraction)",
                                         s.solid_fraction, max_fraction));
        // The count, as a real first: a large domain of small particles may need more than a long can hold.
        const real wanted = s.solid_fraction * domain / mean_measure<D>(s.radius_min, s.radius_max);
        if (!(wanted <= real(kMaxSpecimenCount)))
            throw InputError("", "specimen.solid_fraction",
                             fmt::format("{:g} of the specimen's {:g} m{} needs about {:.3g} particles, more than the limit of "
                                         "{} (use a smaller specimen or larger radii)",
                                         s.solid_fraction, domain, D == 2 ? "^2" : "^3", wanted, kMaxSpecimenCount));
        n = long(std::lround(wanted));
        if (n < 1) n = 1;
    }
    check_run_memory(real(n), D, "", s.count > 0 ? "specimen.count" : "specimen.solid_fraction");
    Random rng(s.seed);
    Packing<D> pk;
    pk.radius.resize(std::size_t(n));
    real total = 0;
    for (auto& r : pk.radius) {
        r = rng.uniform(s.radius_min, s.radius_max);
        total += particle_measure<D>(r);
    }
    const real fraction = total / domain;
    if (fraction > max_fraction)
        throw InputError("", "specimen.count",
                         fmt::format("{} particles fill {:.3f} of the specimen: more than the {:.2f} that can be reached", n,
                                     fraction, max_fraction));

    // Start at a loose solid fraction of 0.3 (radii scaled by s0) and grow the radii linearly in volume.
    const real start_fraction = std::min(0.3, 0.5 * fraction);
    const real s0 = std::pow(start_fraction / fraction, 1.0 / D);
    pk.position.resize(std::size_t(n));
    for (long p = 0; p < n; ++p) pk.position[p] = random_point_inside(s, s0 * pk.radius[p], rng);

    // Compaction: the radii grow in stages; after each, FIRE (fast inertial relaxation, Bitzek et al. 2006)
    // minimises the overlap energy sum(1/2 overlap^2) of particle pairs and of the domain boundary.
    std::vector<real> current(pk.radius);
    std::vector<Vec<D>> force(static_cast<std::size_t>(n)), velocity(static_cast<std::size_t>(n)), at_build;
    std::vector<std::pair<Index, Index>> pairs;
    CellGrid<D> grid;
    const real skin = 0.3 * s.radius_min;
    const real force_tolerance = 1e-5 * s.radius_min;
    auto compute_forces = [&]() {
        real max_move2 = 0;
        for (long p = 0; p < n && !at_build.empty(); ++p) max_move2 = std::max(max_move2, norm2(pk.position[p] - at_build[p]));
        if (at_build.empty() || 4 * max_move2 > skin * skin) {
            grid.find_pairs(pk.position, current, skin, pairs);
            at_build = pk.position;
        }
        std::fill(force.begin(), force.end(), Vec<D>{});
        for (auto [i, j] : pairs) {
            const Vec<D> d = pk.position[j] - pk.position[i];
            const real dist = norm(d);
            const real overlap = current[i] + current[j] - dist;
            if (overlap <= 0) continue;
            Vec<D> nrm{};
            if (dist > 0)
                nrm = d / dist;
            else
                nrm[0] = 1;
            force[i] -= overlap * nrm;
            force[j] += overlap * nrm;
        }
        for (long p = 0; p < n; ++p) {  // the boundary pushes back like a particle would
            Vec<D> inside = pk.position[p];
            clamp_inside(s, inside, current[p]);
            force[p] += inside - pk.position[p];
        }
    };
    const long stages = 12;
    const long sweeps_per_stage = std::max<long>(50, s.growth_sweeps / stages);
    for (long stage = 1; stage <= stages + 1; ++stage) {
        const real grow = std::min<real>(1.0, real(stage) / real(stages));
        const real scale = std::pow(std::pow(s0, D) + (1 - std::pow(s0, D)) * grow, 1.0 / D);
        for (long p = 0; p < n; ++p) current[p] = scale * pk.radius[p];
        const long budget = stage > stages ? s.relaxation_sweeps : sweeps_per_stage;
        // FIRE, unit masses and unit stiffness: dt in units of sqrt(m/k).
        real dt = 0.05, alpha = 0.1;
        long positive_steps = 0;
        std::fill(velocity.begin(), velocity.end(), Vec<D>{});
        for (long it = 0; it < budget; ++it) {
            compute_forces();
            real power = 0, v2 = 0, f2 = 0, max_f2 = 0;
            for (long p = 0; p < n; ++p) {
                power += dot(force[p], velocity[p]);
                v2 += norm2(velocity[p]);
                const real fp2 = norm2(force[p]);
                f2 += fp2;
                max_f2 = std::max(max_f2, fp2);
            }
            if (max_f2 < force_tolerance * force_tolerance) break;
            if (power > 0) {
                const real mix = f2 > 0 ? alpha * std::sqrt(v2 / f2) : 0.0;
                for (long p = 0; p < n; ++p) velocity[p] = (1 - alpha) * velocity[p] + mix * force[p];
                if (++positive_steps > 5) dt = std::min(dt * 1.1, 0.3), alpha *= 0.99;
            } else {
                std::fill(velocity.begin(), velocity.end(), Vec<D>{});
                dt *= 0.5;
                alpha = 0.1;
                positive_steps = 0;
            }
            for (long p = 0; p < n; ++p) {
                velocity[p] += dt * force[p];
                pk.position[p] += dt * velocity[p];
            }
        }
    }
    // No final clamp: particles at the boundary may stand out by about one overlap (the soft boundary).

    // Numbered along a space-filling curve (cells one particle wide), for locality in the run.
    {
        const std::vector<Index> order = space_filling_curve_order<D>(pk.position, 2 * s.radius_max);
        std::vector<Vec<D>> position(static_cast<std::size_t>(n));
        std::vector<real> radius(static_cast<std::size_t>(n));
        for (long p = 0; p < n; ++p)
            position[std::size_t(p)] = pk.position[std::size_t(order[std::size_t(p)])],
            radius[std::size_t(p)] = pk.radius[std::size_t(order[std::size_t(p)])];
        pk.position = std::move(position), pk.radius = std::move(radius);
    }

    // Statistics at the final size.
    grid.find_pairs(pk.position, pk.radius, 0.0, pairs);
    real overlap_sum = 0, mean_r = 0;
    for (real r : pk.radius) mean_r += r / real(n);
    for (auto [i, j] : pairs) {
        const real overlap = pk.radius[i] + pk.radius[j] - norm(pk.position[j] - pk.position[i]);
        if (overlap <= 0) continue;
        ++pk.stats.overlapping_pairs;
        overlap_sum += overlap;
        pk.stats.max_overlap = std::max(pk.stats.max_overlap, overlap / std::min(pk.radius[i], pk.radius[j]));
    }
    pk.stats.count = n;
    pk.stats.solid_fraction = fraction;
    pk.stats.mean_overlap = pk.stats.overlapping_pairs ? overlap_sum / real(pk.stats.overlapping_pairs) / mean_r : 0.0;
    pk.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return pk;
}

template Packing<2> generate_packing<2>(const PackingSpec<2>&);
template Packing<3> generate_packing<3>(const PackingSpec<3>&);
template real domain_measure<2>(const PackingSpec<2>&);
template real domain_measure<3>(const PackingSpec<3>&);

}  // namespace rockdem
