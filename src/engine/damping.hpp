// Non-viscous (local) damping, Eqs. (15)-(16). The damping force opposes the velocity with a magnitude
// alpha times the magnitude of the resultant force. The paper's form uses the vectors as a whole; Cundall's
// per-component form (PFC's "local damping") applies the same rule to each Cartesian component.
#pragma once

#include <cmath>

#include "core/lanes.hpp"
#include "core/vec.hpp"

namespace rockdem {

enum class DampingForm : std::uint8_t {
    NonViscous,    ///< Eq. (16): F_damp = -alpha |F| v/|v|
    PerComponent,  ///< Cundall: F_damp,k = -alpha |F_k| sign(v_k)
};

/// -magnitude sign(v), and 0 where v is 0. Branch-free (the sign of a velocity component is unpredictable):
/// the same bits as -alpha |F| (v > 0 ? 1 : -1) with magnitude = alpha |F|.
inline real opposing(real magnitude, real v) { return v != 0 ? -std::copysign(magnitude, v) : 0.0; }

/// opposing() on two components at once, as bit operations on a pair of lanes: alpha |F_k| with the sign opposite
/// to v_k's, and +0 where v_k == 0. The same bits as the scalar rule, without the compare-and-branch per component
/// that the compiler makes of it.
inline void opposing_two(real alpha, const real force[2], const real velocity[2], real out[2]) {
    constexpr std::int64_t kSign = static_cast<std::int64_t>(0x8000000000000000ULL);
    const LaneBits2 sign = {kSign, kSign};
    const Lanes2 f = {force[0], force[1]}, v = {velocity[0], velocity[1]};
    const Lanes2 magnitude = alpha * (Lanes2)((LaneBits2)f & ~sign);                          // alpha |F_k|
    const LaneBits2 opposite = ((LaneBits2)magnitude & ~sign) | (((LaneBits2)v & sign) ^ sign);  // -copysign(magnitude, v_k)
    const Lanes2 d = (Lanes2)(opposite & (LaneBits2)(v != 0));                                // +0 where v_k == 0
    out[0] = d[0], out[1] = d[1];
}

/// Eq. (16) for a force (or a torque) F and the current velocity v (or angular velocity).
template <int D>
inline Vec<D> damping_force(DampingForm form, real alpha, const Vec<D>& force, const Vec<D>& velocity) {
    if (alpha == 0) return Vec<D>{};
    if (form == DampingForm::NonViscous) {
        const real speed = norm(velocity);
        if (speed == 0) return Vec<D>{};
        return velocity * (-alpha * norm(force) / speed);  // Eq. (16)
    }
    Vec<D> d{};
    opposing_two(alpha, &force.c[0], &velocity.c[0], &d.c[0]);
    for (int k = 2; k < D; ++k) d[k] = opposing(alpha * std::abs(force[k]), velocity[k]);
    return d;
}

/// The 2D rotational case: the torque and the angular velocity are scalars, and both forms coincide.
inline real damping_force(DampingForm, real alpha, real torque, real angular_velocity) {
    if (alpha == 0) return 0;
    return opposing(alpha * std::abs(torque), angular_velocity);  // Eq. (16)
}

}  // namespace rockdem
