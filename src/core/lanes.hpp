// SIMD lanes for the hot loop of 3D (contact/bonded_pairs_in_lanes.hpp): W
// reals in one register as GCC vector extensions, and Vec3's operations on W vectors at once, component by
// component in the order of core/vec.hpp, so that each lane computes the bits of the scalar code. IEEE +, -, *,
// / and sqrt round in a lane exactly as in a scalar register, and the build forbids contracting a*b+c into one
// rounding (-ffp-contract=off).
//
// The helpers are always inlined into entry points that carry the instruction set as a target attribute
// (engine/simd_lanes.cpp); no vector crosses a call, so GCC's note that passing 32- and 64-byte vectors by
// value depends on the instruction set (-Wpsabi) does not apply.
#pragma once
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>

#include "core/vec.hpp"

namespace rockdem::lanes {

/// W reals (V) and W 64-bit integers (M: masks, all bits set for true), as GCC vector extensions.
template <int W>
struct Of;
/// 2 lanes: one SSE2 register, in every x86-64 build (the quaternion update, the per-component damping).
template <>
struct Of<2> {
    typedef real V __attribute__((vector_size(16)));
    typedef std::int64_t M __attribute__((vector_size(16)));
};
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
/// Rows p[at(l)] of a Vec3 array, one per lane. 4 lanes: (x, y) of a row is one 16-byte load, rows 0 and 2 and
/// rows 1 and 3 share a register, and two interleaves give the x and the y lanes (7 instructions for 8 values,
/// where one load and one insert per value took 12).
template <int W, typename At>
[[gnu::always_inline]] inline V3<W> rows(const Vec3* p, At at) {
    using V = typename Of<W>::V;
    const V z = lanes_of<W>([&](int l) { return p[at(l)][2]; });
    if constexpr (W == 4) {
        Of<2>::V r0, r1, r2, r3;
        std::memcpy(&r0, p[at(0)].c.data(), sizeof(Of<2>::V)), std::memcpy(&r1, p[at(1)].c.data(), sizeof(Of<2>::V));
        std::memcpy(&r2, p[at(2)].c.data(), sizeof(Of<2>::V)), std::memcpy(&r3, p[at(3)].c.data(), sizeof(Of<2>::V));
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
        const Of<2>::V h0 = __builtin_shufflevector(xy02, xy02, 0, 1), h1 = __builtin_shufflevector(xy13, xy13, 0, 1);
        const Of<2>::V h2 = __builtin_shufflevector(xy02, xy02, 2, 3), h3 = __builtin_shufflevector(xy13, xy13, 2, 3);
        std::memcpy(&p[k][0], &h0, sizeof(Of<2>::V)), std::memcpy(&p[k + 1][0], &h1, sizeof(Of<2>::V));
        std::memcpy(&p[k + 2][0], &h2, sizeof(Of<2>::V)), std::memcpy(&p[k + 3][0], &h3, sizeof(Of<2>::V));
        for (int l = 0; l < W; ++l) p[k + std::size_t(l)][2] = a.z[l];
    } else {
        for (int l = 0; l < W; ++l) p[k + std::size_t(l)] = Vec3{{a.x[l], a.y[l], a.z[l]}};
    }
}


/// The 4 x 4 transpose: c_m[l] = r_l[m] (rows of four reals in, columns out, or the reverse).
[[gnu::always_inline]] inline void transpose4(const Of<4>::V& r0, const Of<4>::V& r1, const Of<4>::V& r2, const Of<4>::V& r3,
                                              Of<4>::V& c0, Of<4>::V& c1, Of<4>::V& c2, Of<4>::V& c3) {
    const Of<4>::V t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6), t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);
    const Of<4>::V t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6), t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);
    c0 = __builtin_shufflevector(t0, t2, 0, 1, 4, 5), c1 = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
    c2 = __builtin_shufflevector(t0, t2, 2, 3, 6, 7), c3 = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

/// W consecutive reals from p.
template <int W>
[[gnu::always_inline]] inline typename Of<W>::V load(const real* p) {
    typename Of<W>::V v;
    std::memcpy(&v, p, sizeof(v));
    return v;
}
template <int W>
[[gnu::always_inline]] inline void store(real* p, const typename Of<W>::V& v) {
    std::memcpy(p, &v, sizeof(v));
}

}  // namespace rockdem::lanes

namespace rockdem {
/// Two reals in one SSE2 register and the matching 64-bit integer lanes, for the places written in two lanes by
/// hand with the scalar formula's bits: the quaternion update and the per-component damping, where the compiler's
/// own vectorisation spent shuffles and branches.
using Lanes2 = lanes::Of<2>::V;
using LaneBits2 = lanes::Of<2>::M;
}  // namespace rockdem

#pragma GCC diagnostic pop
