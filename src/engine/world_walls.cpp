// Contacts between particles and walls or tools (engine/world.hpp): the closest point of each primitive, the
// ownership of spots shared by mesh triangles, the law at each contact, the reaction on each wall, and the
// prescribed motion of the walls.
#include "engine/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/threads.hpp"

namespace rockdem {

namespace {

// Contacts with the triangles of one mesh wall: the spot tolerance of the ownership rule (same_mesh_spot), as a
// fraction of the particle radius. Far above the rounding of a point on a shared edge (1e-16 of the
// coordinates), far below any feature of a tool.
constexpr real kMeshSpotTolerance = 1e-6;

}  // namespace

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

    // 4. The contact law, Eqs. (12)-(14), for the contacts that touch and own their spot (walls take the brittle law
    // only: World::prepare refuses another model with a wall).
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
        Vec<D> point;
        const PairKinematics<D> kin = wall_pair_kinematics(t.normal, t.distance, r, x, v, w, wall.velocity,
                                                           wall.angular_velocity, wall.centre, dt_, point);
        std::uint8_t new_state = wall_contacts.state[k];
        const ContactResponse<D> res = elastic_brittle_contact(interactions.by_pair_index(wall_contacts.pair[k]),
                                                              brittle_geometry(kin), 0.0, wall_contacts.shear_displacement[k], new_state);
        wall_contacts.state[k] = new_state;
        wall_contacts.normal_force[k] = res.normal_force;
        if constexpr (D == 2)
            wall_contacts.load[k] = {res.force_on_i, {kin.lever_i * res.shear_force, 0.0}};
        else
            wall_contacts.load[k] = {res.force_on_i, cross(kin.normal, res.force_on_i), {kin.lever_i, 0.0}};
        wall_moment_[k] = cross(point - wall.centre, -res.force_on_i);  // on the wall, about its reference point
        wall_slide_[k] = norm(kin.tangential_increment);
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

// The members defined here, for the two dimensions (World<2> and World<3> are instantiated in world.cpp).
template real World<2>::primitive_distance(Index q, const Vec<2>& x, const ClosestPoint<2>& cp) const;
template bool World<2>::closest_point_on_primitive(Index q, const Vec<2>& x, ClosestPoint<2>& cp) const;
template void World<2>::compute_wall_contact_forces();
template void World<2>::compute_wall_contacts_of_particle(Index i);
template void World<2>::gather_forces_per_wall();
template void World<2>::move_walls();
template real World<3>::primitive_distance(Index q, const Vec<3>& x, const ClosestPoint<3>& cp) const;
template bool World<3>::closest_point_on_primitive(Index q, const Vec<3>& x, ClosestPoint<3>& cp) const;
template void World<3>::compute_wall_contact_forces();
template void World<3>::compute_wall_contacts_of_particle(Index i);
template void World<3>::gather_forces_per_wall();
template void World<3>::move_walls();

}  // namespace rockdem
