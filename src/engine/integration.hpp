// The per-particle half of the time step: the sum of a particle's pair slots in a fixed order (the gather), then
// gravity, non-viscous damping (15)-(16) and the central differences (4)-(9). The scalar code here is the
// reference: any faster form of it must give the same bits.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "core/lanes.hpp"
#include "core/vec.hpp"
#include "engine/damping.hpp"
#include "model/contact_list.hpp"
#include "model/material.hpp"
#include "model/particles.hpp"

namespace rockdem {

/// What the gather and the integration read and write, as plain pointers (through the vectors the compiler must
/// assume that a store into one array may move another's data, and loads every pointer again per particle).
template <int D>
struct GatherArrays {
    const Index* as_i_start;  ///< a particle's run of slots as i: [as_i_start[p], as_i_start[p + 1])
    const Index* as_j_start;  ///< its slots as j: as_j[as_j_start[p] .. as_j_start[p + 1])
    const Index* as_j;
    const Index* wall_start;  ///< its wall slots: wall_entry[wall_start[p] .. wall_start[p + 1])
    const Index* wall_entry;
    const PairLoad<D>* pair_load;
    const PairLoad<D>* wall_load;
    const Material* material;
    const std::int32_t* material_of;
    const Constraint* constraint;
    const std::uint8_t* rotation_locked;
    const Vec<D>* prescribed_velocity;
    const real* mass;
    const real* inertia;
    const real* inverse_mass;
    const real* inverse_inertia;
    Vec<D>* force;
    Spin<D>* torque;
    Vec<D>* position;
    Vec<D>* velocity;
    Spin<D>* angular_velocity;
    Orientation<D>* orientation;
    real* kinetic_energy_h;  ///< (m v^(n-1/2) . v^(n+1/2) + I w^(n-1/2) . w^(n+1/2)) / 2, the kinetic energy at step n
    Vec<D> gravity;
    bool has_gravity;
    DampingForm damping_form;
    real dt;
    Index count;  ///< particles
    const Vec<D>* external_force = nullptr;  ///< per particle: the confining pressure's force; null when off
    /// 3D, per pair slot: the couple on i beyond the lever arms' moments (ContactList::couple; j receives -couple);
    /// null unless a contact model that carries a moment is in use.
    const Spin<D>* pair_couple = nullptr;
};

/// Ask for the cache line holding *p. GCC deletes a loop of __builtin_prefetch alone as a loop without side
/// effects (it did, for the loop below: no prefetch instruction was left in the gather); an asm statement stays.
inline void prefetch_line(const void* p) {
#if defined(__x86_64__) || defined(__i386__)
    asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(p)));
#else
    __builtin_prefetch(p);
#endif
}

/// The load records that the gather of particle p will read as j (its run as i is read in order). 3D: its records,
/// one cache line each, come from all over the list. In 2D, where the records a particle meets as j are closer
/// and half as large, fetching them ahead made the gather slower (4-12%).
/// The 3D gather fetches the records of the particle this many rows ahead (no effect on the results).
constexpr Index kPrefetchParticles = 4;
inline void prefetch_loads_of(const GatherArrays<3>& a, Index p) {
    for (Index s = a.as_j_start[p]; s < a.as_j_start[p + 1]; ++s) prefetch_line(a.pair_load + a.as_j[s]);
}

/// The resultant force and torque on particle p: its slots in a fixed order, the slot order (its pairs as j come
/// first in the list, then its run of pairs as i), then its walls, then gravity, then the confining pressure. Two plain loops for the pairs: no
/// side to look up per record.
/// kCouples (3D): each pair slot's couple (a.pair_couple) is added after its torque.
template <int D, bool kCouples = false>
[[gnu::always_inline]] inline void sum_loads(const GatherArrays<D>& a, Index p, Vec<D>& f, Spin<D>& t) {
    f = Vec<D>{};
    t = Spin<D>{};
    for (Index s = a.as_j_start[p]; s < a.as_j_start[p + 1]; ++s) {
        const PairLoad<D>& l = a.pair_load[a.as_j[s]];
        f -= l.force;  // j receives -F
        t += l.torque_on(1);
        if constexpr (kCouples) t -= a.pair_couple[a.as_j[s]];  // j receives -couple
    }
    for (Index k = a.as_i_start[p]; k < a.as_i_start[p + 1]; ++k) {
        const PairLoad<D>& l = a.pair_load[k];
        f += l.force;
        t += l.torque_on(0);
        if constexpr (kCouples) t += a.pair_couple[k];
    }
    for (Index s = a.wall_start[p]; s < a.wall_start[p + 1]; ++s) {
        const PairLoad<D>& l = a.wall_load[a.wall_entry[s]];
        f += l.force;
        t += l.torque_on(0);
    }
    if (a.has_gravity) f += a.mass[p] * a.gravity;  // body force
    if (a.external_force) f += a.external_force[p];  // the confining pressure on the exposed surface
}

