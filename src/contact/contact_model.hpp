// What a contact model declares, in one place (its file under contact/, registered in contact/contact_models.hpp):
//   - name: the value of [[interactions]] model = "...";
//   - Parameters and parameters(): its parameter struct and, per key, the member, units, default and range (the
//     scenario reader reads and checks them, docs/scenario_format.md lists them);
//   - History<D>: a struct of per-slot arrays with fields(), each {name, member, swap rule, fresh value}; every
//     operation on a contact list (resize, reserve, push_back, copy, renumbering's i/j swap, the checkpoint) is
//     applied over these fields (model/contact_list.hpp), and a model's arrays stay empty unless the run uses it;
//   - its law, its stiffness for the critical time step (Eqs. 10-11), its stored energy, its break rule and its
//     crack-log record (contact/brittle.hpp is the first one).
// The members the engine uses, for a model M (see Brittle):
//   name, Parameters, parameters[], History<D>, carries_moment, walls (whether it may act between a particle and a
//   wall), contact_params(p) (its linear contact: the interaction table's row), bonds(row, p) (whether bonding
//   makes bonds of the pair), time_step_stiffness(row, p, r_i, r_j, D), energy<D>(row, p, list, k, r_i, r_j), and, for every
//   model but the brittle law (which the pair loop and the SIMD lanes inline),
//   pair_force<D>(row, p, PairKinematics<D>, r_i, r_j, ModelSlot<D, History<D>>) -> PairOutcome<D>, called once per
//   step for each of its slots that may carry a force (bonded, or closer than the touching distance).
#pragma once

#include <cstdint>
#include <tuple>
#include <type_traits>
#include <vector>

#include "contact/pair_kinematics.hpp"
#include "core/vec.hpp"

