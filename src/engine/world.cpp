// The World's time step, Eqs. (4)-(16), top to bottom in World::step, and the stages it calls: the pair
// forces, the crack log, the gather and the integration; and the preparation of a run (the time step of
// Eqs. 10-11). The rest of the World lives beside it, one file per job:
//   world_building.cpp     adding materials, particles, walls and bonds (the model)
//   world_neighbours.cpp   the Verlet contact list: when to rebuild it, the rebuild, the adjacency
//   world_walls.cpp        particle-wall and particle-tool contacts, the wall forces, wall motion
//   world_numbering.cpp    renumbering the particles along the space-filling curve
//   world_observables.cpp  energies, counts and contact points read off the state
// and the checkpoint of the World's state in io/checkpoint.cpp.
#include "engine/world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/threads.hpp"
#include "engine/integration.hpp"
#include "engine/simd_lanes.hpp"
#include "engine/time_step.hpp"

namespace rockdem {

namespace {

// Software prefetch distance (no effect on the results): the pair loop fetches the rows of the second particle of
// the pair this many slots ahead (the 3D gather's distance is in engine/integration.hpp). Their addresses are known
// early but scattered, which the hardware prefetcher cannot follow.
constexpr long kPrefetchPairs = 16;

}  // namespace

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
    // Each contact model a pair uses has its history in the contact lists, and its slots the other-model bit (a
    // parallel bond with a wall is refused: Model::walls).
    for (Index a : used)
        for (auto& w : walls)
            with_contact_model(interactions.get(a, w.material).model, [&](auto model) {
                using M = decltype(model);
                if (!M::walls)
                    throw InputError("", "interactions",
                                     fmt::format("materials '{}' and '{}' (of the wall '{}') have model \"{}\", which acts between "
                                                 "two particles only: give this pair another model (\"brittle\")",
                                                 materials[a].name, materials[w.material].name, w.name, M::name));
            });
    for (std::size_t m = 0; m < ContactModels::count; ++m)
        if (interactions.uses_model(m))
            for (ContactList<D>* list : {&contacts, &scratch_}) list->use_model(m);
    for (std::size_t k = 0; k < contacts.size(); ++k)
        contacts.state[k] = std::uint8_t((contacts.state[k] & ~kOtherModel) | interactions.slot_state(contacts.pair[k]));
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
    if (c == Constraint::Fixed) particles.angular_velocity[std::size_t(p)] = zero_spin<D>();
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
        if (!particles.rotation_locked[p]) {
            side[p].contacts_per_inertia = zp * particles.radius[p] * particles.radius[p] / particles.inertia[p];
            side[p].contacts_per_rotational_inertia = zp / particles.inertia[p];
        }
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
        if (!(contacts.state[k] & kOtherModel)) {
            w2 = std::max(w2, pair_frequency_squared(p.normal_stiffness, p.shear_stiffness, a, b));
            continue;
        }
        // Another contact model: its springs (Model::time_step_stiffness), rotational ones included.
        interactions.with_model(contacts.pair[k], [&](auto model, const ContactParams& row, const auto& mp) {
            const ContactStiffness s =
                decltype(model)::time_step_stiffness(row, mp, particles.radius[i], particles.radius[j], D);
            w2 = std::max(w2, pair_frequency_squared(s.normal, s.shear, a, b));
            w2 = std::max(w2, rotational_frequency_squared(std::max(s.bending, s.twist), a, b));
        });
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
        if (state[k] & kOtherModel) [[unlikely]] continue;  // another contact model: after this loop
        const Index i = first[k], j = second[k];
        const real d0 = bond_length[k];
        const PairSeparation<D> separation = pair_separation(x[i], x[j], r[i], r[j], d0);
        const bool may_touch = (state[k] & kBonded) || separation.distance < separation.contact_distance;
        if (!may_touch || separation.distance == 0) {  // apart and unbonded: no force, no spring (ContactList::separate)
            state[k] = std::uint8_t(state[k] & ~(kTouching | kFresh));
            spring[k] = Tangential<D>{};
            normal_force[k] = 0;
            load[k] = PairLoad<D>{};
            continue;
        }
        // The paper's law reads no relative rotation: the compiler drops it from here.
        const PairKinematics<D> kin = pair_kinematics(separation, r[i], r[j], v[i], v[j], w[i], w[j], dt);
        const ContactResponse<D> res = elastic_brittle_contact(params[pair[k]], brittle_geometry(kin), d0, spring[k],
                                                              state[k], real(strength_factor[k]));
        normal_force[k] = res.normal_force;
        // Both lever arms lie along n, so the torques are the lever lengths times n x F: in 2D that is F_T (n x t
        // = 1), in 3D one cross product (a record of one cache line).
        if constexpr (D == 2)
            load[k] = {res.force_on_i, {kin.lever_i * res.shear_force, kin.lever_j * res.shear_force}};
        else
            load[k] = {res.force_on_i, cross(kin.normal, res.force_on_i), {kin.lever_i, kin.lever_j}};
        if (res.broke != BreakMode::None) {
            break_mode[k] = std::uint8_t(res.broke);
            break_normal_force[k] = res.normal_force_at_break;
            break_shear_force[k] = res.shear_force_at_break;
            ++breaks;
        }
    }
    if (contacts.holds_other_models()) breaks += compute_model_pair_forces(begin, end);
    return breaks;
}

