// The persistent contact list: one flat structure of arrays, one slot per candidate pair, sorted by key
// (i, j). A slot keeps its pair's history between steps (bond, tangential spring) and receives that pair's
// force every step, so that the forces can be summed per particle in a fixed order (deterministic for any
// thread count). Particle-particle pairs and particle-wall pairs live in two lists of the same type; for a
// wall pair, j is the index of the wall primitive.
//
// The slot's fields are declared once (ContactList::fields, and each model's History<D>::fields, see
// contact/contact_model.hpp): resize, reserve, push_back, the copy of a slot, the swap of its two ends and the
// checkpoint all go over those declarations. The arrays of a model's history, and the couple array, exist only
// while the list uses them (use_model); otherwise they stay empty and cost nothing.
#pragma once

#include <cstdint>
#include <tuple>
#include <utility>
#include <vector>

#include "contact/contact_models.hpp"
#include "core/vec.hpp"
#include "model/contact_state.hpp"

namespace rockdem {

/// What a slot gives its two particles this step, in one record: the per-particle gather reads the force and
/// one torque together, from one place (the slots a particle meets as j lie far apart in the list).
template <int D>
struct PairLoad;

/// 2D (32 bytes): the two torques about the out-of-plane axis.
template <>
struct PairLoad<2> {
    Vec2 force{};          ///< F = n F_n + F_T acting on i (j receives -F) [N/m]
    real torque[2] = {};   ///< on i, (c - x_i) x F, and on j, (c - x_j) x (-F) [N m/m] (a wall pair: 0 on j)
    real torque_on(int side) const { return torque[side]; }  ///< side 0: on i, 1: on j
    /// The same record with i and j trading places.
    PairLoad swapped() const { return {-1.0 * force, {torque[1], torque[0]}}; }
};

/// 3D (64 bytes, one cache line): both torques lie along n x F, because both lever arms lie along n, so the
/// record keeps n x F once and the two arm lengths: T_i = a_i (n x F), T_j = (-a_j n) x (-F) = a_j (n x F).
template <>
struct alignas(64) PairLoad<3> {
    Vec3 force{};        ///< F = n F_n + F_T acting on i (j receives -F) [N]
    Vec3 moment{};       ///< n x F [N]
    real arm[2] = {};    ///< a_i and a_j: from x_i along n, and from x_j along -n, to the contact point [m] (a wall pair: 0 for j)
    Vec3 torque_on(int side) const { return arm[side] * moment; }  ///< side 0: on i, 1: on j; T = a (n x F)
    /// The same record with i and j trading places (n and F both change sign: n x F stays).
    PairLoad swapped() const { return {-1.0 * force, moment, {arm[1], arm[0]}}; }
};
static_assert(sizeof(PairLoad<2>) == 32 && sizeof(PairLoad<3>) == 64);

template <int D>
struct ContactList {
    std::vector<Index> i;                  ///< first particle (i < j for particle pairs)
    std::vector<Index> j;                  ///< second particle, or the wall primitive
    std::vector<std::int32_t> pair;        ///< index of the material pair in the InteractionTable
    std::vector<std::uint8_t> state;       ///< ContactStateBits
    std::vector<real> bond_length;         ///< d0: centre distance when the bond was installed [m]
    /// The bond's strengths are R_n and R_t of its material pair times this factor (1: the pair's values;
    /// drawn per bond from a spread when the rock is heterogeneous, see bond_strength_spread.hpp).
    std::vector<float> bond_strength_factor;
    /// u_t, accumulated incrementally in the contact plane [m]. 2D: its signed length along t = (-n_y, n_x),
    /// which turns with the pair (so that a swap of i and j, turning both u_t and t round, leaves it as it is).
    std::vector<Tangential<D>> shear_displacement;
    std::vector<real> normal_force;        ///< F_n, positive in tension [N] (2D: N/m), Eq. (12)
    using Load = PairLoad<D>;
    std::vector<Load> load;
    /// 3D only, while the list uses a model that carries a moment: the couple on i this step beyond the moments of
    /// the force about the lever arms [N m] (j receives -couple). In 2D the couple is folded into PairLoad's torques.
    std::vector<Spin<D>> couple;
    /// Each registered model's own per-slot history (empty unless the list uses that model).
    ContactModels::Histories<D> history;

    /// The fields every slot has: the contact's key, its material pair, its state and the linear contact's history,
    /// shared by all models (the brittle law's own; the parallel bond's linear springs), and this step's load.
    static constexpr auto fields() {
        return std::tuple{slot_field("i", &ContactList::i, SwapRule::Keep),
                          slot_field("j", &ContactList::j, SwapRule::Keep),
                          slot_field("pair", &ContactList::pair, SwapRule::Keep),
                          slot_field("state", &ContactList::state, SwapRule::Keep),
                          slot_field("bond_length", &ContactList::bond_length, SwapRule::Keep),
                          slot_field("bond_strength_factor", &ContactList::bond_strength_factor, SwapRule::Keep, 1.0f),
                          slot_field("shear_displacement", &ContactList::shear_displacement, SwapRule::NegateIn3D),
                          slot_field("normal_force", &ContactList::normal_force, SwapRule::Keep),
                          slot_field("load", &ContactList::load, SwapRule::Swapped)};
    }
    static constexpr auto couple_fields() { return std::tuple{slot_field("couple", &ContactList::couple, SwapRule::Negate)}; }

    std::size_t size() const { return i.size(); }
    bool bonded(std::size_t k) const { return state[k] & kBonded; }
    bool touching(std::size_t k) const { return state[k] & kTouching; }

