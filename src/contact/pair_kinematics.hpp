// The kinematics of one pair at step n, computed once (by the pair loop, the wall contacts and the SIMD lanes)
// and handed to whichever contact model the pair's interaction uses (contact/*.hpp). A model reads what it
// needs: the paper's brittle law the normal, the distances and the tangential increment; the parallel bond also
// the lever arms and the relative rotation.
#pragma once

#include <algorithm>

#include "core/vec.hpp"

namespace rockdem {

template <int D>
struct PairKinematics {
    Vec<D> normal{};            ///< n, unit vector from i towards j (or towards the wall)
    real distance = 0;          ///< centre distance |x_j - x_i| (wall: centre to surface, signed for planes) [m]
    real contact_distance = 0;  ///< r_i + r_j (wall: r_i) [m]; overlap = contact_distance - distance
    /// a_i, a_j: from x_i along n, and from x_j along -n, to the contact point x_i + a_i n = x_j - a_j n [m]
    /// (the middle of the overlap, or of the gap of a stretched bond; a wall pair: a_j = 0).
    real lever_i = 0, lever_j = 0;
    /// Delta u_t: the tangential displacement of j relative to i at the contact point in the last step [m]
    /// ((v_j - v_i) tangential minus (a_i w_i + a_j w_j) x n, times dt).
    Tangential<D> tangential_increment{};
    /// Delta theta = (w_j - w_i) dt: the relative rotation of j with respect to i in the last step [rad]
    /// (2D: about the out-of-plane axis; 3D: a vector, its part along n the twist, the rest the bending).
    Spin<D> rotation_increment{};
};

/// The tangent of a 2D pair, t = (-n_y, n_x): n turned a quarter turn anticlockwise, so that n x t = 1.
inline Vec2 tangent_of(const Vec2& n) { return Vec2{{-n[1], n[0]}}; }
/// The tangential part of a vector a: a.t in 2D, a - (a.n) n in 3D.
inline real tangential_part(const Vec2& a, const Vec2& n) { return dot(a, tangent_of(n)); }
inline Vec3 tangential_part(const Vec3& a, const Vec3& n) { return a - dot(a, n) * n; }
/// W x n for a spin W, as a tangential quantity (it lies in the contact plane): in 2D W x n = W t, so its
/// length along t is W itself; in 3D the cross product.
inline real spin_cross_normal(real spin, const Vec2&) { return spin; }
inline Vec3 spin_cross_normal(const Vec3& spin, const Vec3& n) { return cross(spin, n); }

/// The first part of a particle pair's kinematics, all the pair loop needs to find that a slot carries nothing:
/// d = x_j - x_i, its length, and the touching distance. A pair bonded while overlapping (a packing denser than its
/// discs allow) keeps its installation distance d0 as the touching distance after the bond breaks, so that the
/// packing's overlaps never turn into pre-stress, bonded or broken.
template <int D>
struct PairSeparation {
    Vec<D> d{};
    real distance = 0;
    real contact_distance = 0;
};
template <int D>
[[gnu::always_inline]] inline PairSeparation<D> pair_separation(const Vec<D>& xi, const Vec<D>& xj, real ri, real rj, real d0) {
    PairSeparation<D> s;
    s.d = xj - xi;
    s.distance = norm(s.d);
    s.contact_distance = d0 > 0 ? std::min(ri + rj, d0) : ri + rj;
    return s;
}

/// The kinematics of a particle pair (i, j) at step n (distance > 0), from its separation: the one function the
/// pair loop (World::compute_pair_forces) and so the SIMD lanes' hand-back use, for every contact model.
template <int D>
[[gnu::always_inline]] inline PairKinematics<D> pair_kinematics(const PairSeparation<D>& s, real ri, real rj, const Vec<D>& vi,
                                                                const Vec<D>& vj, const Spin<D>& wi, const Spin<D>& wj, real dt) {
    PairKinematics<D> k;
    k.normal = s.d / s.distance;
    k.distance = s.distance;
    k.contact_distance = s.contact_distance;
    // The contact point, the middle of the overlap (or of the gap of a stretched bond), lies on the line of
    // centres at x_i + a_i n = x_j - a_j n: the lever lengths a_i, a_j are all the law and the torques need.
    const real overlap = ri + rj - s.distance;  // geometric overlap (negative: a gap)
    k.lever_i = ri - 0.5 * overlap, k.lever_j = rj - 0.5 * overlap;  // centres to the point, along n
    // The spring's increment: the tangential part of the relative velocity of j with respect to i at the
    // contact point, over the last step (v^(n-1/2)), times dt. The arms are a_i n and -a_j n, so the spins
    // add w_j x (-a_j n) - w_i x (a_i n) = -(a_i w_i + a_j w_j) x n, already in the contact plane.
    const Spin<D> lever_spin = k.lever_i * wi + k.lever_j * wj;
    k.tangential_increment = (tangential_part(vj - vi, k.normal) - spin_cross_normal(lever_spin, k.normal)) * dt;
    k.rotation_increment = (wj - wi) * dt;
    return k;
}

/// The kinematics of a particle (centre x, radius r, velocity v, spin w) touching a wall at `distance` along the
/// unit normal n from its centre towards the wall, the wall moving with `wall_velocity` and `wall_spin` about
/// `wall_centre`: j is the wall (a_j = 0). `point` receives the contact point x + a_i n.
template <int D>
[[gnu::always_inline]] inline PairKinematics<D> wall_pair_kinematics(const Vec<D>& normal, real distance, real r, const Vec<D>& x,
                                                                     const Vec<D>& v, const Spin<D>& w, const Vec<D>& wall_velocity,
                                                                     const Spin<D>& wall_spin, const Vec<D>& wall_centre, real dt,
                                                                     Vec<D>& point) {
    PairKinematics<D> k;
    k.normal = normal;
    k.distance = distance;
    k.contact_distance = r;
    const real overlap = r - distance;
    k.lever_i = r - 0.5 * overlap;  // centre to the contact point, along n
    point = x + k.lever_i * normal;
    const Vec<D> velocity_at_point = wall_velocity + cross(wall_spin, point - wall_centre);
    if constexpr (D == 2) {  // as for a particle pair: the arm is a n, and w x (a n) = a w t
        k.tangential_increment = (tangential_part(velocity_at_point - v, normal) - k.lever_i * w) * dt;
    } else {
        const Vec<D> relative_velocity = velocity_at_point - (v + cross(w, point - x));
        k.tangential_increment = tangential_part(relative_velocity, normal) * dt;
    }
    k.rotation_increment = (wall_spin - w) * dt;
    return k;
}

}  // namespace rockdem
