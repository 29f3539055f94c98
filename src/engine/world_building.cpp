// Building the model: materials, particles, walls and tools, and the bonds of a specimen (engine/world.hpp).
#include "engine/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "core/error.hpp"

namespace rockdem {

template <int D>
Index World<D>::add_material(Material m) {
    if (find_material(m.name) >= 0) throw InputError("", "materials", "material '" + m.name + "' is defined twice");
    const Index old_count = Index(materials.size());
    materials.push_back(std::move(m));
    interactions.add_material();
    return old_count;
}

template <int D>
Index World<D>::find_material(const std::string& name) const {
    for (std::size_t k = 0; k < materials.size(); ++k)
        if (materials[k].name == name) return Index(k);
    return -1;
}

template <int D>
Index World<D>::add_particle(const ParticleSpec<D>& spec) {
    if (!(spec.radius > 0)) throw InputError("", "particles.radius", fmt::format("radius {} must be > 0 m", spec.radius));
    if (spec.material < 0 || spec.material >= Index(materials.size()))
        throw InputError("", "particles.material", fmt::format("material index {} is not defined", spec.material));
    real mass = 0, inertia = 0;
    disc_or_sphere_mass<D>(materials[spec.material].density, spec.radius, settings.thickness, mass, inertia);
    auto& p = particles;
    p.position.push_back(spec.position);
    p.initial_position.push_back(spec.position);
    p.velocity.push_back(spec.constraint == Constraint::Fixed || spec.constraint == Constraint::Pinned ? Vec<D>{} : spec.velocity);
    p.angular_velocity.push_back(spec.constraint == Constraint::Fixed ? zero_spin<D>() : spec.angular_velocity);
    if constexpr (D == 2)
        p.orientation.push_back(0.0);
    else
        p.orientation.push_back({1.0, 0.0, 0.0, 0.0});
    p.radius.push_back(spec.radius);
    p.mass.push_back(mass);
    p.inertia.push_back(inertia);
    p.material.push_back(spec.material);
    p.constraint.push_back(spec.constraint);
    p.rotation_locked.push_back(spec.rotation_locked ? 1 : 0);
    p.prescribed_velocity.push_back(spec.velocity);
    p.force.push_back({});
    p.torque.push_back(zero_spin<D>());
    p.id.push_back(p.size() - 1);
    prepared_ = false;
    return p.size() - 1;
}

template <int D>
Index World<D>::add_wall(Wall<D> wall, std::vector<WallPrimitive<D>> prims, bool closed) {
    const Index id = Index(walls.size());
    wall.first_primitive = Index(primitives.size());
    wall.primitive_count = Index(prims.size());
    for (auto& pr : prims) {
        pr.wall = id;
        if (pr.kind == PrimitiveKind::Plane) pr.normal = pr.normal / norm(pr.normal);
        primitives.push_back(pr);
    }
    if constexpr (D == 2) {
        bool all_segments = !prims.empty();
        for (auto& pr : prims) all_segments = all_segments && pr.kind == PrimitiveKind::Segment;
        if (all_segments) link_polyline(primitives, wall.first_primitive, wall.primitive_count, closed);
    } else {
        (void)closed;
    }
    walls.push_back(std::move(wall));
    prepared_ = false;
    return id;
}

template <int D>
Index World<D>::add_plane(const std::string& name, const Vec<D>& point, const Vec<D>& normal, Index material) {
    WallPrimitive<D> pr;
    pr.kind = PrimitiveKind::Plane;
    pr.vertex[0] = point;
    pr.normal = normal;
    Wall<D> w;
    w.name = name;
    w.material = material;
    w.centre = point;
    return add_wall(std::move(w), {pr});
}

template <int D>
Index World<D>::add_polyline(const std::string& name, const std::vector<Vec<D>>& points, bool closed,
                             Index material) {
    std::vector<WallPrimitive<D>> prims;
    const std::size_t n = points.size();
    const std::size_t segments = closed ? n : n - 1;
    Vec<D> centre{};
    for (auto& q : points) centre += q / real(n);
    for (std::size_t k = 0; k < segments; ++k) {
        WallPrimitive<D> s;
        s.kind = PrimitiveKind::Segment;
        s.vertex[0] = points[k];
        s.vertex[1] = points[(k + 1) % n];
        prims.push_back(s);
    }
    Wall<D> w;
    w.name = name;
    w.material = material;
    w.centre = centre;
    return add_wall(std::move(w), std::move(prims), closed);
}

template <int D>
long World<D>::bond_touching_pairs(real gap_tolerance, real interaction_range) {
    std::vector<std::pair<Index, Index>> pairs;
    CellGrid<D> grid;
    // d <= gamma (r_i + r_j) is a gap of at most (gamma - 1)(r_i + r_j) <= (gamma - 1) 2 r_max.
    const real r_max = particles.size() > 0 ? *std::max_element(particles.radius.begin(), particles.radius.end()) : 0;
    const real search_gap = interaction_range > 1 ? std::max(gap_tolerance, (interaction_range - 1) * 2 * r_max) : gap_tolerance;
    grid.find_pairs(particles.position, particles.radius, search_gap, pairs);
    // The grid's pairs come sorted by (i, j), like the contact list: keep the bondable ones, in that order.
    std::size_t kept = 0;
    for (auto [a, b] : pairs) {
        const int pair = interactions.pair_index(particles.material[a], particles.material[b]);
        if (!interactions.by_pair_index(pair).defined) continue;
        bool bonds = false;  // the pair's model makes bonds (the brittle law: it has a bond strength)
        interactions.with_model(pair, [&](auto model, const ContactParams& row, const auto& mp) { bonds = decltype(model)::bonds(row, mp); });
        if (!bonds) continue;
        const real gap = norm(particles.position[b] - particles.position[a]) - particles.radius[a] - particles.radius[b];
        const real reach = interaction_range > 1
                               ? std::max(gap_tolerance, (interaction_range - 1) * (particles.radius[a] + particles.radius[b]))
                               : gap_tolerance;
        if (gap > reach) continue;
        pairs[kept++] = {a, b};
    }
    pairs.resize(kept);
    return bond_pairs(pairs);
}

template <int D>
long World<D>::bond_pairs(const std::vector<std::pair<Index, Index>>& sorted_pairs) {
    const Index n = particles.size();
    for (std::size_t q = 0; q < sorted_pairs.size(); ++q) {
        const auto [a, b] = sorted_pairs[q];
        if (a < 0 || a >= b || b >= n)
            throw InputError("", "bonds", fmt::format("cannot bond particles {} and {} (pairs need 0 <= i < j <= {})", a, b, n - 1));
        if (q > 0 && !(sorted_pairs[q - 1] < sorted_pairs[q]))
            throw InputError("", "bonds", fmt::format("the pairs must be sorted by (i, j) and distinct: [{}, {}] follows [{}, {}]",
                                                      a, b, sorted_pairs[q - 1].first, sorted_pairs[q - 1].second));
    }
    if (sorted_pairs.empty()) return 0;
    // Merge the pairs into the contact list (sorted by (i, j) too) in one pass.
    ContactList<D> merged;
    merged.reserve(contacts.size() + sorted_pairs.size());
    std::size_t k = 0;
    auto before = [](Index i1, Index j1, Index i2, Index j2) { return i1 < i2 || (i1 == i2 && j1 < j2); };
    for (auto [a, b] : sorted_pairs) {
        while (k < contacts.size() && before(contacts.i[k], contacts.j[k], a, b)) merged.push_back_copy(contacts, k++);
        if (k < contacts.size() && contacts.i[k] == a && contacts.j[k] == b) {
            merged.push_back_copy(contacts, k++);
            merged.state.back() |= kBonded | kFresh;
        } else {
            const int pair = interactions.pair_index(particles.material[a], particles.material[b]);
            merged.push_back(a, b, pair, interactions.slot_state(pair));
            merged.state.back() |= kBonded | kFresh;
        }
        merged.bond_length.back() = norm(particles.position[b] - particles.position[a]);
        merged.shear_displacement.back() = Tangential<D>{};
    }
    while (k < contacts.size()) merged.push_back_copy(contacts, k++);
    contacts = std::move(merged);
    prepared_ = false;
    return long(sorted_pairs.size());
}

template <int D>
void World<D>::add_bond(Index a, Index b) {
    if (a == b || a < 0 || b < 0 || a >= particles.size() || b >= particles.size())
        throw InputError("", "bonds", fmt::format("cannot bond particles {} and {}", a, b));
    bond_pairs({{std::min(a, b), std::max(a, b)}});
}

// The members defined here, for the two dimensions (World<2> and World<3> are instantiated in world.cpp).
template Index World<2>::add_material(Material m);
template Index World<2>::find_material(const std::string& name) const;
template Index World<2>::add_particle(const ParticleSpec<2>& spec);
template Index World<2>::add_wall(Wall<2> wall, std::vector<WallPrimitive<2>> prims, bool closed);
template Index World<2>::add_plane(const std::string& name, const Vec<2>& point, const Vec<2>& normal, Index material);
template Index World<2>::add_polyline(const std::string& name, const std::vector<Vec<2>>& points, bool closed, Index material);
template long World<2>::bond_touching_pairs(real gap_tolerance, real interaction_range);
template long World<2>::bond_pairs(const std::vector<std::pair<Index, Index>>& sorted_pairs);
template void World<2>::add_bond(Index a, Index b);
template Index World<3>::add_material(Material m);
template Index World<3>::find_material(const std::string& name) const;
template Index World<3>::add_particle(const ParticleSpec<3>& spec);
template Index World<3>::add_wall(Wall<3> wall, std::vector<WallPrimitive<3>> prims, bool closed);
template Index World<3>::add_plane(const std::string& name, const Vec<3>& point, const Vec<3>& normal, Index material);
template Index World<3>::add_polyline(const std::string& name, const std::vector<Vec<3>>& points, bool closed, Index material);
template long World<3>::bond_touching_pairs(real gap_tolerance, real interaction_range);
template long World<3>::bond_pairs(const std::vector<std::pair<Index, Index>>& sorted_pairs);
template void World<3>::add_bond(Index a, Index b);

}  // namespace rockdem
