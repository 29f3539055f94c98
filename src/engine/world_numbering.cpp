// Renumbering the particles along the space-filling curve (engine/world.hpp), and with them every particle
// index the World holds.
#include "engine/world.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/permutation.hpp"
#include "neighbour/space_filling_curve.hpp"

namespace rockdem {

namespace {

/// The slot numbers 0..m-1 sorted by key(slot) (unique keys: a contact list's (i, j)).
template <typename Key>
std::vector<std::size_t> slots_sorted_by(std::size_t m, Key key) {
    std::vector<std::size_t> slot(m);
    for (std::size_t k = 0; k < m; ++k) slot[k] = k;
    std::sort(slot.begin(), slot.end(), [&](std::size_t x, std::size_t y) { return key(x) < key(y); });
    return slot;
}

}  // namespace

template <int D>
bool World<D>::renumber_along_curve() {
    last_renumber_step_ = step_;
    const Index n = particles.size();
    real r_max = 0;
    for (real r : particles.radius) r_max = std::max(r_max, r);
    // Cells of a particle diameter, as in the specimen generator: a contact's two ends are in one cell or
    // in neighbouring ones.
    const std::vector<Index> order = space_filling_curve_order<D>(particles.position, 2 * r_max);
    bool unchanged = true;
    for (Index k = 0; k < n && unchanged; ++k) unchanged = order[std::size_t(k)] == k;
    if (unchanged) return false;
    reorder_particles(order);
    return true;
}

template <int D>
void World<D>::reorder_particles(const std::vector<Index>& order) {
    const Index n = particles.size();
    std::optional<std::vector<Index>> inverse;  // checked in full before anything changes
    if (Index(order.size()) != n || !(inverse = inverse_permutation(order)))
        throw InputError("", "reorder_particles", "the order must list every particle once");
    const std::vector<Index>& new_of_old = *inverse;

    // The particles and what the World keeps per particle (the ones not yet sized stay empty).
    particles.reorder(order);
    for (std::vector<real>* a : {&inverse_mass_, &inverse_inertia_, &kinetic_energy_h_, &clearance_, &wall_clearance_})
        if (a->size() == std::size_t(n)) *a = permuted(*a, order);
    if (position_at_build_.size() == std::size_t(n)) position_at_build_ = permuted(position_at_build_, order);
    if (confining_force_.size() == std::size_t(n)) confining_force_ = permuted(confining_force_, order);

    // Particle pairs: new indices, i < j again, sorted by (i, j) again. A pair whose ends swap sees its
    // normal and its relative motion reversed: its tangential spring and its force change sign, and its
    // two torques trade places. F_n, d0 and the strengths are symmetric.
    auto renumbered = [&](Index i) { return new_of_old[std::size_t(i)]; };
    auto pair_key = [&](std::size_t slot) {
        const Index a = renumbered(contacts.i[slot]), b = renumbered(contacts.j[slot]);
        return std::pair{std::min(a, b), std::max(a, b)};
    };
    scratch_.clear();
    for (std::size_t k : slots_sorted_by(contacts.size(), pair_key)) {
        scratch_.push_back_copy(contacts, k);
        std::tie(scratch_.i.back(), scratch_.j.back()) = pair_key(k);
        // Each field by its swap rule (ContactList::fields, the models' histories): u_t turns round with i and j
        // (in 2D so does t, and the spring's length along t stays), the two torques trade places.
        if (renumbered(contacts.i[k]) > renumbered(contacts.j[k])) scratch_.swap_ends(scratch_.size() - 1);
    }
    std::swap(contacts, scratch_);
    // Wall pairs: the particle's new index, sorted by (particle, primitive) again; nothing changes side.
    auto wall_key = [&](std::size_t slot) { return std::pair{renumbered(wall_contacts.i[slot]), wall_contacts.j[slot]}; };
    wall_scratch_.clear();
    for (std::size_t k : slots_sorted_by(wall_contacts.size(), wall_key)) {
        wall_scratch_.push_back_copy(wall_contacts, k);
        wall_scratch_.i.back() = renumbered(wall_contacts.i[k]);
    }
    std::swap(wall_contacts, wall_scratch_);
    for (auto& e : broken_bonds) {
        const Index a = renumbered(e.i), b = renumbered(e.j);
        e.i = std::min(a, b), e.j = std::max(a, b);
    }
    // Per-slot scratch of the step: all zero between steps (collect_breakage_events clears what it reads).
    break_mode_.assign(contacts.size(), 0);
    break_normal_force_.assign(contacts.size(), 0);
    break_shear_force_.assign(contacts.size(), 0);
    if (pairs_as_i_start_.size() == std::size_t(n) + 1) rebuild_adjacency();
    new_index_of_old_ = std::move(*inverse);
    ++renumber_count_;
}

template <int D>
std::vector<Index> World<D>::index_of_id() const {
    return *inverse_permutation(particles.id);  // a permutation: add_particle, reorder_particles, checkpoint load
}

// The members defined here, for the two dimensions (World<2> and World<3> are instantiated in world.cpp).
template bool World<2>::renumber_along_curve();
template void World<2>::reorder_particles(const std::vector<Index>& order);
template std::vector<Index> World<2>::index_of_id() const;
template bool World<3>::renumber_along_curve();
template void World<3>::reorder_particles(const std::vector<Index>& order);
template std::vector<Index> World<3>::index_of_id() const;

}  // namespace rockdem
