#include "specimen/bond_strength_spread.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/random.hpp"

namespace rockdem {

namespace {

/// A stream of its own for each bond: seeded by a hash of (seed, i, j).
Random bond_stream(std::uint64_t seed, Index i, Index j) {
    Random mix(seed ^ 0xA0761D6478BD642Full);
    const std::uint64_t key = (std::uint64_t(std::uint32_t(i)) << 32) | std::uint64_t(std::uint32_t(j));
    return Random(mix.next() ^ (key * 0x9E3779B97F4A7C15ull + 0xE7037ED1A0B428DBull));
}

/// Uniform in (0, 1): never exactly 0, so that logarithms stay finite.
real open_uniform(Random& r) { return (real(r.next() >> 11) + 0.5) * 0x1.0p-53; }

}  // namespace

real bond_strength_factor(const BondStrengthSpread& spread, Index i, Index j) {
    if (i > j) std::swap(i, j);
    Random r = bond_stream(spread.seed, i, j);
    switch (spread.kind) {
        case BondStrengthSpread::Kind::None:
            return 1.0;
        case BondStrengthSpread::Kind::Weibull: {
            const real m = spread.weibull_modulus;
            const real scale = 1.0 / std::tgamma(1.0 + 1.0 / m);  // mean of the distribution = 1
            return scale * std::pow(-std::log(1.0 - open_uniform(r)), 1.0 / m);
        }
        case BondStrengthSpread::Kind::Normal: {
            // Box-Muller; draws outside |z| <= 3 or giving f <= 0 are redrawn (truncated normal).
            for (;;) {
                const real u1 = open_uniform(r), u2 = open_uniform(r);
                const real z = std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
                const real f = 1.0 + spread.coefficient_of_variation * z;
                if (std::abs(z) <= 3.0 && f > 0) return f;
            }
        }
    }
    return 1.0;
}

template <int D>
BondStrengthStats apply_bond_strength_spread(ContactList<D>& contacts, const BondStrengthSpread& spread) {
    BondStrengthStats s;
    real sum = 0, sum2 = 0;
    s.min = std::numeric_limits<real>::max(), s.max = 0;
    for (std::size_t k = 0; k < contacts.size(); ++k) {
        if (!contacts.bonded(k)) continue;
        const float f = float(bond_strength_factor(spread, contacts.i[k], contacts.j[k]));
        contacts.bond_strength_factor[k] = f;
        ++s.bonds, sum += f, sum2 += real(f) * f;
        s.min = std::min<real>(s.min, f), s.max = std::max<real>(s.max, f);
    }
    if (s.bonds == 0) return BondStrengthStats{};
    s.mean = sum / real(s.bonds);
    s.standard_deviation = s.bonds > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * s.mean) / real(s.bonds - 1))) : 0.0;
    return s;
}

const char* bond_strength_spread_name(BondStrengthSpread::Kind kind) {
    switch (kind) {
        case BondStrengthSpread::Kind::None: return "none";
        case BondStrengthSpread::Kind::Weibull: return "weibull";
        case BondStrengthSpread::Kind::Normal: return "normal";
    }
    return "none";
}

template BondStrengthStats apply_bond_strength_spread<2>(ContactList<2>&, const BondStrengthSpread&);
template BondStrengthStats apply_bond_strength_spread<3>(ContactList<3>&, const BondStrengthSpread&);

}  // namespace rockdem