    /// Whether the list holds model number m's history (always for the brittle law, which has none) and the couples.
    bool uses_model(std::size_t m) const { return used_ & (1u << m); }
    bool uses_couple() const { return used_ & kCoupleBit; }
    /// Whether the list holds slots of a model other than the paper's brittle law (their slots carry kOtherModel).
    bool holds_other_models() const { return (used_ & ~kCoupleBit) != (1u << model_number<Brittle>()); }
    /// From now on the list holds model number m's history (and, in 3D, the couples if m carries a moment), every
    /// existing slot with the fresh values.
    void use_model(std::size_t m) {
        std::uint32_t bits = used_ | (1u << m);
        with_contact_model(m, [&](auto model) {
            if (decltype(model)::carries_moment && D == 3) bits |= kCoupleBit;
        });
        adopt(bits);
    }
    /// f(field, owner) for every field the list holds: owner.*field.array is the array (owner: the list, or a
    /// model's history in it).
    template <typename F>
    void for_each_field(F&& f) { visit(f, *this); }
    template <typename F>
    void for_each_field(F&& f) const { visit(f, *this); }
    /// f(field, owner here, owner in other) for every field this list holds (other must hold them too).
    template <typename F>
    void for_each_field_with(const ContactList& other, F&& f) const { visit(f, *this, other); }
    /// The bits of the groups the list holds (for a checkpoint): bit m for model number m, bit 31 the couples.
    std::uint32_t used_groups() const { return used_; }

    void clear() { resize(0); }
    void resize(std::size_t n) {
        for_each_field([&](const auto& f, auto& owner) { (owner.*f.array).resize(n, f.fresh); });
    }
    void reserve(std::size_t n) {
        for_each_field([&](const auto& f, auto& owner) { (owner.*f.array).reserve(n); });
    }
    /// Slot k carries nothing this step (apart and unbonded, or yielded): no force, no torque, and
    /// its tangential spring and touching/fresh bits are cleared (the bond bit is kept as it is).
    void separate(std::size_t k) {
        state[k] = std::uint8_t(state[k] & ~(kTouching | kFresh));
        shear_displacement[k] = Tangential<D>{};
        normal_force[k] = 0;
        load[k] = Load{};
        if (uses_couple()) couple[k] = Spin<D>{};
    }
    /// Append a fresh slot with no history; `slot_state`: its first state bits (InteractionTable::slot_state: the
    /// other-model bit of its pair's model).
    void push_back(Index a, Index b, std::int32_t pair_index, std::uint8_t slot_state) {
        for_each_field([&](const auto& f, auto& owner) { (owner.*f.array).push_back(f.fresh); });
        i.back() = a, j.back() = b, pair.back() = pair_index, state.back() = slot_state;
    }
    /// Append slot k of another list, with all its history (this list then holds every field the other holds).
    void push_back_copy(const ContactList& o, std::size_t k) {
        if ((used_ | o.used_) != used_) adopt(used_ | o.used_);
        visit([&](const auto& f, auto& mine, const auto& theirs) { (mine.*f.array).push_back((theirs.*f.array)[k]); }, *this, o);
    }
    /// Make this list `source.size()` slots long, slot k a copy of o's slot source[k] with all its history, or a fresh
    /// slot where source[k] < 0 (its ends, material pair and state bits for the caller to set). One pass per field:
    /// what a neighbour-list rebuild does with the old list, without a push_back per field and slot.
    void assemble_from(const ContactList& o, const std::vector<std::ptrdiff_t>& source) {
        if ((used_ | o.used_) != used_) adopt(used_ | o.used_);
        const std::size_t n = source.size();
        visit([&](const auto& f, auto& mine, const auto& theirs) {
            auto& out = mine.*f.array;
            const auto& in = theirs.*f.array;
            out.resize(n);
            for (std::size_t k = 0; k < n; ++k) out[k] = source[k] >= 0 ? in[std::size_t(source[k])] : f.fresh;
        }, *this, o);
    }
    /// Slot k's two ends trade places (i and j swapped to keep i < j): each field by its swap rule.
    void swap_ends(std::size_t k) {
        for_each_field([&](const auto& f, auto& owner) {
            auto& a = owner.*f.array;
            a[k] = swapped_value<D>(a[k], f.swap);
        });
    }

private:
    static constexpr std::uint32_t kCoupleBit = 1u << 31;
    std::uint32_t used_ = 1u << model_number<Brittle>();

    /// f(field, owner in lists[0], owner in lists[1], ...) for every field that lists[0] holds.
    template <typename F, typename First, typename... Lists>
    static void visit(F&& f, First& first, Lists&... lists) {
        std::apply([&](const auto&... field) { (f(field, first, lists...), ...); }, fields());
        if (first.uses_couple()) std::apply([&](const auto&... field) { (f(field, first, lists...), ...); }, couple_fields());
        visit_models(f, std::make_index_sequence<ContactModels::count>{}, first, lists...);
    }
    template <typename F, std::size_t... M, typename First, typename... Lists>
    static void visit_models(F& f, std::index_sequence<M...>, First& first, Lists&... lists) {
        (visit_history<M>(f, first, lists...), ...);
    }
    template <std::size_t M, typename F, typename First, typename... Lists>
    static void visit_history(F& f, First& first, Lists&... lists) {
        if (!first.uses_model(M)) return;
        using History = std::tuple_element_t<M, ContactModels::Histories<D>>;
        std::apply([&](const auto&... field) { (f(field, std::get<M>(first.history), std::get<M>(lists.history)...), ...); },
                   History::fields());
    }
    /// Hold the groups of `bits`: the new arrays are sized to the list with fresh values.
    void adopt(std::uint32_t bits) {
        const std::size_t n = size();
        used_ = bits;
        resize(n);
    }
};

}  // namespace rockdem
