// The 3D pair loop's common case in SIMD lanes: W slots of the contact list at once (W = 4 with AVX2, 8 with
// AVX-512), each lane one pair, with the scalar formula's operations in the scalar formula's order, so that every
// lane computes the bits the scalar pair loop computes (IEEE +, -, *, / and sqrt are exact-rounded in a lane as in
// a scalar register, and the build forbids contracting a*b+c into one rounding: -ffp-contract=off).
//
// The common case, which the lanes cover: an intact bond that does not break this step, its spring rotated by the
// small-angle rule of rotate_into_contact_plane (or a spring of zero length), and a pair with no bond that lies
// apart. A group of W slots with any other lane (a bond that breaks, an unbonded pair in contact, a spring turned
// by more than about 0.06 degrees in a step, coincident centres) writes nothing and is handed back whole to the
// scalar pair loop, which is the reference: see compute_contact_forces in engine/world.cpp.
//
// Helpers are always inlined into the entry points (engine/pair_lanes.cpp), which carry the instruction set as a
// target attribute; no vector crosses a call, so GCC's note that passing 32- and 64-byte vectors by value
// depends on the instruction set (-Wpsabi) does not apply.
#pragma once
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

#include <cstddef>
#include <cstring>
#include <cstdint>
#include <utility>

#include "core/vec.hpp"
#include "model/contact_list.hpp"
#include "model/material.hpp"

