// The kinematics of one pair at step n, computed once (by the pair loop, the wall contacts and the SIMD lanes)
// and handed to whichever contact model the pair's interaction uses (contact/*.hpp). A model reads what it
// needs: the paper's brittle law the normal, the distances and the tangential increment; the parallel bond also
// the lever arms and the relative rotation.
#pragma once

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

}  // namespace rockdem
