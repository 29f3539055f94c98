// The 3D pair loop's common case in SIMD lanes: W slots of the contact list at once (W = 4 with AVX2, 8 with
// AVX-512), each lane one pair, with the scalar law's operations in the scalar law's order (core/lanes.hpp), so
// that every lane computes the bits the scalar pair loop computes.
//
// The common case, which the lanes cover: an intact bond that does not break this step, its spring rotated by the
// small-angle rule of rotate_into_contact_plane (or a spring of zero length), and a pair with no bond that lies
// apart. A group of W slots with any other lane (a bond that breaks, an unbonded pair in contact, a spring turned
// by more than about 0.06 degrees in a step, coincident centres, a slot of another contact model: kOtherModel) writes nothing and is handed back whole to the
// scalar pair loop, which is the reference: World::compute_pair_forces in engine/world.cpp.
#pragma once
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/lanes.hpp"
#include "contact/pair_arrays.hpp"
#include "core/vec.hpp"
#include "model/contact_list.hpp"

namespace rockdem {

namespace lanes {

/// The load records of slots k .. k+W-1 from their eight fields in lanes. 4 lanes: two 4 x 4 transposes, each
/// record as two 32-byte stores.
template <int W>
[[gnu::always_inline]] inline void store_loads(PairLoad<3>* load, std::size_t k, const V3<W>& force, const V3<W>& moment,
                                               const typename Of<W>::V& arm_i, const typename Of<W>::V& arm_j) {
    if constexpr (W == 4) {
        using V = typename Of<W>::V;
        const auto store_columns = [&](const V& a, const V& b, const V& c, const V& d, std::size_t offset) {
            V row[4];
            transpose4(a, b, c, d, row[0], row[1], row[2], row[3]);
            for (int l = 0; l < 4; ++l)
                std::memcpy(reinterpret_cast<char*>(&load[k + std::size_t(l)]) + offset, &row[l], sizeof(V));
        };
        // A record is force (x, y, z), moment (x, y, z), the two arms: 8 reals, 64 bytes.
        static_assert(offsetof(PairLoad<3>, moment) == 24 && offsetof(PairLoad<3>, arm) == 48);
        store_columns(force.x, force.y, force.z, moment.x, 0);
        store_columns(moment.y, moment.z, arm_i, arm_j, 32);
    } else {
        for (int l = 0; l < W; ++l)
            load[k + std::size_t(l)] = PairLoad<3>{Vec3{{force.x[l], force.y[l], force.z[l]}},
                                                   Vec3{{moment.x[l], moment.y[l], moment.z[l]}}, {arm_i[l], arm_j[l]}};
    }
}

/// Slots k .. k+W-1: their pairs' forces in lanes, written into the slots exactly as the scalar pair loop writes
/// them. Returns false, having written nothing, if any slot needs the scalar loop (see the top of this file).
template <int W>
[[gnu::always_inline]] inline bool bonded_pairs_in_lanes(const PairArrays<3>& a, std::size_t k) {
    using V = typename Of<W>::V;
    using M = typename Of<W>::M;
    const Index* const I = a.first + k;
    const Index* const J = a.second + k;
    // The geometry, as in World::compute_pair_forces.
    const V3<W> xi = rows<W>(a.x, [&](int l) { return I[l]; });
    const V3<W> xj = rows<W>(a.x, [&](int l) { return J[l]; });
    const V3<W> d = xj - xi;
    const V distance = lanes::sqrt<W>(dot(d, d));
    const V d0 = load<W>(a.bond_length + k);
    const V ri = lanes_of<W>([&](int l) { return a.r[I[l]]; });
    const V rj = lanes_of<W>([&](int l) { return a.r[J[l]]; });
    const V radii = ri + rj;
    const V contact_distance = d0 > 0 ? (d0 < radii ? d0 : radii) : radii;  // std::min(radii, d0) where d0 > 0
    M bits{};
    for (int l = 0; l < W; ++l) bits[l] = a.state[k + l];
    const M bonded = (bits & std::int64_t(kBonded)) != 0;
    const M fresh = (bits & std::int64_t(kFresh)) != 0;
    const M apart = ~bonded & ~(distance < contact_distance);  // no bond, no contact: the slot is emptied
    const V inverse_distance = 1.0 / distance;
    const V3<W> normal = d * inverse_distance;  // d / |d| is d * (1 / |d|) in core/vec.hpp
    const V overlap = radii - distance;
    const V lever_i = ri - 0.5 * overlap, lever_j = rj - 0.5 * overlap;
    const V3<W> wi = rows<W>(a.w, [&](int l) { return I[l]; });
    const V3<W> wj = rows<W>(a.w, [&](int l) { return J[l]; });
    const V3<W> lever_spin = wi * lever_i + wj * lever_j;
    const V3<W> vi = rows<W>(a.v, [&](int l) { return I[l]; });
    const V3<W> vj = rows<W>(a.v, [&](int l) { return J[l]; });
    const V3<W> dv = vj - vi;
    const V3<W> tangential_velocity = dv - normal * dot(dv, normal);
    const V3<W> increment = (tangential_velocity - cross(lever_spin, normal)) * (V{} + a.dt);

    // The bonded law, as elastic_brittle_contact: the spring into the contact plane (small-angle rule), this
    // step's increment (none the step after installation), the springs of Eq. (13), the strengths of Eq. (14).
    V3<W> u = rows<W>(a.spring, [&](int l) { return k + std::size_t(l); });
    const V length2 = dot(u, u);
    const V along_normal = dot(u, normal);
    const V3<W> in_plane = u - normal * along_normal;
    const V e = along_normal * along_normal * (1.0 / length2);
    const M zero_spring = length2 == 0;
    const M small_turn = e < 1e-6;
    u = select<W>(zero_spring, u, in_plane * (1.0 + e * (0.5 + 0.375 * e)));
    u = select<W>(fresh, u, u + increment);

    const std::int32_t* const pair = a.pair + k;
    bool one_pair = true;
    for (int l = 1; l < W; ++l) one_pair &= pair[l] == pair[0];
    V kn, kt, tensile_strength, shear_strength;
    if (one_pair) {
        const ContactParams& p = a.params[pair[0]];
        kn = V{} + p.normal_stiffness, kt = V{} + p.shear_stiffness;
        tensile_strength = V{} + p.bond_tensile_strength, shear_strength = V{} + p.bond_shear_strength;
    } else {
        kn = lanes_of<W>([&](int l) { return a.params[pair[l]].normal_stiffness; });
        kt = lanes_of<W>([&](int l) { return a.params[pair[l]].shear_stiffness; });
        tensile_strength = lanes_of<W>([&](int l) { return a.params[pair[l]].bond_tensile_strength; });
        shear_strength = lanes_of<W>([&](int l) { return a.params[pair[l]].bond_shear_strength; });
    }
    const V factor = lanes_of<W>([&](int l) { return real(a.strength_factor[k + l]); });
    const V normal_force = kn * (distance - d0);  // Eq. (13)
    const V3<W> shear = u * kt;                    // Eq. (13)
    const V shear_limit = factor * shear_strength;
    const M tensile_break = normal_force > factor * tensile_strength;           // Eq. (14)
    const M shear_break = dot(shear, shear) > shear_limit * shear_limit;         // Eq. (14)
    const M bond_needs_scalar = ~(zero_spring | small_turn) | tensile_break | shear_break;
    const M other_model = (bits & std::int64_t(kOtherModel)) != 0;  // not the brittle law: its own law, scalar
    const M needs_scalar = other_model | (distance == 0) | (~bonded & ~apart) | (bonded & bond_needs_scalar);
    if (any<W>(needs_scalar)) return false;

    // Write the slots: a bond's force, or an emptied slot (as ContactList::separate).
    const V zero{};
    const V3<W> zero3{};
    const V3<W> force = select<W>(apart, zero3, normal * normal_force + shear);
    const V3<W> moment = select<W>(apart, zero3, cross(normal, force));
    const V3<W> spring = select<W>(apart, zero3, u);
    const V force_n = apart ? zero : normal_force;
    const V arm_i = apart ? zero : lever_i, arm_j = apart ? zero : lever_j;
    for (int l = 0; l < W; ++l) {
        const std::size_t s = k + std::size_t(l);
        const std::uint8_t b = a.state[s];
        a.state[s] = bonded[l] ? std::uint8_t((b & ~kFresh) | kTouching) : std::uint8_t(b & ~(kTouching | kFresh));
    }
    store<W>(a.normal_force + k, force_n);
    store_rows<W>(a.spring, k, spring);
    store_loads<W>(a.load, k, force, moment, arm_i, arm_j);
    return true;
}

}  // namespace lanes
}  // namespace rockdem

#pragma GCC diagnostic pop