namespace rockdem {

/// What the 3D pair loop reads and writes, as plain pointers (see compute_contact_forces).
struct PairLoopArrays3 {
    const Vec3* x;
    const Vec3* v;
    const Vec3* w;
    const real* r;
    const Index* first;
    const Index* second;
    const std::int32_t* pair;
    const real* bond_length;
    const float* strength_factor;
    std::uint8_t* state;
    Vec3* spring;
    real* normal_force;
    PairLoad<3>* load;
    const ContactParams* params;  ///< InteractionTable by pair index
    real dt;
    long count;  ///< slots in the list
};

namespace lanes {

/// W reals (V) and W 64-bit integers (M: masks, all bits set for true), as GCC vector extensions.
template <int W>
struct Of;
template <>
struct Of<4> {
    typedef real V __attribute__((vector_size(32)));
    typedef std::int64_t M __attribute__((vector_size(32)));
};
template <>
struct Of<8> {
    typedef real V __attribute__((vector_size(64)));
    typedef std::int64_t M __attribute__((vector_size(64)));
};

/// Three lanes vectors: the x, y and z components of W vectors.
template <int W>
struct V3 {
    using V = typename Of<W>::V;
    V x, y, z;
};

// Vec<3>'s operations, component by component as in core/vec.hpp.
template <int W>
[[gnu::always_inline]] inline V3<W> operator+(const V3<W>& a, const V3<W>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <int W>
[[gnu::always_inline]] inline V3<W> operator-(const V3<W>& a, const V3<W>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <int W>
[[gnu::always_inline]] inline V3<W> operator*(const V3<W>& a, const typename Of<W>::V& s) { return {a.x * s, a.y * s, a.z * s}; }
/// dot(a, b) = (a_x b_x + a_y b_y) + a_z b_z, the order of core/vec.hpp.
template <int W>
[[gnu::always_inline]] inline typename Of<W>::V dot(const V3<W>& a, const V3<W>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <int W>
[[gnu::always_inline]] inline V3<W> cross(const V3<W>& a, const V3<W>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// where m: a, else b (lane by lane, the bits of the one chosen).
template <int W>
[[gnu::always_inline]] inline V3<W> select(const typename Of<W>::M& m, const V3<W>& a, const V3<W>& b) {
    return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}
/// sqrt in each lane (GCC turns the loop into one vsqrtpd).
template <int W>
[[gnu::always_inline]] inline typename Of<W>::V sqrt(const typename Of<W>::V& a) {
    typename Of<W>::V s;
    for (int l = 0; l < W; ++l) s[l] = __builtin_sqrt(a[l]);
    return s;
}
template <int W>
[[gnu::always_inline]] inline bool any(const typename Of<W>::M& m) {
    std::int64_t a = 0;
    for (int l = 0; l < W; ++l) a |= m[l];
    return a != 0;
}

/// f(l) in lane l.
template <int W, typename F, std::size_t... L>
[[gnu::always_inline]] inline typename Of<W>::V lanes_of(F f, std::index_sequence<L...>) {
    return typename Of<W>::V{f(int(L))...};
}
template <int W, typename F>
[[gnu::always_inline]] inline typename Of<W>::V lanes_of(F f) {
    return lanes_of<W>(f, std::make_index_sequence<W>{});
}
/// Two reals: half of a 4-lane register.
typedef real Half __attribute__((vector_size(16)));

/// Rows p[at(l)] of a Vec3 array, one per lane. 4 lanes: (x, y) of a row is one 16-byte load, rows 0 and 2 and
/// rows 1 and 3 share a register, and two interleaves give the x and the y lanes (7 instructions for 8 values,
/// where one load and one insert per value took 12).
template <int W, typename At>
[[gnu::always_inline]] inline V3<W> rows(const Vec3* p, At at) {
    using V = typename Of<W>::V;
    const V z = lanes_of<W>([&](int l) { return p[at(l)][2]; });
    if constexpr (W == 4) {
        Half r0, r1, r2, r3;
        std::memcpy(&r0, p[at(0)].c.data(), sizeof(Half)), std::memcpy(&r1, p[at(1)].c.data(), sizeof(Half));
        std::memcpy(&r2, p[at(2)].c.data(), sizeof(Half)), std::memcpy(&r3, p[at(3)].c.data(), sizeof(Half));
        const V rows02 = __builtin_shufflevector(r0, r2, 0, 1, 2, 3);  // x0 y0 x2 y2
        const V rows13 = __builtin_shufflevector(r1, r3, 0, 1, 2, 3);  // x1 y1 x3 y3
        return {__builtin_shufflevector(rows02, rows13, 0, 4, 2, 6), __builtin_shufflevector(rows02, rows13, 1, 5, 3, 7), z};
    } else {
        return {lanes_of<W>([&](int l) { return p[at(l)][0]; }), lanes_of<W>([&](int l) { return p[at(l)][1]; }), z};
    }
}

/// The inverse of rows for the slots k .. k+W-1 of a Vec3 array.
template <int W>
[[gnu::always_inline]] inline void store_rows(Vec3* p, std::size_t k, const V3<W>& a) {
    if constexpr (W == 4) {
        using V = typename Of<W>::V;
        const V xy02 = __builtin_shufflevector(a.x, a.y, 0, 4, 2, 6);  // x0 y0 x2 y2
        const V xy13 = __builtin_shufflevector(a.x, a.y, 1, 5, 3, 7);  // x1 y1 x3 y3
        const Half h0 = __builtin_shufflevector(xy02, xy02, 0, 1), h1 = __builtin_shufflevector(xy13, xy13, 0, 1);
        const Half h2 = __builtin_shufflevector(xy02, xy02, 2, 3), h3 = __builtin_shufflevector(xy13, xy13, 2, 3);
        std::memcpy(&p[k][0], &h0, sizeof(Half)), std::memcpy(&p[k + 1][0], &h1, sizeof(Half));
        std::memcpy(&p[k + 2][0], &h2, sizeof(Half)), std::memcpy(&p[k + 3][0], &h3, sizeof(Half));
        for (int l = 0; l < W; ++l) p[k + std::size_t(l)][2] = a.z[l];
    } else {
        for (int l = 0; l < W; ++l) p[k + std::size_t(l)] = Vec3{{a.x[l], a.y[l], a.z[l]}};
    }
}

/// The load records of slots k .. k+W-1 from their eight fields in lanes. 4 lanes: two 4 x 4 transposes, each
/// record as two 32-byte stores.
template <int W>
[[gnu::always_inline]] inline void store_loads(PairLoad<3>* load, std::size_t k, const V3<W>& force, const V3<W>& moment,
                                               const typename Of<W>::V& arm_i, const typename Of<W>::V& arm_j) {
    if constexpr (W == 4) {
        using V = typename Of<W>::V;
        const auto store_columns = [&](const V& a, const V& b, const V& c, const V& d, std::size_t offset) {
            const V ab02 = __builtin_shufflevector(a, b, 0, 4, 2, 6), ab13 = __builtin_shufflevector(a, b, 1, 5, 3, 7);
            const V cd02 = __builtin_shufflevector(c, d, 0, 4, 2, 6), cd13 = __builtin_shufflevector(c, d, 1, 5, 3, 7);
            const V row[4] = {__builtin_shufflevector(ab02, cd02, 0, 1, 4, 5), __builtin_shufflevector(ab13, cd13, 0, 1, 4, 5),
                              __builtin_shufflevector(ab02, cd02, 2, 3, 6, 7), __builtin_shufflevector(ab13, cd13, 2, 3, 6, 7)};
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
[[gnu::always_inline]] inline bool bonded_pairs_in_lanes(const PairLoopArrays3& a, std::size_t k) {
    using V = typename Of<W>::V;
    using M = typename Of<W>::M;
    const Index* const I = a.first + k;
    const Index* const J = a.second + k;
    // The geometry, as in compute_contact_forces.
    const V3<W> xi = rows<W>(a.x, [&](int l) { return I[l]; });
    const V3<W> xj = rows<W>(a.x, [&](int l) { return J[l]; });
    const V3<W> d = xj - xi;
    const V distance = lanes::sqrt<W>(dot(d, d));
    V d0;
    std::memcpy(&d0, a.bond_length + k, sizeof(V));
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
    const M needs_scalar = (distance == 0) | (~bonded & ~apart) | (bonded & bond_needs_scalar);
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
    std::memcpy(a.normal_force + k, &force_n, sizeof(V));
    store_rows<W>(a.spring, k, spring);
    store_loads<W>(a.load, k, force, moment, arm_i, arm_j);
    return true;
}

}  // namespace lanes
}  // namespace rockdem

#pragma GCC diagnostic pop