namespace rockdem {

enum class BreakMode : std::uint8_t { None = 0, Tensile = 1, Shear = 2, TensileAndShear = 3 };

inline const char* break_mode_name(BreakMode m) {
    switch (m) {
        case BreakMode::Tensile: return "tensile";
        case BreakMode::Shear: return "shear";
        case BreakMode::TensileAndShear: return "tensile+shear";
        default: return "none";
    }
}

/// What the law returns for one pair.
template <int D>
struct ContactResponse {
    Vec<D> force_on_i{};       ///< F = n F_n + F_T, Eq. (12)
    real normal_force = 0;     ///< F_n, positive in tension
    Tangential<D> shear_force{};  ///< F_T (2D: along t, so that the torque on i is its lever times this)
    BreakMode broke = BreakMode::None;
    real normal_force_at_break = 0;  ///< trial F_n when the bond broke
    real shear_force_at_break = 0;   ///< trial |F_T| when the bond broke
};

/// What a model's law gives one slot besides the response: the couple on i beyond the moments of the force about
/// the lever arms [N m] (2D: N m/m; j receives -couple); zero for a model that carries no moment.
template <int D>
struct PairOutcome {
    ContactResponse<D> response;
    Spin<D> couple{};
};

/// What a model's law (Model::pair_force, for a model other than the brittle law) reads and writes of one slot of
/// the particle pairs: the shared fields and the model's own history (its arrays at slot k).
template <int D, typename History>
struct ModelSlot {
    std::size_t k;
    std::uint8_t& state;                   ///< ContactStateBits (kBonded: the model's bond is intact)
    Tangential<D>& shear_displacement;     ///< u_t of the linear contact [m]
    real bond_length;                      ///< d0 [m]
    real strength_factor;                  ///< the bond's strength factor (issue 4's spread; 1: the pair's values)
    History& history;
};

/// How a per-slot value changes when the pair's two ends trade places (a renumbering makes i > j, so that i and
/// j are swapped to keep i < j): the pair's normal and its relative motion reverse.
enum class SwapRule : std::uint8_t {
    Keep,        ///< symmetric in i and j: F_n, d0, a strength factor, the material pair
    Negate,      ///< a vector acting on i that now acts on the other end (a couple, a bond's shear force in 3D)
    NegateIn3D,  ///< a tangential quantity: negated in 3D; in 2D its length along t = (-n_y, n_x), which turns
                 ///< round with the pair, so the number stays (u_t)
    Swapped,     ///< a record with its own rule, T::swapped() (PairLoad: the two torques trade places)
};

/// One per-slot array of a contact list or of a model's history: the name it has in a checkpoint, where it
/// lives, its swap rule and the value of a fresh slot.
template <typename Owner, typename T>
struct SlotField {
    using value_type = T;
    const char* name;
    std::vector<T> Owner::*array;
    SwapRule swap;
    T fresh{};
};
template <typename Owner, typename T>
constexpr SlotField<Owner, T> slot_field(const char* name, std::vector<T> Owner::*array, SwapRule swap, T fresh = T{}) {
    return {name, array, swap, fresh};
}

/// The value of a slot whose two ends trade places.
template <int D, typename T>
T swapped_value(const T& v, SwapRule rule) {
    switch (rule) {
        case SwapRule::Keep: return v;
        case SwapRule::Negate:
            if constexpr (requires { -1.0 * v; }) return T(-1.0 * v);
            break;
        case SwapRule::NegateIn3D:
            if constexpr (requires { -1.0 * v; }) return D == 3 ? T(-1.0 * v) : v;
            break;
        case SwapRule::Swapped:
            if constexpr (requires { v.swapped(); }) return v.swapped();
            break;
    }
    return v;
}

/// A model with no per-slot history of its own.
struct NoHistory {
    static constexpr auto fields() { return std::tuple<>{}; }
};

/// The springs of one contact for the critical time step, Eqs. (10)-(11): the translational k_n and k_t [N/m]
/// (2D: Pa), against the particles' masses, and the rotational bending and twisting stiffnesses [N m/rad] (2D:
/// per metre of thickness), against their moments of inertia (0 for a model without them).
struct ContactStiffness {
    real normal = 0, shear = 0, bending = 0, twist = 0;
};

/// How a parameter left out of [[interactions]] is filled in.
enum class ParameterDefault : std::uint8_t {
    Required,  ///< none: the key must be given
    Value,     ///< `fallback`
    SameAs,    ///< the value of the parameter named `same_as` (read before it)
};

/// One parameter of a model, as [[interactions]] gives it: the key, the member of the model's Parameters, the
/// units (2D: per metre of thickness), the allowed interval, the default, and the factor from the file's unit to
/// the member's (degrees to radians: pi/180; otherwise 1).
template <typename P>
struct ModelParameter {
    const char* key;
    real P::*member;
    const char* unit_2d;
    const char* unit_3d;
    real min, max;
    bool min_open, max_open;
    ParameterDefault fallback_rule = ParameterDefault::Required;
    real fallback = 0;
    const char* same_as = nullptr;
    real to_member = 1;
    /// Editable between steps (Simulation::set_interaction_parameter); `stiffness`: the critical step depends on it.
    bool editable = false, stiffness = false;
    const char* unit(int dimension) const { return dimension == 2 ? unit_2d : unit_3d; }
    bool contains(real v) const { return (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max); }
};

/// The contact models a build knows, in registration order (the order is the model's number, ContactParams::model).
template <typename... Models>
struct ModelList {
    static constexpr std::size_t count = sizeof...(Models);
    /// f(Model{}, index) for every model, in order.
    template <typename F>
    static constexpr void for_each(F&& f) {
        std::size_t k = 0;
        (f(Models{}, k++), ...);
    }
    /// The number of model M.
    template <typename M>
    static constexpr std::uint8_t index_of() {
        std::uint8_t k = 0, found = 0xff;
        ((std::is_same_v<M, Models> ? (found = k, ++k) : ++k), ...);
        return found;
    }
    /// Every model's per-slot history (a contact list holds one of each; the unused ones stay empty).
    template <int D>
    using Histories = std::tuple<typename Models::template History<D>...>;
    /// Every model's parameters per material pair (InteractionTable).
    using ParameterTables = std::tuple<std::vector<typename Models::Parameters>...>;
};

}  // namespace rockdem
