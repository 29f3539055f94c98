// Heterogeneous rock: bond strengths drawn per bond from a statistical spread. Real rock is not uniform,
// and the users of PFC and YADE ask for it; the paper's rock is uniform, so this is off by default.
// Each bond's R_n and R_t are those of its material pair times one factor f drawn for that bond, with
// mean 1, so the spread changes the variability of the rock and not its nominal strength:
//   weibull: f = lambda (-ln(1 - u))^(1/m), lambda = 1 / Gamma(1 + 1/m)   (Weibull modulus m; mean 1)
//   normal:  f = 1 + cv z, z standard normal truncated to |z| <= 3 and f > 0   (coefficient of variation cv)
// The uniform number u of a bond is a hash of (seed, i, j): the same seed gives the same strengths
// whatever the order bonds were made in and whatever the thread count.
#pragma once

#include <cstdint>
#include <string>

#include "model/contact_list.hpp"

namespace rockdem {

struct BondStrengthSpread {
    enum class Kind { None, Weibull, Normal };
    Kind kind = Kind::None;
    real weibull_modulus = 0;            ///< m, in [1, 100] (larger: narrower spread)
    real coefficient_of_variation = 0;   ///< cv = standard deviation / mean, in (0, 1]
    std::uint64_t seed = 1;
};

/// What the draw gave, over the bonded pairs.
struct BondStrengthStats {
    long bonds = 0;
    real mean = 1, standard_deviation = 0, min = 1, max = 1;
};

/// The factor of bond (i, j): a pure function of the spread, the seed and the pair.
real bond_strength_factor(const BondStrengthSpread& spread, Index i, Index j);

/// Set bond_strength_factor of every bonded pair of `contacts` (unbonded slots keep 1). The scenario reader
/// applies it before any renumbering, so that (i, j) are the particles' input numbers.
template <int D>
BondStrengthStats apply_bond_strength_spread(ContactList<D>& contacts, const BondStrengthSpread& spread);

/// "none", "weibull" or "normal".
const char* bond_strength_spread_name(BondStrengthSpread::Kind kind);

}  // namespace rockdem
