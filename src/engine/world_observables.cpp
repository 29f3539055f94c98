// Observables read off the World's state after a step (engine/world.hpp): energies, counts, contact points.
#include "engine/world.hpp"

#include <cmath>

namespace rockdem {

template <int D>
real World<D>::kinetic_energy() const {
    real e = 0;
    for (real k : kinetic_energy_h_) e += k;
    return e;
}

template <int D>
real World<D>::elastic_energy() const {
    real e = 0;
    for (const ContactList<D>* list : {&contacts, &wall_contacts})
        for (std::size_t k = 0; k < list->size(); ++k) {
            if (!(list->state[k] & kOtherModel)) {
                e += spring_energy<D>(interactions.by_pair_index(list->pair[k]), list->normal_force[k], list->shear_displacement[k]);
                continue;
            }
            interactions.with_model(list->pair[k], [&](auto model, const ContactParams& row, const auto& mp) {
                // the model's stored energy (walls take the brittle law only: a particle pair)
                e += decltype(model)::template energy<D>(row, mp, *list, k, particles.radius[list->i[k]],
                                                         particles.radius[list->j[k]]);
            });
        }
    return e;
}

template <int D>
long World<D>::touching_contact_count() const {
    long c = 0;
    for (std::size_t k = 0; k < contacts.size(); ++k) c += contacts.touching(k) ? 1 : 0;
    return c;
}

template <int D>
long World<D>::intact_bond_count() const {
    long c = 0;
    for (std::size_t k = 0; k < contacts.size(); ++k) c += contacts.bonded(k) ? 1 : 0;
    return c;
}

template <int D>
std::vector<int> World<D>::intact_bonds_per_particle() const {
    std::vector<int> c(std::size_t(particles.size()), 0);
    for (std::size_t k = 0; k < contacts.size(); ++k)
        if (contacts.bonded(k)) ++c[contacts.i[k]], ++c[contacts.j[k]];
    return c;
}

template <int D>
Vec<D> World<D>::contact_point(std::size_t k) const {
    const Index i = contacts.i[k], j = contacts.j[k];
    const Vec<D> d = particles.position[j] - particles.position[i];
    const real distance = norm(d);
    if (distance == 0) return particles.position[i];
    const real overlap = particles.radius[i] + particles.radius[j] - distance;
    return particles.position[i] + (particles.radius[i] - 0.5 * overlap) * (d / distance);
}

template <int D>
real World<D>::pair_mean_stress(real volume) const {
    if (!(volume > 0)) return 0.0;
    real virial = 0;  // sum of F_n d, F_n positive in tension
    for (std::size_t k = 0; k < contacts.size(); ++k) {
        if (!contacts.bonded(k)) continue;
        const Index a = contacts.i[k], b = contacts.j[k];
        const real d = norm(particles.position[b] - particles.position[a]);
        virial += interactions.by_pair_index(contacts.pair[k]).normal_stiffness * (d - contacts.bond_length[k]) * d;
    }
    std::vector<std::pair<Index, Index>> pairs;
    CellGrid<D> grid;
    grid.find_pairs(particles.position, particles.radius, 0.0, pairs);
    auto before = [&](std::size_t k, Index a, Index b) { return contacts.i[k] < a || (contacts.i[k] == a && contacts.j[k] < b); };
    for (auto [a, b] : pairs) {
        std::size_t lo = 0, hi = contacts.size();  // the list is sorted by (i, j)
        while (lo < hi) {
            const std::size_t mid = (lo + hi) / 2;
            if (before(mid, a, b)) lo = mid + 1;
            else hi = mid;
        }
        if (lo < contacts.size() && contacts.i[lo] == a && contacts.j[lo] == b && contacts.bonded(lo)) continue;
        const real d = norm(particles.position[b] - particles.position[a]);
        const real overlap = particles.radius[a] + particles.radius[b] - d;
        const ContactParams& p = interactions.get(particles.material[a], particles.material[b]);
        if (overlap > 0 && p.defined) virial -= p.normal_stiffness * overlap * d;
    }
    return -virial / (real(D) * volume);
}

// The members defined here, for the two dimensions (World<2> and World<3> are instantiated in world.cpp).
template real World<2>::kinetic_energy() const;
template real World<2>::elastic_energy() const;
template long World<2>::touching_contact_count() const;
template long World<2>::intact_bond_count() const;
template std::vector<int> World<2>::intact_bonds_per_particle() const;
template Vec<2> World<2>::contact_point(std::size_t k) const;
template real World<2>::pair_mean_stress(real volume) const;
template real World<3>::kinetic_energy() const;
template real World<3>::elastic_energy() const;
template long World<3>::touching_contact_count() const;
template long World<3>::intact_bond_count() const;
template std::vector<int> World<3>::intact_bonds_per_particle() const;
template Vec<3> World<3>::contact_point(std::size_t k) const;
template real World<3>::pair_mean_stress(real volume) const;

}  // namespace rockdem
