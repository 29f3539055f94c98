// The critical time step, Eqs. (10)-(11): dt_cr = 2 / w_max, with w_max estimated from the mass-spring
// systems of the contact pairs. To make the pair estimate safe for a whole packing (where the highest mode
// is the collective spin of the particles, not a normal pair vibration), each particle's mass and moment
// of inertia are shared equally among its Z contacts (the element eigenvalue bound): then no frequency of
// the assembly exceeds the largest pair frequency
//   w_n^2 = k_n (Z_i/m_i + Z_j/m_j),   w_t^2 = k_t (Z_i/m_i + Z_j/m_j + Z_i r_i^2/I_i + Z_j r_j^2/I_j),
// and, for a contact model with rotational springs k_r (a bond's bending k_n I and twist k_s J), w_r^2 = k_r (Z_i/I_i + Z_j/I_j),
// with r the lever arm to the contact point (r + gap/2 for a bond made across a gap).
// A wall or an immovable particle contributes no terms (infinite mass).
#pragma once

#include <algorithm>
#include <cmath>

#include "core/vec.hpp"

namespace rockdem {

/// Inverse mass and inverse inertia per contact of one side of a pair (zero for a wall or a fixed particle).
struct PairSide {
    real contacts_per_mass = 0;     ///< Z / m
    real contacts_per_inertia = 0;  ///< Z r^2 / I
    real contacts_per_rotational_inertia = 0;  ///< Z / I (a rotational spring: a bond that carries a moment)
};

/// Square of the highest natural frequency of one contact pair, normal or tangential-rotational.
inline real pair_frequency_squared(real normal_stiffness, real shear_stiffness, const PairSide& a, const PairSide& b) {
    const real translational = a.contacts_per_mass + b.contacts_per_mass;
    const real w_n2 = normal_stiffness * translational;
    const real w_t2 = shear_stiffness * (translational + a.contacts_per_inertia + b.contacts_per_inertia);
    return std::max(w_n2, w_t2);
}

/// Square of the highest rotational frequency of a pair with a rotational spring of stiffness k_r [N m/rad]
/// (bending or twisting, the larger), w_r^2 = k_r (Z_i/I_i + Z_j/I_j).
inline real rotational_frequency_squared(real rotational_stiffness, const PairSide& a, const PairSide& b) {
    return rotational_stiffness * (a.contacts_per_rotational_inertia + b.contacts_per_rotational_inertia);
}

/// Eq. (11): dt_cr = 2 / w_max.
inline real critical_time_step_from(real max_frequency_squared) {
    return max_frequency_squared > 0 ? 2.0 / std::sqrt(max_frequency_squared) : INFINITY;
}

}  // namespace rockdem
