// The Verlet contact list (engine/world.hpp): whether it still holds after the particles and walls moved,
// its rebuild from the cell grid (the history of every pair that stays travels with it), the clearances
// that let fast lone particles keep it, and the per-particle adjacency the gather reads.
#include "engine/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/threads.hpp"

namespace rockdem {

template <int D>
void World<D>::update_neighbour_list(bool force_rebuild) {
    const Index n = particles.size();
    if (!force_rebuild) {
        real max_move2 = 0;
        bool finite = true;
        // A max and an and: exact, so the same for any thread count.
#pragma omp parallel for schedule(static) reduction(max : max_move2) reduction(&& : finite) if (n >= kMinParallelItems)
        for (Index p = 0; p < n; ++p) {
            const real d2 = norm2(particles.position[p] - position_at_build_[p]);
            finite = finite && std::isfinite(d2);
            max_move2 = std::max(max_move2, d2);
        }
        if (!finite) {
            Index bad = 0;
            while (bad < n && std::isfinite(norm2(particles.position[bad]))) ++bad;
            real stiffness = 0;
            for (Index a = 0; a < interactions.material_count(); ++a)
                for (Index b = 0; b < interactions.material_count(); ++b)
                    if (interactions.get(a, b).defined)
                        stiffness = std::max({stiffness, interactions.get(a, b).normal_stiffness,
                                              interactions.get(a, b).shear_stiffness});
            throw RunError(fmt::format(
                "step {} (t = {:.6g} s): particle {} has a non-finite position (numbered in the input's order); the "
                "run went unstable. The time step {:.4g} s is likely too large for the contact stiffness (critical "
                "estimate {:.4g} s; stiffest contact k = {:.4g} {})",
                step_, time_, bad < n ? particles.id[std::size_t(bad)] : bad, dt_, critical_time_step(), stiffness, D == 2 ? "Pa" : "N/m"));
        }
        real max_wall_move = 0;
        for (std::size_t q = 0; q < primitives.size(); ++q)
            for (int v = 0; v < 3; ++v)
                max_wall_move = std::max(max_wall_move, norm(primitives[q].vertex[v] - primitive_at_build_[q][v]));
        const real max_move = std::sqrt(max_move2);
        if (2 * max_move <= skin_ && max_move + max_wall_move <= skin_) return;  // no pair can have closed
        if (contact_list_still_valid(max_move, max_wall_move)) return;             // fast particles, but alone
    }
    ++rebuilds_;
    // Every renumber_interval steps, at a rebuild (which the particles' motion has made necessary anyway).
    if (prepared_ && settings.renumber_interval > 0 && step_ - last_renumber_step_ >= settings.renumber_interval)
        renumber_along_curve();

    // Particle pairs: the grid's candidates, merged with the old list so that each pair keeps its history;
    // intact bonds stay whatever their gap (a bond is topology).
    grid_.find_pairs(particles.position, particles.radius, skin_, candidate_pairs_);
    {
        // The slot of the old list that each slot of the new one continues, or -1 - a for candidate a (a fresh slot).
        std::size_t a = 0, b = 0;
        const auto& old = contacts;
        auto key_less = [](Index i1, Index j1, Index i2, Index j2) { return i1 < i2 || (i1 == i2 && j1 < j2); };
        slot_source_.clear();
        while (a < candidate_pairs_.size() || b < old.size()) {
            if (a == candidate_pairs_.size() ||
                (b < old.size() && key_less(old.i[b], old.j[b], candidate_pairs_[a].first, candidate_pairs_[a].second))) {
                if (old.bonded(b)) slot_source_.push_back(std::ptrdiff_t(b));
                ++b;
            } else if (b == old.size() ||
                       key_less(candidate_pairs_[a].first, candidate_pairs_[a].second, old.i[b], old.j[b])) {
                slot_source_.push_back(-1 - std::ptrdiff_t(a));
                ++a;
            } else {
                slot_source_.push_back(std::ptrdiff_t(b));
                ++a, ++b;
            }
        }
        scratch_.assemble_from(old, slot_source_);
        for (std::size_t k = 0; k < slot_source_.size(); ++k) {
            if (slot_source_[k] >= 0) continue;
            const auto [i, j] = candidate_pairs_[std::size_t(-1 - slot_source_[k])];
            const int pair = interactions.pair_index(particles.material[i], particles.material[j]);
            scratch_.i[k] = i, scratch_.j[k] = j, scratch_.pair[k] = pair, scratch_.state[k] = interactions.slot_state(pair);
        }
        std::swap(contacts, scratch_);
    }

    // Particle-wall pairs: every primitive within reach, again keeping history.
    wall_scratch_.clear();
    {
        // A bounding sphere per segment or triangle (centroid, farthest vertex): a particle farther than its
        // radius plus the skin from the sphere cannot be within reach of the primitive, so the closest point
        // is only sought for the few particles near it. Planes (unbounded) are always tested.
        const std::size_t prim_count = primitives.size();
        primitive_bound_.resize(prim_count);
        for (std::size_t q = 0; q < prim_count; ++q) {
            const auto& pr = primitives[q];
            const int nv = pr.kind == PrimitiveKind::Segment ? 2 : 3;
            Vec<D> c{};
            for (int v = 0; v < nv; ++v) c += pr.vertex[v] / real(nv);
            real bound = 0;
            for (int v = 0; v < nv; ++v) bound = std::max(bound, norm(pr.vertex[v] - c));
            primitive_bound_[q] = {c, pr.kind == PrimitiveKind::Plane ? -1.0 : bound};
        }
        std::size_t b = 0;
        const auto& old = wall_contacts;
        for (Index p = 0; p < n; ++p) {
            for (Index q = 0; q < Index(primitives.size()); ++q) {
                if (const auto& [centre, bound] = primitive_bound_[std::size_t(q)]; bound >= 0) {
                    // 1e-9 relative margin: rounding must never drop a pair the exact test below would keep
                    const real reach = (bound + particles.radius[p] + skin_) * (1 + 1e-9);
                    if (norm2(particles.position[p] - centre) > reach * reach) continue;
                }
                ClosestPoint<D> cp;
                // A segment that yields a shared vertex to its neighbour is still a candidate: the particle
                // may enter its face region before the next rebuild (the force step applies the ownership).
                if (!closest_point_on_primitive(q, particles.position[p], cp) &&
                    primitives[q].kind != PrimitiveKind::Segment)
                    continue;
                const auto& pr = primitives[q];
                if (primitive_distance(q, particles.position[p], cp) >= particles.radius[p] + skin_) continue;
                while (b < old.size() && (old.i[b] < p || (old.i[b] == p && old.j[b] < q))) ++b;
                if (b < old.size() && old.i[b] == p && old.j[b] == q)
                    wall_scratch_.push_back_copy(old, b);
                else
                    wall_scratch_.push_back(p, q, interactions.pair_index(particles.material[p], walls[pr.wall].material), 0);
            }
        }
        std::swap(wall_contacts, wall_scratch_);
    }

    position_at_build_ = particles.position;
    primitive_at_build_.resize(primitives.size());
    for (std::size_t q = 0; q < primitives.size(); ++q) primitive_at_build_[q] = primitives[q].vertex;
    rebuild_adjacency();
    compute_clearances();
    break_mode_.assign(contacts.size(), 0);
    break_normal_force_.assign(contacts.size(), 0);
    break_shear_force_.assign(contacts.size(), 0);
    if (prepared_) check_time_step_after_rebuild();
}

// A pair (i, j) that is not in the list had a gap of at least max(e_i, e_j) at the last rebuild, where
// e_i = clearance_[i] >= skin: it cannot have closed while d_i + d_j <= max(e_i, e_j), d being the distance
// each particle has moved since. A particle with d_i + max_move <= e_i is therefore safe with every other one;
// among the rest, the two largest d must not sum beyond the skin. A particle and a wall primitive not in its
// list: d_i + max_wall_move <= wall_clearance_[i]. Taken only when the plain half-skin test fails: in a cut,
// a few discs ejected at up to ~100 m/s would otherwise force a rebuild every 3 steps.
template <int D>
bool World<D>::contact_list_still_valid(real max_move, real max_wall_move) const {
    // The two largest displacements of the particles not safe on their own, per thread and then merged: the
    // two largest values of a set do not depend on how it was split, so neither does the answer.
    real first = 0, second = 0;
    bool walls_ok = true;
    auto keep = [](real d, real& a, real& b) {
        if (d > a)
            b = a, a = d;
        else if (d > b)
            b = d;
    };
    const Index n = particles.size();
#pragma omp parallel if (n >= kMinParallelItems)
    {
        real my_first = 0, my_second = 0;
        bool my_walls_ok = true;
#pragma omp for schedule(static) nowait
        for (Index p = 0; p < n; ++p) {
            const real d = norm(particles.position[p] - position_at_build_[p]);
            my_walls_ok = my_walls_ok && d + max_wall_move <= wall_clearance_[p];
            if (d + max_move > clearance_[p]) keep(d, my_first, my_second);
        }
#pragma omp critical(rockdem_list_valid)
        {
            walls_ok = walls_ok && my_walls_ok;
            keep(my_first, first, second);
            keep(my_second, first, second);
        }
    }
    return walls_ok && first + second <= skin_;
}

// The clearances of the particles fast enough that they alone would use up the skin within ~100 steps
// (the others keep the skin, which is always a valid bound): their gaps to the particles and wall primitives
// outside their own lists, searched a few cells around them (CellGrid::clearance).
template <int D>
void World<D>::compute_clearances() {
    const Index n = particles.size();
    clearance_.assign(std::size_t(n), skin_);
    wall_clearance_.assign(std::size_t(n), skin_);
    if (!(dt_ > 0)) return;
    const real fast_speed = skin_ / (200 * dt_);
    constexpr int kRings = D == 2 ? 3 : 2;  // 7 x 7 or 5 x 5 x 5 cells
#pragma omp parallel for schedule(dynamic, 64) if (n >= kMinParallelItems)
    for (Index p = 0; p < n; ++p) {
        if (norm(particles.velocity[p]) <= fast_speed) continue;
        const Vec<D>& x = particles.position[p];
        const real r = particles.radius[p];
        auto in_list = [&](Index other) {
            for (Index k = pairs_as_i_start_[p]; k < pairs_as_i_start_[p + 1]; ++k)
                if (contacts.j[std::size_t(k)] == other) return true;
            for (Index s = pairs_as_j_start_[p]; s < pairs_as_j_start_[p + 1]; ++s)
                if (contacts.i[std::size_t(pairs_as_j_[s])] == other) return true;
            return false;
        };
        clearance_[p] = std::max(skin_, grid_.clearance(x, r, p, kRings, in_list));
        real wall_gap = std::numeric_limits<real>::max();
        Index s = wall_adjacency_start_[p];
        for (Index q = 0; q < Index(primitives.size()); ++q) {
            if (s < wall_adjacency_start_[p + 1] && wall_contacts.j[std::size_t(wall_adjacency_[s])] == q) {
                ++s;  // in the list (its slots are sorted by primitive)
                continue;
            }
            ClosestPoint<D> cp;
            closest_point_on_primitive(q, x, cp);  // the geometry is what bounds the gap, whoever owns the spot
            wall_gap = std::min(wall_gap, primitive_distance(q, x, cp) - r);
        }
        wall_clearance_[p] = std::max(skin_, wall_gap);
    }
}

template <int D>
void World<D>::rebuild_adjacency() {
    const Index n = particles.size();
    const std::size_t m = contacts.size();
    pairs_as_i_start_.assign(std::size_t(n) + 1, 0);
    pairs_as_j_start_.assign(std::size_t(n) + 1, 0);
    for (std::size_t k = 0; k < m; ++k) {
        // The gather sums p's pairs in slot order as two loops (as j, then its run as i), which is that order only
        // for a list sorted by (i, j) with i < j. Every producer keeps it so; this guards the invariant.
        const Index i = contacts.i[k], j = contacts.j[k];
        if (!(i < j) || (k > 0 && !(contacts.i[k - 1] < i || (contacts.i[k - 1] == i && contacts.j[k - 1] < j))))
            throw std::logic_error(fmt::format("contact list not sorted by (i, j) with i < j at slot {}: ({}, {})", k, i, j));
        ++pairs_as_i_start_[i + 1], ++pairs_as_j_start_[j + 1];
    }
    for (Index p = 0; p < n; ++p) {
        pairs_as_i_start_[p + 1] += pairs_as_i_start_[p];
        pairs_as_j_start_[p + 1] += pairs_as_j_start_[p];
    }
    pairs_as_j_.resize(m);
    auto& fill = adjacency_fill_;
    fill.assign(pairs_as_j_start_.begin(), pairs_as_j_start_.end() - 1);
    for (std::size_t k = 0; k < m; ++k) pairs_as_j_[fill[contacts.j[k]]++] = Index(k);  // increasing k
    wall_adjacency_start_.assign(std::size_t(n) + 1, 0);
    for (std::size_t k = 0; k < wall_contacts.size(); ++k) ++wall_adjacency_start_[wall_contacts.i[k] + 1];
    for (Index p = 0; p < n; ++p) wall_adjacency_start_[p + 1] += wall_adjacency_start_[p];
    wall_adjacency_.resize(wall_contacts.size());
    for (std::size_t k = 0; k < wall_contacts.size(); ++k) wall_adjacency_[k] = Index(k);  // already sorted by particle
    wall_particles_.clear();
    for (Index p = 0; p < n; ++p)
        if (wall_adjacency_start_[p + 1] > wall_adjacency_start_[p]) wall_particles_.push_back(p);
}

template <int D>
void World<D>::check_time_step_after_rebuild() {
    const real estimate = critical_time_step();
    if (settings.auto_time_step) {
        const real wanted = settings.time_step_safety * estimate;
        if (wanted < dt_) {
            if (wanted < 0.99 * dt_)  // tell of a real change, not of every rounding-level one
                notices.push_back(fmt::format("step {}: time step reduced from {:.4g} s to {:.4g} s (more contacts)",
                                              step_, dt_, wanted));
            dt_ = wanted;
        }
    } else if (dt_ > estimate && !settings.allow_unstable_time_step) {
        static constexpr const char* kTag = "time step above the estimate";
        bool told = false;
        for (auto& s : notices) told = told || s.find(kTag) != std::string::npos;
        if (!told)
            notices.push_back(fmt::format("warning: step {}: {} {:.4g} s for the new contacts (dt = {:.4g} s)", step_,
                                          kTag, estimate, dt_));
    }
}

// The members defined here, for the two dimensions (World<2> and World<3> are instantiated in world.cpp).
template void World<2>::update_neighbour_list(bool force_rebuild);
template bool World<2>::contact_list_still_valid(real max_move, real max_wall_move) const;
template void World<2>::compute_clearances();
template void World<2>::rebuild_adjacency();
template void World<2>::check_time_step_after_rebuild();
template void World<3>::update_neighbour_list(bool force_rebuild);
template bool World<3>::contact_list_still_valid(real max_move, real max_wall_move) const;
template void World<3>::compute_clearances();
template void World<3>::rebuild_adjacency();
template void World<3>::check_time_step_after_rebuild();

}  // namespace rockdem