// Rotate a unit quaternion q = (w, x, y, z) by the incremental rotation vector dtheta of Eq. (9): q <- r q with
// r = (cos(a/2), sin(a/2) dtheta / a), a = |dtheta|. A step turns a particle by far less than 0.01 rad, where the
// series of cos(a/2) and sin(a/2)/a to a^4 are exact in double precision (the next terms are below 3e-17): no
// square root, sine or cosine per particle and step. The product is brought back to unit length by one Newton
// step for 1/sqrt(|p|^2), exact to rounding since |p|^2 - 1 is itself of the order of the rounding.
inline std::array<real, 4> rotate_quaternion(const std::array<real, 4>& q, const Vec3& dtheta) {
    const real a2 = norm2(dtheta);
    if (a2 == 0) return q;
    real s, c;  // sin(a/2) / a and cos(a/2)
    if (a2 < 1e-4) {
        constexpr real k24 = 1.0 / 24, k80 = 1.0 / 80, k8 = 1.0 / 8, k48 = 1.0 / 48;
        s = 0.5 * (1 - a2 * k24 * (1 - a2 * k80));  // 1/2 - a^2/48 + a^4/3840
        c = 1 - a2 * k8 * (1 - a2 * k48);           // 1 - a^2/8 + a^4/384
    } else {
        const real a = std::sqrt(a2);
        s = std::sin(0.5 * a) / a, c = std::cos(0.5 * a);
    }
    // p = r q as two pairs of lanes, (p0, p1) and (p2, p3): p = ((r0 q + r1 A) + r2 B) + r3 C with A, B, C the
    // components of q permuted and signed (A = (-q1, q0, -q3, q2), B = (-q2, q3, q0, -q1), C = (-q3, -q2, q1, q0)).
    // Lane by lane these are the terms of the Hamilton product in its usual order (a - b c is a + b (-c) exactly),
    // so the bits are those of the scalar formula; written this way the compiler needs no shuffles of its own.
    const Lanes2 q01 = {q[0], q[1]}, q23 = {q[2], q[3]};
    const Lanes2 q10 = __builtin_shuffle(q01, LaneBits2{1, 0}), q32 = __builtin_shuffle(q23, LaneBits2{1, 0});
    const Lanes2 minus_first = {-1.0, 1.0}, minus_second = {1.0, -1.0};
    const real r0 = c, r1 = dtheta[0] * s, r2 = dtheta[1] * s, r3 = dtheta[2] * s;
    const Lanes2 p01 = ((r0 * q01 + r1 * (q10 * minus_first)) + r2 * (q23 * minus_first)) + r3 * (-q32);
    const Lanes2 p23 = ((r0 * q23 + r1 * (q32 * minus_first)) + r2 * (q01 * minus_second)) + r3 * q10;
    const real scale = 1.5 - 0.5 * (p01[0] * p01[0] + p01[1] * p01[1] + p23[0] * p23[0] + p23[1] * p23[1]);
    const Lanes2 a = p01 * scale, b = p23 * scale;
    return {a[0], a[1], b[0], b[1]};
}

/// Particle p under its resultant f and t: damping (15)-(16), then the central differences (4)-(9).
template <int D>
[[gnu::always_inline]] inline void integrate_particle(const GatherArrays<D>& a, Index p, const Vec<D>& f,
                                                      const Spin<D>& t) {
    const real dt = a.dt;
    const Vec<D> v_old = a.velocity[p];
    const Spin<D> w_old = a.angular_velocity[p];
    Vec<D> v_new = v_old;
    Spin<D> w_new = w_old;
    switch (a.constraint[p]) {
        case Constraint::Fixed:
            v_new = Vec<D>{}, w_new = Spin<D>{};
            break;
        case Constraint::PrescribedVelocity:
            v_new = a.prescribed_velocity[p];
            break;
        default: {  // Constraint::Free, and Pinned: 1/m = 0 (World::compute_inverse_masses), so v stays 0, x where it is
            const Material& mat = a.material[a.material_of[p]];
            const Vec<D> f_damp = damping_force(a.damping_form, mat.translational_damping, f, v_old);  // Eq. (16)
            const Vec<D> acceleration = (f + f_damp) * a.inverse_mass[p];                            // Eqs. (4), (15)
            v_new = v_old + acceleration * dt;                                                       // Eq. (5)
            if (!a.rotation_locked[p]) {
                const Spin<D> t_damp = damping_force(a.damping_form, mat.rotational_damping, t, w_old);  // Eq. (16)
                const Spin<D> angular_acceleration = (t + t_damp) * a.inverse_inertia[p];               // Eq. (7)
                w_new = w_old + angular_acceleration * dt;                                              // Eq. (8)
            }
            break;
        }
    }
    a.velocity[p] = v_new;
    a.angular_velocity[p] = w_new;
    a.position[p] += v_new * dt;        // Eq. (6)
    const Spin<D> dtheta = w_new * dt;  // Eq. (9)
    if constexpr (D == 2)
        a.orientation[p] += dtheta;
    else
        a.orientation[p] = rotate_quaternion(a.orientation[p], dtheta);
    a.kinetic_energy_h[p] = 0.5 * a.mass[p] * dot(v_old, v_new) + 0.5 * a.inertia[p] * dot(w_old, w_new);
}

}  // namespace rockdem
