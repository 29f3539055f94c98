// The persistent contact list: one flat structure of arrays, one slot per candidate pair, sorted by key
// (i, j). A slot keeps its pair's history between steps (bond, tangential spring) and receives that pair's
// force every step, so that the forces can be summed per particle in a fixed order (deterministic for any
// thread count). Particle-particle pairs and particle-wall pairs live in two lists of the same type; for a
// wall pair, j is the index of the wall primitive.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec.hpp"

namespace rockdem {

/// Bits of ContactList::state.
enum ContactStateBits : std::uint8_t {
    kBonded = 1,    ///< the cohesive bond of Eq. (13)-(14) is intact
    kFresh = 2,     ///< the pair's reference state is the current one: skip the next tangential increment
    kTouching = 4,  ///< the pair carried a force in the last step (bonded, or in compressive contact)
};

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

    std::size_t size() const { return i.size(); }
    bool bonded(std::size_t k) const { return state[k] & kBonded; }
    bool touching(std::size_t k) const { return state[k] & kTouching; }

    void clear() { resize(0); }
    void resize(std::size_t n) {
        i.resize(n), j.resize(n), pair.resize(n), state.resize(n), bond_length.resize(n), bond_strength_factor.resize(n, 1.0f);
        shear_displacement.resize(n), normal_force.resize(n), load.resize(n);
    }
    void reserve(std::size_t n) {
        i.reserve(n), j.reserve(n), pair.reserve(n), state.reserve(n), bond_length.reserve(n), bond_strength_factor.reserve(n);
        shear_displacement.reserve(n), normal_force.reserve(n), load.reserve(n);
    }
    /// Slot k carries nothing this step (apart and unbonded, or yielded): no force, no torque, and
    /// its tangential spring and touching/fresh bits are cleared (the bond bit is kept as it is).
    void separate(std::size_t k) {
        state[k] = std::uint8_t(state[k] & ~(kTouching | kFresh));
        shear_displacement[k] = Tangential<D>{};
        normal_force[k] = 0;
        load[k] = Load{};
    }
    /// Append a fresh slot with no history.
    void push_back(Index a, Index b, std::int32_t pair_index) {
        i.push_back(a), j.push_back(b), pair.push_back(pair_index), state.push_back(0), bond_length.push_back(0);
        bond_strength_factor.push_back(1.0f);
        shear_displacement.push_back({}), normal_force.push_back(0), load.push_back({});
    }
    /// Append slot k of another list, with all its history.
    void push_back_copy(const ContactList& o, std::size_t k) {
        i.push_back(o.i[k]), j.push_back(o.j[k]), pair.push_back(o.pair[k]), state.push_back(o.state[k]);
        bond_length.push_back(o.bond_length[k]), bond_strength_factor.push_back(o.bond_strength_factor[k]);
        shear_displacement.push_back(o.shear_displacement[k]);
        normal_force.push_back(o.normal_force[k]), load.push_back(o.load[k]);
    }
};

}  // namespace rockdem
