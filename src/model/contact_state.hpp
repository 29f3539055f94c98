// The state bits of a contact slot (ContactList::state), shared by every contact model.
#pragma once

#include <cstdint>

namespace rockdem {

/// Bits of ContactList::state.
enum ContactStateBits : std::uint8_t {
    kBonded = 1,    ///< the pair's bond is intact (the brittle bond of Eqs. (13)-(14), or the model's own)
    kFresh = 2,     ///< the pair's reference state is the current one: skip the next tangential increment
    kTouching = 4,  ///< the pair carried a force in the last step (bonded, or in compressive contact)
    /// The pair's interaction uses a contact model other than the paper's brittle law (contact/contact_models.hpp):
    /// set when the slot is made and kept for its life. The brittle pair loop and its SIMD lanes hand such a slot
    /// to the model's own law (World::compute_pair_forces), so that the brittle path tests one bit per slot.
    kOtherModel = 8,
};
/// Every state bit a slot may have.
inline constexpr std::uint8_t kAllStateBits = kBonded | kFresh | kTouching | kOtherModel;

}  // namespace rockdem