/// The slots in [begin, end) of the models other than the paper's law (kOtherModel), after the brittle loop has
/// passed over them: the same separation test, then the model's law with the pair's kinematics. A second loop, so
/// that the brittle loop holds no call (a call in it costs the paper's 2D law about 10% in spilled registers).
template <int D>
long World<D>::compute_model_pair_forces(std::size_t begin, std::size_t end) {
    const auto& x = particles.position;
    const auto& v = particles.velocity;
    const auto& w = particles.angular_velocity;
    const auto& r = particles.radius;
    long breaks = 0;
    for (std::size_t k = begin; k < end; ++k) {
        if (!(contacts.state[k] & kOtherModel)) continue;
        const Index i = contacts.i[k], j = contacts.j[k];
        const PairSeparation<D> separation = pair_separation(x[i], x[j], r[i], r[j], contacts.bond_length[k]);
        const bool may_touch = contacts.bonded(k) || separation.distance < separation.contact_distance;
        if (!may_touch || separation.distance == 0) {
            contacts.separate(k);
            continue;
        }
        breaks += compute_model_pair_force(k, pair_kinematics(separation, r[i], r[j], v[i], v[j], w[i], w[j], dt_));
    }
    return breaks;
}

/// Slot k of a model other than the brittle law (kOtherModel): the model's law, pair_force (contact/contact_model.hpp),
/// with the slot's kinematics; its load as the brittle law's, and its couple (2D: in the two torques; 3D: in the
/// couple array, which the gather then adds). Returns 1 if the bond broke. Out of line: the brittle loop stays as it is.
template <int D>
[[gnu::noinline]] long World<D>::compute_model_pair_force(std::size_t k, const PairKinematics<D>& kin) {
    auto& c = contacts;
    const ContactParams& row = interactions.by_pair_index(c.pair[k]);
    const Index i = c.i[k], j = c.j[k];
    long broke = 0;
    with_contact_model(row.model, [&](auto model) {
        using M = decltype(model);
        if constexpr (requires { &M::template pair_force<D>; }) {
            auto& history = std::get<model_number<M>()>(c.history);
            ModelSlot<D, typename M::template History<D>> slot{k, c.state[k], c.shear_displacement[k], c.bond_length[k],
                                                               real(c.bond_strength_factor[k]), history};
            const PairOutcome<D> out = M::template pair_force<D>(row, interactions.template parameters<M>(c.pair[k]), kin,
                                                                 particles.radius[i], particles.radius[j], slot);
            const ContactResponse<D>& res = out.response;
            c.normal_force[k] = res.normal_force;
            if constexpr (D == 2) {
                c.load[k] = {res.force_on_i, {kin.lever_i * res.shear_force + out.couple, kin.lever_j * res.shear_force - out.couple}};
            } else {
                c.load[k] = {res.force_on_i, cross(kin.normal, res.force_on_i), {kin.lever_i, kin.lever_j}};
                c.couple[k] = out.couple;
            }
            if (res.broke != BreakMode::None) {
                break_mode_[k] = std::uint8_t(res.broke);
                break_normal_force_[k] = res.normal_force_at_break;
                break_shear_force_[k] = res.shear_force_at_break;
                broke = 1;
            }
        }
    });
    return broke;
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
    if (contacts.uses_couple()) a.pair_couple = contacts.couple.data();
    return a;
}

template <int D>
void World<D>::gather_and_integrate() {
    // One pass over the particles: the sum of the pair slots in a fixed order, gravity, damping and the
    // central differences, each particle independent of the others (one parallel loop, one fork/join).
    const GatherArrays<D> arrays = gather_arrays();
    // The sum with the pairs' couples (3D, a contact model that carries a moment) is a second instantiation, so
    // that the brittle law's gather has no test per slot.
    if (arrays.pair_couple)
        gather_and_integrate_with<true>(arrays);
    else
        gather_and_integrate_with<false>(arrays);
}

template <int D>
template <bool kCouples>
void World<D>::gather_and_integrate_with(const GatherArrays<D>& arrays) {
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
            sum_loads<D, kCouples>(a, p, f, t);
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

template class World<2>;
template class World<3>;

}  // namespace rockdem
