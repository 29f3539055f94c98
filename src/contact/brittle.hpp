// The paper's contact model, "brittle" (the default of [[interactions]] model): the elastic perfectly brittle
// bonded contact, Eqs. (12)-(14), and the compression-only Coulomb contact that replaces it once the bond has
// broken. Stateless kernels: the caller passes one pair's geometry and its history (state bits, tangential
// spring), and receives the force on particle i. The model's declaration (contact/contact_model.hpp) is at the end.
#pragma once

#include <cmath>
#include <cstdint>

#include "contact/contact_model.hpp"
#include "contact/pair_kinematics.hpp"
#include "core/vec.hpp"
#include "model/contact_state.hpp"
#include "model/material.hpp"

namespace rockdem {


/// Geometry of one pair at step n: what the brittle law reads of the pair's kinematics (brittle_geometry).
template <int D>
struct ContactGeometry {
    Vec<D> normal{};            ///< n, unit vector from i towards j (or towards the wall)
    real distance = 0;          ///< centre distance |x_j - x_i| (wall: centre to surface, signed for planes) [m]
    real contact_distance = 0;  ///< r_i + r_j (wall: r_i) [m]; overlap = contact_distance - distance
    Tangential<D> tangential_increment{};  ///< Delta u_t: relative tangential displacement of j w.r.t. i in the last step [m]
};

template <int D>
[[gnu::always_inline]] inline ContactGeometry<D> brittle_geometry(const PairKinematics<D>& k) {
    return {k.normal, k.distance, k.contact_distance, k.tangential_increment};
}

/// A tangential quantity as a vector of the plane: s t in 2D, the vector itself in 3D.
inline Vec2 in_contact_plane(real s, const Vec2& n) { return s * tangent_of(n); }
inline Vec3 in_contact_plane(const Vec3& u, const Vec3&) { return u; }

/// Bring the stored tangential spring of a 3D pair into the current contact plane (the pair may have
/// rotated), keeping its length. A 2D spring needs nothing: it is kept as its length along the tangent t,
/// which turns with the pair.
inline Vec3 rotate_into_contact_plane(const Vec3& u, const Vec3& n) {
    const real len2 = norm2(u);
    if (len2 == 0) return u;
    // v = u - (u.n) n, lengthened back to |u| by sqrt(|u|^2 / |v|^2) = (1 - e)^(-1/2), e = (u.n)^2 / |u|^2.
    // u lay in the last step's contact plane and n has turned by a small angle since, so e is tiny (the
    // angle squared): there the factor is 1 + e/2 + 3e^2/8 to rounding (the next term, 5e^3/16, is below
    // 1e-18 for e < 1e-6). 1/|u|^2 needs only u, so the processor finds it while the normal is being
    // computed: a division and a square root fewer on the pair's critical path.
    const real along_n = dot(u, n);
    const Vec3 v = u - along_n * n;
    const real e = along_n * along_n * (1.0 / len2);
    if (e < 1e-6) return v * (1.0 + e * (0.5 + 0.375 * e));
    const real v2 = norm2(v);
    if (v2 == 0) return Vec3{};
    return v * std::sqrt(len2 / v2);
}
/// 2D: the spring is its length along t, which turns with the pair; nothing to do.
inline real rotate_into_contact_plane(real s, const Vec2&) { return s; }

/// Elastic energy of a pair's springs, from what the slot keeps: F_n^2 / (2 k_n) + k_t |u_t|^2 / 2 (after a
/// Coulomb slip u_t is the cut-back spring, so this is |F_T|^2 / (2 k_t)). Computed when asked for (an
/// observable), not in every step.
template <int D>
inline real spring_energy(const ContactParams& p, real normal_force, const Tangential<D>& shear_displacement) {
    real e = 0;
    if (p.normal_stiffness > 0) e += 0.5 * normal_force * normal_force / p.normal_stiffness;
    e += 0.5 * p.shear_stiffness * norm2(shear_displacement);
    return e;
}

/// Compression-only normal spring with a tangential spring capped by Coulomb friction mu |F_n|
/// (the unbonded contact). u_t must already hold this step's increment.
template <int D>
inline ContactResponse<D> frictional_contact(const ContactParams& p, const ContactGeometry<D>& g,
                                             Tangential<D>& shear_displacement, std::uint8_t& state) {
    ContactResponse<D> r;
    const real overlap = g.contact_distance - g.distance;
    if (overlap <= 0) {  // apart: no force, and the tangential spring is released
        shear_displacement = Tangential<D>{};
        state &= std::uint8_t(~kTouching);
        return r;
    }
    state |= kTouching;
    r.normal_force = -p.normal_stiffness * overlap;  // Eq. (13), compression only
    Tangential<D> shear = p.shear_stiffness * shear_displacement;
    const real limit = p.friction_coefficient * std::abs(r.normal_force);  // Coulomb
    const real shear2 = norm2(shear);
    if (shear2 > limit * limit) {  // sliding: the spring is cut back to the friction limit
        shear = shear * (limit / std::sqrt(shear2));
        shear_displacement = shear / p.shear_stiffness;
    }
    r.shear_force = shear;
    r.force_on_i = r.normal_force * g.normal + in_contact_plane(shear, g.normal);
    return r;
}

/// A pair's response and its new history (u_t, state bits), handed back by value.
template <int D>
struct ContactUpdate {
    ContactResponse<D> response;
    Tangential<D> shear_displacement{};
    std::uint8_t state = 0;
};

/// frictional_contact with the geometry and the history by value. The pair loop calls the law through these
/// two, never by reference: once a call takes the loop's u_t or geometry by reference, the compiler keeps them
/// in memory for every pair (8 stores and 6 loads of each pair's values, even where the call is not made).
/// A wrapper rather than frictional_contact itself by value: written that way (tried), GCC builds the by-value
/// geometry in the pair loop again, and the B49k pair loop takes 2,712M instructions instead of 2,494M.
template <int D>
inline ContactUpdate<D> unbonded_contact(const ContactParams& p, const ContactGeometry<D> g, Tangential<D> u,
                                         std::uint8_t s) {
    ContactUpdate<D> c;
    c.response = frictional_contact(p, g, u, s);
    c.shear_displacement = u, c.state = s;
    return c;
}

/// The bond of a pair has just broken (Eq. 14): it is gone for good, and the pair carries the frictional contact
/// in the same step. Out of line (a bond breaks once) and by value (above).
template <int D>
[[gnu::noinline, gnu::cold]] ContactUpdate<D> break_bond(const ContactParams& p, const ContactGeometry<D> g,
                                                         Tangential<D> u, std::uint8_t s, bool tensile_break,
                                                         bool shear_break, real normal_force, real shear_force2) {
    ContactUpdate<D> c = unbonded_contact(p, g, u, std::uint8_t(s & ~kBonded));
    c.response.broke = tensile_break ? (shear_break ? BreakMode::TensileAndShear : BreakMode::Tensile) : BreakMode::Shear;
    c.response.normal_force_at_break = normal_force;
    c.response.shear_force_at_break = std::sqrt(shear_force2);
    return c;
}

/// One pair, bonded or not, Eqs. (13)-(14). A bond breaks at once and for good when the tensile force
/// exceeds R_n (F_n > R_n) or the shear force exceeds R_t (|F_T| > R_t); the pair then carries the
/// frictional contact in the same step. bond_length is d0, the centre distance at installation, so that
/// the normal spring of a bond is unstressed when it is made: u_n = |x_j - x_i| - d0. strength_factor
/// scales this bond's R_n and R_t (heterogeneous rock; 1 for the pair's own values).
template <int D>
[[gnu::always_inline]] inline ContactResponse<D> elastic_brittle_contact(const ContactParams& p,
                                                                         const ContactGeometry<D>& g, real bond_length,
                                                                         Tangential<D>& shear_displacement,
                                                                         std::uint8_t& state,
                                                                         real strength_factor = 1.0) {
    // Local copies of the pair's history, written back once at the end: through the references the compiler
    // has to store u_t and load it again between the steps below (they might alias p and g), and loading two
    // 8-byte stores as one 16-byte vector misses store-to-load forwarding. Same operations, same bits.
    // Always inlined into the pair loop, so that the response does not go through memory either.
    Tangential<D> u = rotate_into_contact_plane(shear_displacement, g.normal);
    std::uint8_t s = state;
    if (s & kFresh)
        s &= std::uint8_t(~kFresh);
    else
        u += g.tangential_increment;

    ContactResponse<D> r;
    if (s & kBonded) {
        const real normal_force = p.normal_stiffness * (g.distance - bond_length);  // Eq. (13)
        const Tangential<D> shear = p.shear_stiffness * u;                           // Eq. (13)
        const real shear_limit = strength_factor * p.bond_shear_strength;
        const bool tensile_break = normal_force > strength_factor * p.bond_tensile_strength;  // Eq. (14)
        const bool shear_break = norm2(shear) > shear_limit * shear_limit;                   // Eq. (14): |F_T| > R_t
        if (!tensile_break && !shear_break) {
            s |= kTouching;
            r.normal_force = normal_force;
            r.shear_force = shear;
            r.force_on_i = normal_force * g.normal + in_contact_plane(shear, g.normal);
        } else {
            const ContactUpdate<D> c = break_bond(p, g, u, s, tensile_break, shear_break, normal_force, norm2(shear));
            r = c.response, u = c.shear_displacement, s = c.state;
        }
    } else {
        const ContactUpdate<D> c = unbonded_contact(p, g, u, s);
        r = c.response, u = c.shear_displacement, s = c.state;
    }
    shear_displacement = u;
    state = s;
    return r;
}

/// The declaration of the brittle model. Its parameters are the table's own row (ContactParams); its history is
/// the contact list's shared fields (d0, the strength factor, u_t, F_n: model/contact_list.hpp), which every
/// model's linear contact uses, so it adds none. Its law is inlined into the pair loop and the 3D SIMD lanes
/// (elastic_brittle_contact); a break is logged with the trial F_n and |F_T| (BondBreak, engine/world.hpp).
struct Brittle {
    static constexpr const char* name = "brittle";
    using Parameters = ContactParams;
    template <int D>
    using History = NoHistory;
    static constexpr bool carries_moment = false;
    static constexpr bool walls = true;  ///< it acts between a particle and a wall too
    static constexpr const char* kStiffness2D = "Pa (N/m per m of thickness)";
    static constexpr const char* kStrength2D = "N/m (per m of thickness)";
    /// The keys of [[interactions]], Eqs. (13)-(14).
    static constexpr ModelParameter<ContactParams> parameters[] = {
        {"normal_stiffness", &ContactParams::normal_stiffness, kStiffness2D, "N/m", 1, 1e16, false, false,
         ParameterDefault::Required, 0, nullptr, 1, true, true},
        {"shear_stiffness", &ContactParams::shear_stiffness, kStiffness2D, "N/m", 0, 1e16, false, false,
         ParameterDefault::SameAs, 0, "normal_stiffness", 1, true, true},
        {"friction_coefficient", &ContactParams::friction_coefficient, "", "", 0, 100, false, false,
         ParameterDefault::Value, 0, nullptr, 1, true, false},
        {"bond_tensile_strength", &ContactParams::bond_tensile_strength, kStrength2D, "N", 0, 1e20, false, false,
         ParameterDefault::Value, 0, nullptr, 1, true, false},
        {"bond_shear_strength", &ContactParams::bond_shear_strength, kStrength2D, "N", 0, 1e20, false, false,
         ParameterDefault::Value, 0, nullptr, 1, true, false},
    };
    /// The row of the interaction table: the parameters themselves.
    static ContactParams contact_params(const Parameters& p) { return p; }
    /// Whether bonding (bond_touching_pairs) makes bonds of this pair: it has a bond strength.
    static bool bonds(const ContactParams& c, const Parameters&) {
        return c.bond_tensile_strength > 0 || c.bond_shear_strength > 0;
    }
    /// The springs of the critical time step (Eqs. 10-11): k_n and k_t; no rotational spring.
    static ContactStiffness time_step_stiffness(const ContactParams& c, const Parameters&, real, real, int) {
        return {c.normal_stiffness, c.shear_stiffness, 0, 0};
    }
    /// The energy of slot k's springs (spring_energy); r_i, r_j: its particles' radii.
    template <int D, typename List>
    static real energy(const ContactParams& c, const Parameters&, const List& list, std::size_t k, real, real) {
        return spring_energy<D>(c, list.normal_force[k], list.shear_displacement[k]);
    }
};


}  // namespace rockdem
