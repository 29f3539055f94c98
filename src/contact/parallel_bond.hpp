// The parallel bond of Potyondy & Cundall (2004, IJRMMS 41:1329, "PC2004"): a cemented patch between two
// particles that carries a force and a moment, in parallel with the linear contact springs of the unbonded
// contact (k_n, k_t, mu: frictional_contact of contact_law.hpp). Once the bond breaks the pair is that Coulomb
// contact alone, for good.
//
// The patch is a disc (3D) or a strip (2D, per metre of thickness) of radius Rb = lambda min(r_i, r_j):
//   2D: A = 2 Rb,       I = (2/3) Rb^3                   (per metre of thickness: m^2/m, m^4/m)
//   3D: A = pi Rb^2,    I = pi Rb^4 / 4,   J = pi Rb^4 / 2
// with stiffnesses per unit area kb_n, kb_s [Pa/m]. Its force and moment on particle i (-force, -moment on j):
//   Fb_n = kb_n A (d - d0)                                     normal, tension positive (total, as Eq. 13)
//   Fb_s <- Fb_s + kb_s A du_t                                 shear, incremental
//   Mb_b <- Mb_b + kb_n I dtheta_b                             bending (2D: about the out-of-plane axis)
//   Mb_t <- Mb_t + kb_s J dtheta_t                             twist (3D: about n)
// du_t and dtheta = (w_j - w_i) dt are the pair's increments of the last step (PairKinematics; dtheta_t =
// (dtheta.n) n, dtheta_b = dtheta - dtheta_t). The stresses at the patch's rim:
//   sigma = Fb_n / A + beta |Mb_b| Rb / I                      (tension positive)
//   tau   = |Fb_s| / A (+ beta |Mb_t| Rb / J in 3D)
// The bond breaks in tension when sigma > sigma_c, in shear when tau > c - sigma_n tan(phi) with sigma_n =
// Fb_n / A (tension positive, as PFC writes it: compression raises the shear strength). A strength factor per
// bond scales sigma_c and c (bond_strength_spread.hpp).
//
// The normal force is total, not incremental: Fb_n follows from d and d0 exactly, as the paper's bond does,
// so it does not drift with rounding, the tensile break is tested against the exact stretch, and A (which
// depends only on the radii) never changes. The shear force and the moments have no such total form (the
// relative rotation of two spheres is not a vector sum of their spins), so they are accumulated. The twist is
// kept as a number along n and the bending as a vector in the contact plane, each carried into the new contact
// plane as the tangential spring is (rotate_into_contact_plane): one vector for both, decomposed again along
// the new normal, would turn part of the bending into twist at every step the normal tilts.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include <tuple>
#include <vector>

#include "contact/brittle.hpp"
#include "contact/contact_model.hpp"
#include "contact/pair_kinematics.hpp"
#include "core/vec.hpp"
#include "model/contact_state.hpp"
#include "model/material.hpp"

