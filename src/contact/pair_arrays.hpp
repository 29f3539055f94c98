// What the pair loop reads and writes, as plain pointers taken once per step: through the vectors the compiler
// must assume that a store into one contact array may change another vector's data pointer, and loads them all
// again for every pair (9% of the 2D loop's instructions). The scalar loop (World::compute_pair_forces) and the
// 3D lanes (contact/bonded_pairs_in_lanes.hpp) take the same struct.
#pragma once

#include <cstdint>

#include "core/vec.hpp"
#include "model/contact_list.hpp"
#include "model/material.hpp"

namespace rockdem {

template <int D>
struct PairArrays {
    const Vec<D>* x;  ///< positions
    const Vec<D>* v;  ///< velocities
    const Spin<D>* w; ///< angular velocities
    const real* r;    ///< radii
    const Index* first;
    const Index* second;
    const std::int32_t* pair;  ///< material pair of each slot, an index into params
    const real* bond_length;
    const float* strength_factor;
    std::uint8_t* state;
    Tangential<D>* spring;
    real* normal_force;
    PairLoad<D>* load;
    std::uint8_t* break_mode;  ///< the crack log's fields of a bond that breaks this step (the scalar law only)
    real* break_normal_force;
    real* break_shear_force;
    const ContactParams* params;  ///< InteractionTable by pair index
    real dt;
    long count;  ///< slots in the list
};

}  // namespace rockdem
