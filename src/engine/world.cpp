#include "engine/world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/permutation.hpp"
#include "engine/integration.hpp"
#include "engine/simd_lanes.hpp"
#include "engine/time_step.hpp"
#include "neighbour/space_filling_curve.hpp"

namespace rockdem {

namespace {

// Below this many items a loop runs on the calling thread: for small worlds the cost of starting a parallel
// region (several per step, and far more when the cores are oversubscribed) exceeds the work. The result
// does not depend on it (each item is computed and stored independently, in a fixed order).
[[maybe_unused]] constexpr long kMinParallelItems = 1024;

// Software prefetch distance (no effect on the results): the pair loop fetches the rows of the second particle of
// the pair this many slots ahead (the 3D gather's distance is in engine/integration.hpp). Their addresses are known
// early but scattered, which the hardware prefetcher cannot follow.
constexpr long kPrefetchPairs = 16;

template <int D>
Spin<D> zero() {
    return Spin<D>{};
}

/// The slot numbers 0..m-1 sorted by key(slot) (unique keys: a contact list's (i, j)).
template <typename Key>
std::vector<std::size_t> slots_sorted_by(std::size_t m, Key key) {
    std::vector<std::size_t> slot(m);
    for (std::size_t k = 0; k < m; ++k) slot[k] = k;
    std::sort(slot.begin(), slot.end(), [&](std::size_t x, std::size_t y) { return key(x) < key(y); });
    return slot;
}

}  // namespace

// ======================================================================================================
// Building the model
// ======================================================================================================

template <int D>
Index World<D>::add_material(Material m) {
    if (find_material(m.name) >= 0) throw InputError("", "materials", "material '" + m.name + "' is defined twice");
    const Index old_count = Index(materials.size());
    InteractionTable old = interactions;
    materials.push_back(std::move(m));
    interactions.resize(Index(materials.size()));
    for (Index a = 0; a < old_count; ++a)
        for (Index b = 0; b < old_count; ++b)
            if (old.get(a, b).defined) interactions.set(a, b, old.get(a, b));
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
    p.angular_velocity.push_back(spec.constraint == Constraint::Fixed ? zero<D>() : spec.angular_velocity);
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
    p.torque.push_back(zero<D>());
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
        const ContactParams& p = interactions.get(particles.material[a], particles.material[b]);
        if (!p.defined || (p.bond_tensile_strength <= 0 && p.bond_shear_strength <= 0)) continue;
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
            merged.push_back(a, b, interactions.pair_index(particles.material[a], particles.material[b]));
            merged.state.back() = kBonded | kFresh;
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

template <int D>
void World<D>::add_bond(Index a, Index b) {
    if (a == b || a < 0 || b < 0 || a >= particles.size() || b >= particles.size())
        throw InputError("", "bonds", fmt::format("cannot bond particles {} and {}", a, b));
    bond_pairs({{std::min(a, b), std::max(a, b)}});
}

// ======================================================================================================
// Preparing the run
// ======================================================================================================

template <int D>
void World<D>::prepare() {
    // Not prepared until this succeeds: a refused time step must not survive in dt_ for a later step(),
    // and the rebuild below must not judge the old dt_ against the new contacts.
    prepared_ = false;
    if (particles.size() == 0) throw InputError("", "particles", "the model has no particles");
    if constexpr (D == 2)
        if (!(settings.thickness > 0))
            throw InputError("", "simulation.thickness", fmt::format("{} must be > 0 m", settings.thickness));
    // Every material pair that can meet needs contact parameters.
    std::set<Index> used;
    for (Index m : particles.material) used.insert(m);
    std::set<Index> others = used;
    for (auto& w : walls) others.insert(w.material);
    for (Index a : used)
        for (Index b : others)
            if (!interactions.get(a, b).defined)
                throw InputError("", "interactions",
                                 fmt::format("no contact parameters for materials '{}' and '{}'", materials[a].name,
                                             materials[b].name));
    // A wall must not start with a particle centre behind or on it.
    for (Index p = 0; p < particles.size(); ++p)
        for (Index q = 0; q < Index(primitives.size()); ++q) {
            ClosestPoint<D> cp;
            if (!closest_point_on_primitive(q, particles.position[p], cp)) continue;
            const auto& pr = primitives[q];
            const real distance = primitive_distance(q, particles.position[p], cp);
            if (distance <= 0.0 || (pr.kind == PrimitiveKind::Plane && distance < 0.5 * particles.radius[p]))
                throw InputError("", "walls." + walls[pr.wall].name,
                                 fmt::format("particle {} starts inside the wall (centre {:.4g} m from it, radius "
                                             "{:.4g} m)",
                                             particles.id[std::size_t(p)], distance, particles.radius[p]));
        }

    real min_radius = std::numeric_limits<real>::max();
    for (real r : particles.radius) min_radius = std::min(min_radius, r);
    skin_ = settings.neighbour_skin > 0 ? settings.neighbour_skin : 0.1 * min_radius;
    kinetic_energy_h_.assign(std::size_t(particles.size()), 0.0);
    compute_inverse_masses();
    update_neighbour_list(true);

    reset_time_step();
    prepared_ = true;
}

template <int D>
void World<D>::reset_time_step() {
    const real estimate = critical_time_step();
    real dt = 0;
    if (settings.auto_time_step) {
        if (!(settings.time_step_safety > 0 && settings.time_step_safety <= 1))
            throw InputError("", "simulation.time_step_safety",
                             fmt::format("{} is outside (0, 1]", settings.time_step_safety));
        if (!std::isfinite(estimate)) {
            // Only free particles have a mass that the step must resolve (walls and kinematic particles none).
            const bool none_free = std::none_of(particles.constraint.begin(), particles.constraint.end(),
                                                [](Constraint c) { return c == Constraint::Free; });
            throw InputError("", "simulation.time_step",
                             none_free ? fmt::format("\"auto\" estimates the step from the particles free to move, and none "
                                                     "of the {} is: each is \"fixed\" or has a prescribed \"velocity\" "
                                                     "(constraint); free one, or give time_step in s",
                                                     particles.size())
                                       : std::string("\"auto\" needs contact stiffnesses > 0 to estimate the step"));
        }
        dt = settings.time_step_safety * estimate;
    } else {
        if (!(settings.time_step > 0))
            throw InputError("", "simulation.time_step", fmt::format("{} s must be > 0", settings.time_step));
        dt = settings.time_step;
        if (dt > estimate) {
            const std::string msg = fmt::format(
                "{:.4g} s is above the critical time step estimate {:.4g} s (Eqs. 10-11, from the contact "
                "mass-spring pairs); use a smaller step or \"auto\"",
                dt, estimate);
            if (!settings.allow_unstable_time_step) throw InputError("", "simulation.time_step", msg);
            notices.push_back("warning: simulation.time_step " + msg + " (forced by allow_unstable_time_step)");
        }
    }
    dt_ = dt;
}

template <int D>
void World<D>::set_constraint(Index p, Constraint c) {
    particles.constraint[std::size_t(p)] = c;
    if (c == Constraint::Fixed || c == Constraint::Pinned) particles.velocity[std::size_t(p)] = Vec<D>{};
    if (c == Constraint::Fixed) particles.angular_velocity[std::size_t(p)] = zero<D>();
    compute_inverse_masses();
}

template <int D>
real World<D>::critical_time_step() const {
    const Index n = particles.size();
    // Buffers kept between calls (this runs at every neighbour-list rebuild, inside the step).
    auto& side = time_step_side_;
    auto& z = time_step_z_;
    side.assign(std::size_t(n), PairSide{});
    z.assign(std::size_t(n), 0);
    for (std::size_t k = 0; k < contacts.size(); ++k) ++z[contacts.i[k]], ++z[contacts.j[k]];
    for (std::size_t k = 0; k < wall_contacts.size(); ++k) ++z[wall_contacts.i[k]];
    for (Index p = 0; p < n; ++p) {
        const Constraint c = particles.constraint[p];
        if (c == Constraint::Fixed || c == Constraint::PrescribedVelocity) continue;  // kinematic: infinite mass
        const real zp = std::max(1, z[p]);
        if (c == Constraint::Free) side[p].contacts_per_mass = zp / particles.mass[p];  // pinned: no translation
        if (!particles.rotation_locked[p])
            side[p].contacts_per_inertia = zp * particles.radius[p] * particles.radius[p] / particles.inertia[p];
    }
    real w2 = 0;
    for (std::size_t k = 0; k < contacts.size(); ++k) {
        const ContactParams& p = interactions.by_pair_index(contacts.pair[k]);
        const Index i = contacts.i[k], j = contacts.j[k];
        PairSide a = side[i], b = side[j];
        if (contacts.bonded(k)) {
            // A bond across a gap has its contact point mid-gap, so its lever arms are r + gap/2, not r: the
            // tangential-rotational frequency grows with the arm squared.
            const real half_gap =
                0.5 * (norm(particles.position[j] - particles.position[i]) - particles.radius[i] - particles.radius[j]);
            if (half_gap > 0) {
                const real si = 1 + half_gap / particles.radius[i], sj = 1 + half_gap / particles.radius[j];
                a.contacts_per_inertia *= si * si;
                b.contacts_per_inertia *= sj * sj;
            }
        }
        w2 = std::max(w2, pair_frequency_squared(p.normal_stiffness, p.shear_stiffness, a, b));
    }
    for (std::size_t k = 0; k < wall_contacts.size(); ++k) {
        const ContactParams& p = interactions.by_pair_index(wall_contacts.pair[k]);
        w2 = std::max(w2, pair_frequency_squared(p.normal_stiffness, p.shear_stiffness, side[wall_contacts.i[k]], {}));
    }
    // A particle with no neighbour yet may still hit something: bound it as one contact with the stiffest
    // partner its material has.
    for (Index p = 0; p < n; ++p) {
        if (z[p] > 0) continue;
        real kn = 0, kt = 0;
        for (Index m = 0; m < Index(materials.size()); ++m) {
            const auto& c = interactions.get(particles.material[p], m);
            if (c.defined) kn = std::max(kn, c.normal_stiffness), kt = std::max(kt, c.shear_stiffness);
        }
        w2 = std::max(w2, pair_frequency_squared(kn, kt, side[p], {}));
    }
    return critical_time_step_from(w2);
}

// ======================================================================================================
// The time step
// ======================================================================================================

template <int D>
void World<D>::step() {
    if (!prepared_) prepare();
    begin_step();                  // zero the resultants of this step
    update_neighbour_list();       // only when something moved more than half the Verlet skin
    compute_contact_forces();      // Eqs. (12)-(14), each pair into its own slot
    compute_wall_contact_forces(); // the same law between particles and walls/tools
    collect_breakage_events();     // the crack log, in contact order
    gather_forces_per_wall();      // reaction on each wall or tool: the measured force
    apply_confining_pressure();    // on the exposed surface, found at each rebuild (0 Pa: nothing)
    gather_and_integrate();        // per particle: sum the slots in a fixed order, gravity, damping (15)-(16),
                                   // then central differences (4)-(9)
    move_walls();                  // prescribed wall and tool motion
    time_ += dt_;
    ++step_;
}

template <int D>
void World<D>::begin_step() {
    breaks_this_step_ = 0;
}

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
    scratch_.clear();
    {
        std::size_t a = 0, b = 0;
        const auto& old = contacts;
        auto key_less = [](Index i1, Index j1, Index i2, Index j2) { return i1 < i2 || (i1 == i2 && j1 < j2); };
        while (a < candidate_pairs_.size() || b < old.size()) {
            if (a == candidate_pairs_.size() ||
                (b < old.size() && key_less(old.i[b], old.j[b], candidate_pairs_[a].first, candidate_pairs_[a].second))) {
                if (old.bonded(b)) scratch_.push_back_copy(old, b);
                ++b;
            } else if (b == old.size() ||
                       key_less(candidate_pairs_[a].first, candidate_pairs_[a].second, old.i[b], old.j[b])) {
                const auto [i, j] = candidate_pairs_[a];
                scratch_.push_back(i, j, interactions.pair_index(particles.material[i], particles.material[j]));
                ++a;
            } else {
                scratch_.push_back_copy(old, b);
                ++a, ++b;
            }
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
                    wall_scratch_.push_back(p, q,
                                            interactions.pair_index(particles.material[p], walls[pr.wall].material));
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

// 1/m and 1/I, once: the integration multiplies by them, as a division by m would (Vec / s is
// Vec * (1 / s)), so the bits are those of dividing in every step. A pinned particle integrates as a free
// one with 1/m = 0: no force accelerates its centre, so its velocity stays 0 and its position exactly where it
// is, while it turns by Eqs. (7)-(8).
template <int D>
void World<D>::compute_inverse_masses() {
    const std::size_t n = std::size_t(particles.size());
    inverse_mass_.resize(n), inverse_inertia_.resize(n);
    for (std::size_t p = 0; p < n; ++p) {
        inverse_mass_[p] = particles.constraint[p] == Constraint::Pinned ? 0.0 : 1.0 / particles.mass[p];
        inverse_inertia_[p] = 1.0 / particles.inertia[p];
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
        if (renumbered(contacts.i[k]) > renumbered(contacts.j[k])) {
            // u_t turns round with i and j; in 2D so does t, and the spring's length along t stays.
            if constexpr (D == 3) scratch_.shear_displacement.back() = -1.0 * scratch_.shear_displacement.back();
            scratch_.load.back() = scratch_.load.back().swapped();
        }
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

template <int D>
real World<D>::primitive_distance(Index q, const Vec<D>& x, const ClosestPoint<D>& cp) const {
    const auto& pr = primitives[q];
    return pr.kind == PrimitiveKind::Plane ? dot(x - pr.vertex[0], pr.normal) : norm(cp.point - x);
}

template <int D>
bool World<D>::closest_point_on_primitive(Index q, const Vec<D>& x, ClosestPoint<D>& cp) const {
    const auto& pr = primitives[q];
    switch (pr.kind) {
        case PrimitiveKind::Plane:
            cp = {x - dot(x - pr.vertex[0], pr.normal) * pr.normal, Feature::Face};
            return true;
        case PrimitiveKind::Segment: {
            cp = closest_point_on_segment<D>(x, pr.vertex[0], pr.vertex[1]);
            if constexpr (D == 2) {
                // A vertex shared by two segments is met once: by the segment whose face region holds the
                // particle if there is one, otherwise by the lower-numbered of the two segments.
                if (cp.feature != Feature::Face) {
                    const Index other = pr.neighbour[cp.feature == Feature::Vertex0 ? 0 : 1];
                    if (other >= 0) {
                        const auto& o = primitives[other];
                        if (closest_point_on_segment<D>(x, o.vertex[0], o.vertex[1]).feature == Feature::Face) return false;
                        if (other < q) return false;
                    }
                }
            }
            return true;
        }
        case PrimitiveKind::Triangle:
            if constexpr (D == 3) {
                cp = closest_point_on_triangle(x, pr.vertex[0], pr.vertex[1], pr.vertex[2]);
                return true;
            }
            return false;
    }
    return false;
}

template <int D>
PairArrays<D> World<D>::pair_arrays() {
    return {particles.position.data(), particles.velocity.data(), particles.angular_velocity.data(),
            particles.radius.data(), contacts.i.data(), contacts.j.data(), contacts.pair.data(),
            contacts.bond_length.data(), contacts.bond_strength_factor.data(), contacts.state.data(),
            contacts.shear_displacement.data(), contacts.normal_force.data(), contacts.load.data(),
            break_mode_.data(), break_normal_force_.data(), break_shear_force_.data(), &interactions.by_pair_index(0),
            dt_, long(contacts.size())};
}

template <int D>
long World<D>::compute_pair_forces(const PairArrays<D>& arrays, std::size_t begin, std::size_t end) {
    // A local copy: the caller's may be changed by any store of a state byte (a char may alias anything).
    const auto [x, v, w, r, first, second, pair, bond_length, strength_factor, state, spring, normal_force, load,
                break_mode, break_normal_force, break_shear_force, params, dt, slots] = arrays;
    const std::size_t count = std::size_t(slots);
    long breaks = 0;
    for (std::size_t k = begin; k < end; ++k) {
        if (k + kPrefetchPairs < count) {  // the second particle of a pair further on: its rows lie anywhere
            const Index ahead = second[k + kPrefetchPairs];
            __builtin_prefetch(&x[ahead]), __builtin_prefetch(&v[ahead]), __builtin_prefetch(&w[ahead]);
        }
        const Index i = first[k], j = second[k];
        const Vec<D> d = x[j] - x[i];
        const real distance = norm(d);
        // A pair bonded while overlapping (a packing denser than its discs allow) keeps its installation
        // distance d0 as the touching distance after the bond breaks, so that the packing's overlaps never
        // turn into pre-stress, bonded or broken.
        const real d0 = bond_length[k];
        const real contact_distance = d0 > 0 ? std::min(r[i] + r[j], d0) : r[i] + r[j];
        const bool may_touch = (state[k] & kBonded) || distance < contact_distance;
        if (!may_touch || distance == 0) {  // apart and unbonded: no force, no spring (ContactList::separate)
            state[k] = std::uint8_t(state[k] & ~(kTouching | kFresh));
            spring[k] = Tangential<D>{};
            normal_force[k] = 0;
            load[k] = PairLoad<D>{};
            continue;
        }
        const Vec<D> normal = d / distance;
        // The contact point, the middle of the overlap (or of the gap of a stretched bond), lies on the line of
        // centres at x_i + a_i n = x_j - a_j n: the lever lengths a_i, a_j are all the law and the torques need.
        const real overlap = r[i] + r[j] - distance;  // geometric overlap (negative: a gap)
        const real lever_i = r[i] - 0.5 * overlap, lever_j = r[j] - 0.5 * overlap;  // centres to the point, along n
        // The spring's increment: the tangential part of the relative velocity of j with respect to i at the
        // contact point, over the last step (v^(n-1/2)), times dt. The arms are a_i n and -a_j n, so the spins
        // add w_j x (-a_j n) - w_i x (a_i n) = -(a_i w_i + a_j w_j) x n, already in the contact plane.
        const Spin<D> lever_spin = lever_i * w[i] + lever_j * w[j];
        const Tangential<D> increment =
            (tangential_part(v[j] - v[i], normal) - spin_cross_normal(lever_spin, normal)) * dt;
        const ContactGeometry<D> g{normal, distance, contact_distance, increment};
        const ContactResponse<D> res = elastic_brittle_contact(params[pair[k]], g, d0, spring[k],
                                                              state[k], real(strength_factor[k]));
        normal_force[k] = res.normal_force;
        // Both lever arms lie along n, so the torques are the lever lengths times n x F: in 2D that is F_T (n x t
        // = 1), in 3D one cross product (a record of one cache line).
        if constexpr (D == 2)
            load[k] = {res.force_on_i, {lever_i * res.shear_force, lever_j * res.shear_force}};
        else
            load[k] = {res.force_on_i, cross(normal, res.force_on_i), {lever_i, lever_j}};
        if (res.broke != BreakMode::None) {
            break_mode[k] = std::uint8_t(res.broke);
            break_normal_force[k] = res.normal_force_at_break;
            break_shear_force[k] = res.shear_force_at_break;
            ++breaks;
        }
    }
    return breaks;
}

template <int D>
void World<D>::compute_contact_forces() {
    const PairArrays<D> arrays = pair_arrays();
    const long count = arrays.count;
    long breaks = 0;
    if constexpr (D == 3) {
        // The common case in SIMD lanes where the processor has them (contact/bonded_pairs_in_lanes.hpp): groups
        // of W slots, each group computed in lanes or, when one of its slots needs it, by compute_pair_forces. The
        // same bits either way.
        const SimdLanesKernel lanes = simd_lanes_kernel(simd_lanes());
        if (lanes.width > 1) {
            const long width = lanes.width, groups = count / width;
            constexpr long kGroupsPerChunk = 64;
            const long chunks = (groups + kGroupsPerChunk - 1) / kGroupsPerChunk;
            long groups_handed_back = 0;
#pragma omp parallel for schedule(static) reduction(+ : breaks, groups_handed_back) if (count >= kMinParallelItems)
            for (long c = 0; c < chunks; ++c) {
                std::size_t handed_back[kGroupsPerChunk];
                const long first_group = c * kGroupsPerChunk;
                const std::size_t n = lanes.run(arrays, std::size_t(first_group * width),
                                                std::size_t(std::min(kGroupsPerChunk, groups - first_group)), handed_back);
                for (std::size_t h = 0; h < n; ++h) breaks += compute_pair_forces(arrays, handed_back[h], handed_back[h] + std::size_t(width));
                groups_handed_back += long(n);
            }
            breaks += compute_pair_forces(arrays, std::size_t(groups * width), std::size_t(count));  // the last few
            breaks_this_step_ = breaks;
            lane_groups_ += groups, lane_groups_handed_back_ += groups_handed_back;
            return;
        }
    }
    // Blocks of slots, each computed by one call (each slot independent of the others).
    constexpr long kSlotsPerBlock = 256;
    const long blocks = (count + kSlotsPerBlock - 1) / kSlotsPerBlock;
#pragma omp parallel for schedule(static) reduction(+ : breaks) if (count >= kMinParallelItems)
    for (long b = 0; b < blocks; ++b)
        breaks += compute_pair_forces(arrays, std::size_t(b * kSlotsPerBlock),
                                      std::size_t(std::min(count, (b + 1) * kSlotsPerBlock)));
    breaks_this_step_ = breaks;
}

// Contacts with the triangles of one mesh wall: the spot tolerance of the ownership rule (same_mesh_spot), as a
// fraction of the particle radius. Far above the rounding of a point on a shared edge (1e-16 of the
// coordinates), far below any feature of a tool.
constexpr real kMeshSpotTolerance = 1e-6;

template <int D>
void World<D>::compute_wall_contact_forces() {
    // Grows only when the list grew at a rebuild; no allocation in a step otherwise.
    if (wall_touch_.size() < wall_contacts.size()) wall_touch_.resize(wall_contacts.size());
    if (wall_moment_.size() < wall_contacts.size()) wall_moment_.resize(wall_contacts.size());
    if (wall_slide_.size() < wall_contacts.size()) wall_slide_.resize(wall_contacts.size());
    const long count = long(wall_particles_.size());
    // One particle's wall contacts on one thread: the mesh ownership rule and the spring handover read and
    // write several slots of the same particle, never those of another one.
#pragma omp parallel for schedule(static) if (count >= kMinParallelItems)
    for (long k = 0; k < count; ++k) compute_wall_contacts_of_particle(wall_particles_[std::size_t(k)]);
}

template <int D>
void World<D>::compute_wall_contacts_of_particle(Index i) {
    const Index first = wall_adjacency_start_[i], last = wall_adjacency_start_[i + 1];
    if (first == last) return;
    const Vec<D> x = particles.position[i];
    const Vec<D> v = particles.velocity[i];
    const Spin<D> w = particles.angular_velocity[i];
    const real r = particles.radius[i];

    // 1. Each candidate on its own: closest point, distance, touching.
    for (Index s = first; s < last; ++s) {
        const std::size_t k = std::size_t(wall_adjacency_[s]);
        const Index q = wall_contacts.j[k];
        const auto& pr = primitives[q];
        ClosestPoint<D> cp;
        const bool allowed = closest_point_on_primitive(q, x, cp);  // 2D: the shared-vertex rule of polylines
        WallTouch& t = wall_touch_[k];
        t.point = cp.point;
        t.feature = cp.feature;
        if (pr.kind == PrimitiveKind::Plane) {
            t.distance = dot(x - pr.vertex[0], pr.normal);
            t.normal = -pr.normal;
        } else {
            const Vec<D> d = cp.point - x;
            t.distance = norm(d);
            t.normal = t.distance > 0 ? d / t.distance : Vec<D>{};
        }
        t.active = allowed && t.distance < r && (t.distance > 0 || pr.kind == PrimitiveKind::Plane);
    }

    if constexpr (D == 3) {
        // 2. Ownership on triangle meshes: an edge or vertex contact yields to a contact at the same spot
        // with another triangle of the same wall (mesh_contact_yields). Each slot decides from the others'
        // geometry alone, not from their decisions, so the order of this loop does not matter.
        const real tolerance = kMeshSpotTolerance * r;
        auto touch = [&](std::size_t k) {
            const WallTouch& t = wall_touch_[k];
            return MeshTouch{wall_contacts.j[k], t.point, t.feature, t.distance};
        };
        auto is_triangle = [&](std::size_t k) { return primitives[wall_contacts.j[k]].kind == PrimitiveKind::Triangle; };
        auto same_wall = [&](std::size_t a, std::size_t b) {
            return primitives[wall_contacts.j[a]].wall == primitives[wall_contacts.j[b]].wall;
        };
        for (Index s = first; s < last; ++s) {
            const std::size_t k = std::size_t(wall_adjacency_[s]);
            if (!wall_touch_[k].active || wall_touch_[k].feature == Feature::Face || !is_triangle(k)) continue;
            const MeshTouch c = touch(k);
            for (Index s2 = first; s2 < last; ++s2) {
                const std::size_t o = std::size_t(wall_adjacency_[s2]);
                if (o == k || !is_triangle(o) || !same_wall(k, o)) continue;
                if (mesh_contact_yields(c, primitives[c.primitive].vertex, touch(o), primitives[wall_contacts.j[o]].vertex,
                                        tolerance)) {
                    wall_touch_[k].active = false;
                    break;
                }
            }
        }
        // 3. Spring handover: a contact that starts this step (not touching in the last one) at the same spot
        // as a contact of the same wall that touched in the last step and has now stopped (it yielded, the
        // particle having slid across an edge or vertex) takes over that contact's tangential spring and
        // state, so that the tangential force goes on without a jump. Each spring goes to one new owner.
        for (Index s = first; s < last; ++s) {
            const std::size_t k = std::size_t(wall_adjacency_[s]);
            if (!wall_touch_[k].active || (wall_contacts.state[k] & kTouching) || !is_triangle(k)) continue;
            const MeshTouch c = touch(k);
            for (Index s2 = first; s2 < last; ++s2) {
                const std::size_t a = std::size_t(wall_adjacency_[s2]);
                if (a == k || wall_touch_[a].active || !(wall_contacts.state[a] & kTouching) || !is_triangle(a) ||
                    !same_wall(k, a))
                    continue;
                if (!same_mesh_spot(touch(a), primitives[wall_contacts.j[a]].vertex, c, primitives[c.primitive].vertex,
                                    tolerance))
                    continue;
                wall_contacts.shear_displacement[k] = wall_contacts.shear_displacement[a];
                wall_contacts.state[k] = wall_contacts.state[a];
                wall_contacts.state[a] = std::uint8_t(wall_contacts.state[a] & ~kTouching);  // given away
                break;
            }
        }
    }

    // 4. The contact law, Eqs. (12)-(14), for the contacts that touch and own their spot.
    for (Index s = first; s < last; ++s) {
        const std::size_t k = std::size_t(wall_adjacency_[s]);
        const WallTouch& t = wall_touch_[k];
        if (!t.active) {
            wall_contacts.separate(k);
            wall_moment_[k] = Spin<D>{};
            wall_slide_[k] = 0;
            continue;
        }
        const auto& wall = walls[primitives[wall_contacts.j[k]].wall];
        const real overlap = r - t.distance;
        const real lever = r - 0.5 * overlap;  // centre to the contact point, along n
        const Vec<D> point = x + lever * t.normal;
        const Vec<D> wall_velocity = wall.velocity + cross(wall.angular_velocity, point - wall.centre);
        Tangential<D> increment;
        if constexpr (D == 2) {  // as for a particle pair: the arm is a n, and w x (a n) = a w t
            increment = (tangential_part(wall_velocity - v, t.normal) - lever * w) * dt_;
        } else {
            const Vec<D> relative_velocity = wall_velocity - (v + cross(w, point - x));
            increment = tangential_part(relative_velocity, t.normal) * dt_;
        }
        const ContactGeometry<D> g{t.normal, t.distance, r, increment};
        std::uint8_t new_state = wall_contacts.state[k];
        const ContactResponse<D> res = elastic_brittle_contact(interactions.by_pair_index(wall_contacts.pair[k]), g, 0.0,
                                                              wall_contacts.shear_displacement[k], new_state);
        wall_contacts.state[k] = new_state;
        wall_contacts.normal_force[k] = res.normal_force;
        if constexpr (D == 2)
            wall_contacts.load[k] = {res.force_on_i, {lever * res.shear_force, 0.0}};
        else
            wall_contacts.load[k] = {res.force_on_i, cross(g.normal, res.force_on_i), {lever, 0.0}};
        wall_moment_[k] = cross(point - wall.centre, -res.force_on_i);  // on the wall, about its reference point
        wall_slide_[k] = norm(increment);
    }
}

template <int D>
void World<D>::collect_breakage_events() {
    if (breaks_this_step_ == 0) return;
    for (std::size_t k = 0; k < contacts.size(); ++k) {
        if (!break_mode_[k]) continue;
        BondBreak<D> e;
        e.time = time_;
        e.step = step_;
        e.i = contacts.i[k];
        e.j = contacts.j[k];
        e.point = contact_point(k);
        e.mode = BreakMode(break_mode_[k]);
        e.normal_force = break_normal_force_[k];
        e.shear_force = break_shear_force_[k];
        broken_bonds.push_back(e);
        break_mode_[k] = 0;
    }
}

template <int D>
void World<D>::gather_forces_per_wall() {
    for (auto& w : walls) w.force = Vec<D>{}, w.moment = Spin<D>{};
    for (std::size_t k = 0; k < wall_contacts.size(); ++k) {
        auto& w = walls[primitives[wall_contacts.j[k]].wall];
        w.force -= wall_contacts.load[k].force;
        w.moment += wall_moment_[k];
    }
    for (auto& w : walls) w.work -= (dot(w.force, w.velocity) + dot(w.moment, w.angular_velocity)) * dt_;
}

template <int D>
GatherArrays<D> World<D>::gather_arrays() {
    GatherArrays<D> a = {pairs_as_i_start_.data(), pairs_as_j_start_.data(), pairs_as_j_.data(), wall_adjacency_start_.data(),
            wall_adjacency_.data(), contacts.load.data(), wall_contacts.load.data(), materials.data(),
            particles.material.data(), particles.constraint.data(), particles.rotation_locked.data(),
            particles.prescribed_velocity.data(), particles.mass.data(), particles.inertia.data(),
            inverse_mass_.data(), inverse_inertia_.data(), particles.force.data(), particles.torque.data(),
            particles.position.data(), particles.velocity.data(), particles.angular_velocity.data(),
            particles.orientation.data(), kinetic_energy_h_.data(), settings.gravity, norm2(settings.gravity) != 0,
            settings.damping_form, dt_, particles.size()};
    if (!confining_force_.empty()) a.external_force = confining_force_.data();
    return a;
}

template <int D>
void World<D>::gather_and_integrate() {
    // One pass over the particles: the sum of the pair slots in a fixed order, gravity, damping and the
    // central differences, each particle independent of the others (one parallel loop, one fork/join).
    const GatherArrays<D> arrays = gather_arrays();
    const Index n = arrays.count;
#pragma omp parallel if (n >= kMinParallelItems)
    {
        const GatherArrays<D> a = arrays;  // this thread's copy: the pointers stay in registers
#pragma omp for schedule(static)
        for (Index p = 0; p < n; ++p) {
            if constexpr (D == 3)
                if (p + kPrefetchParticles < n) prefetch_loads_of(a, p + kPrefetchParticles);
            Vec<D> f;
            Spin<D> t;
            sum_loads(a, p, f, t);
            a.force[p] = f;
            a.torque[p] = t;
            integrate_particle(a, p, f, t);
        }
    }
}

/// The confining pressure p of settings.confining_pressure on the rock's exposed surface, found at every
/// neighbour-list rebuild (engine/confining_pressure.hpp) and held until the next: F_i = -p A_i at the particle's
/// centre, no moment (a uniform pressure on a disc or sphere passes through its centre). A particle touching a
/// wall (the tool, a support) is dry: the wall carries it there. The grid covers the specimen's initial box.
template <int D>
void World<D>::apply_confining_pressure() {
    if (settings.confining_pressure == 0 || surface_rebuild_ == rebuilds_) return;
    surface_rebuild_ = rebuilds_;
    const Index n = particles.size();
    if (n == 0) return;
    const auto start = std::chrono::steady_clock::now();
    if (!exposed_surface_.has_region()) {
        const Bounds<D> box = ball_bounds(particles.initial_position, particles.radius);
        exposed_surface_.set_region(box.lo, box.hi, 2 * mean_radius(particles.radius));
    }
    touches_wall_.assign(std::size_t(n), 0);
    for (std::size_t k = 0; k < wall_contacts.size(); ++k)
        if (wall_contacts.touching(k)) touches_wall_[wall_contacts.i[k]] = 1;
    exposed_surface_.find(particles.position, particles.radius, touches_wall_, exposed_area_);
    confining_force_.resize(std::size_t(n));
    for (Index i = 0; i < n; ++i) confining_force_[i] = -settings.confining_pressure * exposed_area_[i];
    confining_search_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template <int D>
void World<D>::move_walls() {
    for (auto& w : walls) {
        const Vec<D> shift = w.velocity * dt_;
        const Spin<D> rotation = w.angular_velocity * dt_;
        for (Index q = w.first_primitive; q < w.first_primitive + w.primitive_count; ++q)
            move_primitive(primitives[q], w.centre, rotation, shift);
        w.centre += shift;
        w.displacement += shift;
    }
}

// ======================================================================================================
// Observables
// ======================================================================================================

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
        for (std::size_t k = 0; k < list->size(); ++k)
            e += spring_energy<D>(interactions.by_pair_index(list->pair[k]), list->normal_force[k], list->shear_displacement[k]);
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

template class World<2>;
template class World<3>;

}  // namespace rockdem