namespace rockdem {

/// The parameters of one parallel-bond interaction (a pair of materials). 2D: per metre of thickness.
struct ParallelBondParams {
    // The linear contact springs in parallel with the bond, and alone once it has broken (frictional_contact).
    real normal_stiffness = 0.0;        ///< k_n [N/m] (2D: Pa)
    real shear_stiffness = 0.0;         ///< k_t [N/m] (2D: Pa)
    real friction_coefficient = 0.0;    ///< mu
    // The patch.
    real radius_multiplier = 1.0;       ///< lambda: Rb = lambda min(r_i, r_j), > 0
    real bond_normal_stiffness = 0.0;   ///< kb_n, normal stiffness per unit area of the patch [Pa/m]
    real bond_shear_stiffness = 0.0;    ///< kb_s, shear stiffness per unit area [Pa/m]
    real bond_tensile_strength = 0.0;   ///< sigma_c, tensile strength of the patch [Pa]
    real bond_cohesion = 0.0;           ///< c, shear strength at zero normal stress [Pa]
    real bond_friction_angle = 0.0;     ///< phi [rad] (the file gives degrees, in [0, 90))
    real bond_friction_tangent = 0.0;   ///< tan(phi), derived from phi by ParallelBond::prepared (InteractionTable::set_model)
    real moment_contribution = 1.0;     ///< beta in [0, 1]: the share of the moments in the rim stresses
};

/// The linear contact springs of a parallel bond, as the unbonded contact takes them.
inline ContactParams linear_springs(const ParallelBondParams& p) {
    ContactParams c;
    c.normal_stiffness = p.normal_stiffness;
    c.shear_stiffness = p.shear_stiffness;
    c.friction_coefficient = p.friction_coefficient;
    return c;
}

/// The patch's section: its radius, area, moment of inertia about a diameter and polar moment, and the factors
/// of its rim stresses. 2D per metre of thickness (A in m^2/m, I in m^4/m; no twist, J = 0).
struct BondSection {
    real radius = 0;          ///< Rb [m]
    real area = 0;            ///< A [m^2] (2D: m^2/m)
    real inertia = 0;         ///< I [m^4] (2D: m^4/m)
    real polar = 0;           ///< J [m^4] (3D only)
    real per_area = 0;        ///< 1 / A
    real bending_factor = 0;  ///< Rb / I: the rim stress of a unit bending moment
    real twist_factor = 0;    ///< Rb / J (3D only)
};

template <int D>
inline BondSection bond_section(real radius_multiplier, real r_i, real r_j) {
    BondSection s;
    s.radius = radius_multiplier * std::min(r_i, r_j);
    const real r2 = s.radius * s.radius, inv = 1.0 / s.radius;  // one division for the three factors
    if constexpr (D == 2) {
        s.area = 2.0 * s.radius;                  // a strip 2 Rb wide, 1 m deep
        s.inertia = (2.0 / 3.0) * r2 * s.radius;  // (1 m) (2 Rb)^3 / 12
        s.per_area = 0.5 * inv;
        s.bending_factor = 1.5 * inv * inv;
    } else {
        constexpr real inv_pi = 1.0 / std::numbers::pi;
        s.area = std::numbers::pi * r2;
        s.inertia = 0.25 * std::numbers::pi * r2 * r2;
        s.polar = 0.5 * std::numbers::pi * r2 * r2;
        s.per_area = inv_pi * inv * inv;
        s.bending_factor = 4.0 * s.per_area * inv;
        s.twist_factor = 2.0 * s.per_area * inv;
    }
    return s;
}

/// The bond's own history, beside the linear spring's u_t and the state bits that every slot keeps. All act
/// on particle i (particle j receives the opposite).
template <int D>
struct ParallelBondHistory {
    real normal_force = 0;            ///< Fb_n of the last step, tension positive [N] (2D: N/m): kb_n A (d - d0),
                                      ///< kept for the energy and the output (the law recomputes it)
    Tangential<D> shear_force{};      ///< Fb_s, in the contact plane (2D: along t) [N] (2D: N/m)
    Tangential<D> bending_moment{};   ///< Mb_b [N m] (2D: N m/m, about the out-of-plane axis; 3D: in the contact plane)
    real twist_moment = 0;            ///< Mb_t, along n [N m] (3D; 0 in 2D)
};

/// The stiffnesses a parallel-bond pair puts between its particles, for the critical time step (Eqs. 10-11):
/// the linear contact springs and the patch in parallel, and the patch's rotational springs.
struct ParallelBondStiffness {
    real normal = 0;   ///< k_n + kb_n A [N/m] (2D: Pa)
    real shear = 0;    ///< k_t + kb_s A [N/m] (2D: Pa)
    real bending = 0;  ///< kb_n I [N m/rad] (2D: N m/rad per m)
    real twist = 0;    ///< kb_s J [N m/rad] (3D; 0 in 2D)
};

template <int D>
inline ParallelBondStiffness parallel_bond_stiffness(const ParallelBondParams& p, real r_i, real r_j) {
    const BondSection s = bond_section<D>(p.radius_multiplier, r_i, r_j);
    return {p.normal_stiffness + p.bond_normal_stiffness * s.area, p.shear_stiffness + p.bond_shear_stiffness * s.area,
            p.bond_normal_stiffness * s.inertia,
            p.bond_shear_stiffness * s.polar};
}

/// The rim stresses of the patch, PC2004: sigma = Fb_n/A + beta |Mb_b| Rb/I, tau = |Fb_s|/A (+ beta |Mb_t| Rb/J).
struct BondStress {
    real normal = 0;   ///< sigma_n = Fb_n / A, tension positive [Pa] (what the shear strength depends on)
    real tensile = 0;  ///< sigma [Pa]
    real shear = 0;    ///< tau [Pa]
};

template <int D>
inline BondStress bond_stress(const ParallelBondParams& p, const BondSection& s, const ParallelBondHistory<D>& h) {
    BondStress t;
    t.normal = h.normal_force * s.per_area;
    t.tensile = t.normal + p.moment_contribution * norm(h.bending_moment) * s.bending_factor;
    t.shear = norm(h.shear_force) * s.per_area;
    if constexpr (D == 3) t.shear += p.moment_contribution * std::abs(h.twist_moment) * s.twist_factor;
    return t;
}

/// Whether tau > c - sigma_n tan(phi), sigma_n tension positive: PC2004's shear strength.
inline bool exceeds_shear_strength(const BondStress& s, real cohesion, real friction_tangent) {
    return s.shear > cohesion - s.normal * friction_tangent;
}

/// What the parallel bond returns for one pair.
template <int D>
struct ParallelBondResponse {
    /// The linear springs and the patch together: force_on_i = n F_n + F_T, normal_force = F_n (tension
    /// positive) and shear_force = F_T, each the contact's plus the bond's; broke, and at a break the bond's
    /// trial Fb_n and |Fb_s| (the crack log's normal and shear force).
    ContactResponse<D> contact;
    /// The bond's moment on i, Mb_b + Mb_t n (-couple on j): beyond the torques of the force about the lever
    /// arms, a_i (n x F) on i and a_j (n x F) on j.
    Spin<D> couple_on_i{};
    /// The bond's rim stresses this step (at a break: the trial ones that broke it; 0 when unbonded).
    BondStress stress{};
};

/// A pair's response and its new history, handed back by value.
template <int D>
struct ParallelBondUpdate {
    ParallelBondResponse<D> response;
    Tangential<D> shear_displacement{};  ///< u_t of the linear spring
    std::uint8_t state = 0;              ///< ContactStateBits
    ParallelBondHistory<D> bond{};       ///< zero once the bond has broken
};

/// One parallel-bond pair at step n: a pure function of the parameters, the pair's kinematics, the radii, the
/// installation distance d0 (the bond is unstressed at d = d0), the bond's strength factor and the history
/// (u_t, state bits, the bond's forces and moments) of the last step. A bond breaks at once and for good
/// (strict inequalities, as Eq. 14), and the pair then carries the frictional contact in the same step.
template <int D>
inline ParallelBondUpdate<D> parallel_bond_contact(const ParallelBondParams& p, const PairKinematics<D>& kin, real r_i,
                                                   real r_j, real bond_length, real strength_factor,
                                                   Tangential<D> shear_displacement, std::uint8_t state,
                                                   ParallelBondHistory<D> bond) {
    const Vec<D>& n = kin.normal;
    const ContactGeometry<D> g{n, kin.distance, kin.contact_distance, kin.tangential_increment};
    const ContactParams springs = linear_springs(p);
    ParallelBondUpdate<D> c;
    // The linear spring of the last step, carried into this step's contact plane, with this step's increment.
    Tangential<D> u = rotate_into_contact_plane(shear_displacement, n);
    const bool fresh = state & kFresh;  // installed at the present positions: no increment yet
    std::uint8_t s = std::uint8_t(state & ~kFresh);
    if (!fresh) u += kin.tangential_increment;

    if (!(s & kBonded)) {  // broken (or never bonded): the frictional contact alone
        const ContactUpdate<D> f = unbonded_contact(springs, g, u, s);
        c.response.contact = f.response, c.shear_displacement = f.shear_displacement, c.state = f.state;
        return c;
    }

    // The bond: its history carried into this step's contact plane, then this step's increments.
    const BondSection sec = bond_section<D>(p.radius_multiplier, r_i, r_j);
    bond.normal_force = p.bond_normal_stiffness * sec.area * (kin.distance - bond_length);
    bond.shear_force = rotate_into_contact_plane(bond.shear_force, n);
    bond.bending_moment = rotate_into_contact_plane(bond.bending_moment, n);
    if (!fresh) {
        bond.shear_force += (p.bond_shear_stiffness * sec.area) * kin.tangential_increment;
        if constexpr (D == 2) {
            bond.bending_moment += (p.bond_normal_stiffness * sec.inertia) * kin.rotation_increment;
        } else {
            const real twist = dot(kin.rotation_increment, n);
            bond.bending_moment += (p.bond_normal_stiffness * sec.inertia) * (kin.rotation_increment - twist * n);
            bond.twist_moment += p.bond_shear_stiffness * sec.polar * twist;
        }
    }
    const BondStress stress = bond_stress<D>(p, sec, bond);
    const bool tensile_break = stress.tensile > strength_factor * p.bond_tensile_strength;
    const bool shear_break = exceeds_shear_strength(stress, strength_factor * p.bond_cohesion, p.bond_friction_tangent);
    c.response.stress = stress;
    if (tensile_break || shear_break) {  // the paper's bond's break (Eq. 14), with the bond's trial forces logged
        const ContactUpdate<D> f =
            break_bond(springs, g, u, s, tensile_break, shear_break, bond.normal_force, norm2(bond.shear_force));
        c.response.contact = f.response, c.shear_displacement = f.shear_displacement, c.state = f.state;
        return c;  // c.bond stays zero: the bond is gone
    }

    // Intact: the linear springs (compression only, Coulomb-capped shear) and the patch in parallel.
    const ContactUpdate<D> f = unbonded_contact(springs, g, u, s);
    ContactResponse<D>& r = c.response.contact;
    r.normal_force = f.response.normal_force + bond.normal_force;
    r.shear_force = f.response.shear_force + bond.shear_force;
    r.force_on_i = r.normal_force * n + in_contact_plane(r.shear_force, n);
    if constexpr (D == 2)
        c.response.couple_on_i = bond.bending_moment;
    else
        c.response.couple_on_i = bond.bending_moment + bond.twist_moment * n;
    c.shear_displacement = f.shear_displacement;
    c.state = std::uint8_t(f.state | kTouching);  // a bond carries force even across a gap
    c.bond = bond;
    return c;
}

/// The elastic energy of a parallel-bond pair, from what its slot keeps: the linear springs' F_n (the slot's
/// total normal_force less the bond's) and u_t (spring_energy), and the patch's
///   Fb_n^2 / (2 kb_n A) + |Fb_s|^2 / (2 kb_s A) + |Mb_b|^2 / (2 kb_n I) + Mb_t^2 / (2 kb_s J)   [J] (2D: J/m).
template <int D>
inline real parallel_bond_energy(const ParallelBondParams& p, real r_i, real r_j, real normal_force,
                                 const Tangential<D>& shear_displacement, const ParallelBondHistory<D>& h) {
    real e = spring_energy<D>(linear_springs(p), normal_force - h.normal_force, shear_displacement);
    const BondSection s = bond_section<D>(p.radius_multiplier, r_i, r_j);
    if (p.bond_normal_stiffness > 0)
        e += 0.5 * (h.normal_force * h.normal_force / s.area + norm2(h.bending_moment) / s.inertia) /
             p.bond_normal_stiffness;
    if (p.bond_shear_stiffness > 0) {
        e += 0.5 * norm2(h.shear_force) / (p.bond_shear_stiffness * s.area);
        if constexpr (D == 3) e += 0.5 * h.twist_moment * h.twist_moment / (p.bond_shear_stiffness * s.polar);
    }
    return e;
}

/// The parallel bond as a contact model of the registry (contact/contact_model.hpp, contact/contact_models.hpp).
struct ParallelBond {
    static constexpr const char* name = "parallel_bond";
    using Parameters = ParallelBondParams;
    /// The parameters with their derived constants (tan phi), as the interaction table keeps them.
    static Parameters prepared(Parameters p) {
        p.bond_friction_tangent = std::tan(p.bond_friction_angle);
        return p;
    }
    /// The bond's history per slot, beside the slot's u_t, state and F_n (model/contact_list.hpp): the arrays of
    /// ParallelBondHistory, with their swap rules (a renumbering trades the pair's ends: the normal and the relative
    /// motion turn round). Fb_n and the twist are symmetric; the bending moment acts on the other end (negated); the
    /// shear force is a tangential quantity, as u_t (negated in 3D, its length along t kept in 2D).
    template <int D>
    struct History {
        std::vector<real> bond_normal_force;
        std::vector<Tangential<D>> bond_shear_force;
        std::vector<Tangential<D>> bond_bending_moment;
        std::vector<real> bond_twist_moment;  ///< 3D (empty in 2D)
        static constexpr auto fields() {
            auto planar = std::tuple{slot_field("bond_normal_force", &History::bond_normal_force, SwapRule::Keep),
                                     slot_field("bond_shear_force", &History::bond_shear_force, SwapRule::NegateIn3D),
                                     slot_field("bond_bending_moment", &History::bond_bending_moment, SwapRule::Negate)};
            if constexpr (D == 3)
                return std::tuple_cat(planar, std::tuple{slot_field("bond_twist_moment", &History::bond_twist_moment, SwapRule::Keep)});
            else
                return planar;
        }
        ParallelBondHistory<D> at(std::size_t k) const {
            ParallelBondHistory<D> h{bond_normal_force[k], bond_shear_force[k], bond_bending_moment[k], 0};
            if constexpr (D == 3) h.twist_moment = bond_twist_moment[k];
            return h;
        }
        void set(std::size_t k, const ParallelBondHistory<D>& h) {
            bond_normal_force[k] = h.normal_force, bond_shear_force[k] = h.shear_force, bond_bending_moment[k] = h.bending_moment;
            if constexpr (D == 3) bond_twist_moment[k] = h.twist_moment;
        }
    };
    static constexpr bool carries_moment = true;
    static constexpr bool walls = false;  ///< a parallel bond between a particle and a wall is refused
    static constexpr const char* kStiffness2D = "Pa (N/m per m of thickness)";
    /// The keys of [[interactions]] model = "parallel_bond" (docs/scenario_format.md).
    static constexpr ModelParameter<ParallelBondParams> parameters[] = {
        {"normal_stiffness", &ParallelBondParams::normal_stiffness, kStiffness2D, "N/m", 1, 1e16, false, false,
         ParameterDefault::Required, 0, nullptr, 1, true, true},
        {"shear_stiffness", &ParallelBondParams::shear_stiffness, kStiffness2D, "N/m", 0, 1e16, false, false,
         ParameterDefault::SameAs, 0, "normal_stiffness", 1, true, true},
        {"friction_coefficient", &ParallelBondParams::friction_coefficient, "", "", 0, 100, false, false,
         ParameterDefault::Value, 0, nullptr, 1, true, false},
        {"radius_multiplier", &ParallelBondParams::radius_multiplier, "", "", 0, 10, true, false,
         ParameterDefault::Value, 1, nullptr, 1, true, true},
        {"bond_normal_stiffness", &ParallelBondParams::bond_normal_stiffness, "Pa/m", "Pa/m", 0, 1e20, false, false,
         ParameterDefault::Required, 0, nullptr, 1, true, true},
        {"bond_shear_stiffness", &ParallelBondParams::bond_shear_stiffness, "Pa/m", "Pa/m", 0, 1e20, false, false,
         ParameterDefault::SameAs, 0, "bond_normal_stiffness", 1, true, true},
        {"bond_tensile_strength", &ParallelBondParams::bond_tensile_strength, "Pa", "Pa", 0, 1e12, false, false,
         ParameterDefault::Required, 0, nullptr, 1, true, false},
        {"bond_cohesion", &ParallelBondParams::bond_cohesion, "Pa", "Pa", 0, 1e12, false, false,
         ParameterDefault::Required, 0, nullptr, 1, true, false},
        {"bond_friction_angle", &ParallelBondParams::bond_friction_angle, "deg", "deg", 0, 90, false, true,
         ParameterDefault::Value, 0, nullptr, std::numbers::pi / 180, true, false},
        {"moment_contribution", &ParallelBondParams::moment_contribution, "", "", 0, 1, false, false,
         ParameterDefault::Value, 1, nullptr, 1, true, false},
    };
    /// The row of the interaction table: the linear contact springs (no bond strengths of the paper's law).
    static ContactParams contact_params(const Parameters& p) { return linear_springs(p); }
    /// Whether bonding (bond_touching_pairs) makes bonds of this pair: it has a bond strength.
    static bool bonds(const ContactParams&, const Parameters& p) { return p.bond_tensile_strength > 0 || p.bond_cohesion > 0; }
    /// The springs of the critical time step (Eqs. 10-11) of a bonded pair of radii r_i, r_j: the linear springs
    /// and the patch in parallel, and its bending and twisting springs kb_n I, kb_s J.
    static ContactStiffness time_step_stiffness(const ContactParams&, const Parameters& p, real r_i, real r_j, int dimension) {
        const ParallelBondStiffness k = dimension == 2 ? parallel_bond_stiffness<2>(p, r_i, r_j) : parallel_bond_stiffness<3>(p, r_i, r_j);
        return {k.normal, k.shear, k.bending, k.twist};
    }
    /// The law for one slot (called by World::compute_model_pair_force): parallel_bond_contact on the slot's history.
    template <int D>
    static PairOutcome<D> pair_force(const ContactParams&, const Parameters& p, const PairKinematics<D>& kin, real r_i,
                                     real r_j, ModelSlot<D, History<D>>& slot) {
        const ParallelBondUpdate<D> u = parallel_bond_contact<D>(p, kin, r_i, r_j, slot.bond_length, slot.strength_factor,
                                                                 slot.shear_displacement, slot.state, slot.history.at(slot.k));
        slot.shear_displacement = u.shear_displacement;
        slot.state = u.state;
        slot.history.set(slot.k, u.bond);
        return {u.response.contact, u.response.couple_on_i};
    }
    /// The energy of slot k (parallel_bond_energy), its particles of radii r_i, r_j.
    template <int D, typename List>
    static real energy(const ContactParams&, const Parameters& p, const List& list, std::size_t k, real r_i, real r_j) {
        const auto& h = std::get<History<D>>(list.history);
        return parallel_bond_energy<D>(p, r_i, r_j, list.normal_force[k], list.shear_displacement[k], h.at(k));
    }
};

}  // namespace rockdem
