// Heterogeneous bond strengths ([bonding] strength_distribution): the draw follows the stated distribution
// (mean 1, the Weibull and truncated-normal spreads), is a pure function of (seed, i, j), and a bond with
// factor f breaks at exactly f R_n in tension and f R_t in shear (strict >, Eq. 14).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "contact/brittle.hpp"
#include "core/error.hpp"
#include "scenario/scenario_file.hpp"
#include "specimen/bond_strength_spread.hpp"

namespace rockdem {
namespace {

std::vector<real> draws(const BondStrengthSpread& s, int n) {
    std::vector<real> f;
    for (int k = 0; k < n; ++k) f.push_back(bond_strength_factor(s, k, k + 1 + k % 7));
    return f;
}

void mean_and_sd(const std::vector<real>& f, real& mean, real& sd) {
    real sum = 0, sum2 = 0;
    for (real x : f) sum += x, sum2 += x * x;
    mean = sum / real(f.size());
    sd = std::sqrt((sum2 - sum * mean) / real(f.size() - 1));
}

TEST(BondStrengthSpread, WeibullHasMeanOneAndItsModulusSpread) {
    for (real m : {2.0, 5.0, 10.0}) {
        BondStrengthSpread s;
        s.kind = BondStrengthSpread::Kind::Weibull;
        s.weibull_modulus = m;
        s.seed = 7;
        std::vector<real> f = draws(s, 40000);
        real mean, sd;
        mean_and_sd(f, mean, sd);
        const real g1 = std::tgamma(1 + 1 / m), g2 = std::tgamma(1 + 2 / m);
        const real cv = std::sqrt(g2 / (g1 * g1) - 1);  // exact cv of a Weibull of modulus m
        EXPECT_NEAR(mean, 1.0, 3 * cv / std::sqrt(40000.0) + 1e-3) << "m = " << m;
        EXPECT_NEAR(sd / mean, cv, 0.03 * cv) << "m = " << m;
        // Kolmogorov-Smirnov distance to F(x) = 1 - exp(-(x / lambda)^m), lambda = 1 / Gamma(1 + 1/m).
        std::sort(f.begin(), f.end());
        real ks = 0;
        for (std::size_t k = 0; k < f.size(); ++k) {
            const real cdf = 1 - std::exp(-std::pow(f[k] * g1, m));
            ks = std::max({ks, std::abs(cdf - real(k) / real(f.size())), std::abs(cdf - real(k + 1) / real(f.size()))});
        }
        EXPECT_LT(ks, 1.63 / std::sqrt(real(f.size())));  // 1% critical value
    }
}

TEST(BondStrengthSpread, NormalIsTruncatedAtThreeSigmaAndPositive) {
    BondStrengthSpread s;
    s.kind = BondStrengthSpread::Kind::Normal;
    s.coefficient_of_variation = 0.2;
    std::vector<real> f = draws(s, 40000);
    real mean, sd;
    mean_and_sd(f, mean, sd);
    EXPECT_NEAR(mean, 1.0, 0.005);
    // A standard normal truncated at +-3 has standard deviation 0.98658.
    EXPECT_NEAR(sd, 0.2 * 0.98658, 0.01);
    EXPECT_GE(*std::min_element(f.begin(), f.end()), 1 - 3 * 0.2 - 1e-12);
    EXPECT_LE(*std::max_element(f.begin(), f.end()), 1 + 3 * 0.2 + 1e-12);
    s.coefficient_of_variation = 1.0;  // a spread this wide is cut at f > 0
    for (real x : draws(s, 5000)) EXPECT_GT(x, 0.0);
}

TEST(BondStrengthSpread, IsAPureFunctionOfSeedAndPair) {
    BondStrengthSpread s;
    s.kind = BondStrengthSpread::Kind::Weibull;
    s.weibull_modulus = 4;
    s.seed = 11;
    EXPECT_EQ(bond_strength_factor(s, 3, 9), bond_strength_factor(s, 9, 3));
    EXPECT_EQ(bond_strength_factor(s, 3, 9), bond_strength_factor(s, 3, 9));
    BondStrengthSpread other = s;
    other.seed = 12;
    EXPECT_NE(bond_strength_factor(s, 3, 9), bond_strength_factor(other, 3, 9));
    EXPECT_NE(bond_strength_factor(s, 3, 9), bond_strength_factor(s, 3, 10));
    s.kind = BondStrengthSpread::Kind::None;
    EXPECT_EQ(bond_strength_factor(s, 3, 9), 1.0);
}

// Eq. (14) with a factor: carried at exactly f R_n and f R_t, broken just above.
TEST(BondStrengthSpread, BondBreaksAtExactlyFactorTimesStrength) {
    ContactParams p;
    p.normal_stiffness = 2e10;
    p.shear_stiffness = 2e10;
    p.friction_coefficient = 0.5;
    p.bond_tensile_strength = 1e5;
    p.bond_shear_strength = 1e6;
    const real f = 0.625;  // exact in binary, so f R_n is exact too
    const real d0 = 2e-3;
    auto tensile = [&](real distance) {
        ContactGeometry<2> g;
        g.normal = Vec2{{1, 0}};
        g.distance = distance;
        g.contact_distance = d0;
        real u = 0;
        std::uint8_t state = kBonded;
        return elastic_brittle_contact(p, g, d0, u, state, f).broke;
    };
    // The largest centre distance whose F_n = k_n (d - d0) is still <= f R_n, found in floating point.
    const real limit = f * p.bond_tensile_strength;
    real at = d0 + limit / p.normal_stiffness;
    while (p.normal_stiffness * (at - d0) > limit) at = std::nextafter(at, 0.0);
    while (p.normal_stiffness * (std::nextafter(at, 1.0) - d0) <= limit) at = std::nextafter(at, 1.0);
    EXPECT_NEAR(p.normal_stiffness * (at - d0), limit, 1e-9 * limit);
    EXPECT_EQ(tensile(at), BreakMode::None);
    EXPECT_EQ(tensile(std::nextafter(at, 1.0)), BreakMode::Tensile);
    // Without the factor the same stretch is far from breaking the bond.
    EXPECT_LT(p.normal_stiffness * (std::nextafter(at, 1.0) - d0), 0.7 * p.bond_tensile_strength);
    auto shear = [&](real slip) {
        ContactGeometry<2> g;
        g.normal = Vec2{{1, 0}};
        g.distance = d0;
        g.contact_distance = d0;
        g.tangential_increment = slip;  // along t = (0, 1)
        real u = 0;
        std::uint8_t state = kBonded;
        return elastic_brittle_contact(p, g, d0, u, state, f).broke;
    };
    const real slip = f * p.bond_shear_strength / p.shear_stiffness;
    ASSERT_EQ(p.shear_stiffness * slip, f * p.bond_shear_strength);
    EXPECT_EQ(shear(slip), BreakMode::None);
    EXPECT_EQ(shear(std::nextafter(slip, 1.0)), BreakMode::Shear);
}

const char* kSpecimen = R"(
[simulation]
dimension = 2
duration = 1e-6
[[materials]]
name = "rock"
density = 2650.0
[[interactions]]
materials = ["rock", "rock"]
normal_stiffness = 2e10
bond_tensile_strength = 1e5
bond_shear_strength = 1e6
[specimen]
material = "rock"
size = [0.02, 0.02]
radius_min = 0.001
radius_max = 0.0015
count = 60
seed = 3
)";

TEST(BondStrengthSpread, ScenarioBondingTableAppliesIt) {
    Scenario uniform = read_scenario(kSpecimen, "uniform.toml");
    EXPECT_TRUE(uniform.bond_strengths.is_null());
    const auto& wu = *std::get<std::unique_ptr<World<2>>>(uniform.world);
    for (std::size_t k = 0; k < wu.contacts.size(); ++k) EXPECT_EQ(wu.contacts.bond_strength_factor[k], 1.0f);

    const std::string text = std::string(kSpecimen) + "[bonding]\nstrength_distribution = \"weibull\"\nweibull_modulus = 3\n";
    Scenario a = read_scenario(text, "weibull.toml");
    Scenario b = read_scenario(text, "weibull.toml");
    const auto& wa = *std::get<std::unique_ptr<World<2>>>(a.world);
    const auto& wb = *std::get<std::unique_ptr<World<2>>>(b.world);
    ASSERT_GT(wa.intact_bond_count(), 50);
    EXPECT_EQ(a.bond_strengths["bonds"].get<long>(), wa.intact_bond_count());
    EXPECT_EQ(a.bond_strengths["seed"].get<long>(), 3);  // the specimen's seed by default
    EXPECT_EQ(wa.contacts.bond_strength_factor, wb.contacts.bond_strength_factor);
    long differ = 0;
    for (std::size_t k = 0; k < wa.contacts.size(); ++k)
        if (wa.contacts.bonded(k)) differ += wa.contacts.bond_strength_factor[k] != 1.0f;
        else EXPECT_EQ(wa.contacts.bond_strength_factor[k], 1.0f);
    EXPECT_EQ(differ, wa.intact_bond_count());
    EXPECT_NEAR(a.bond_strengths["factor_mean"].get<real>(), 1.0, 0.15);

    Scenario c = read_scenario(text, "weibull.toml", {"bonding.strength_seed=4"});
    EXPECT_NE(std::get<std::unique_ptr<World<2>>>(c.world)->contacts.bond_strength_factor, wa.contacts.bond_strength_factor);
}

TEST(BondStrengthSpread, BadKeysAreInputErrors) {
    auto message = [](const std::string& extra) {
        try {
            read_scenario(std::string(kSpecimen) + "[bonding]\n" + extra, "bad.toml");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("strength_distribution = \"weibull\"\nweibull_modulus = 0.5\n").find("bonding.weibull_modulus: 0.5 is outside [1, 100]"),
              std::string::npos);
    EXPECT_NE(message("strength_distribution = \"weibull\"\n").find("bonding.weibull_modulus"), std::string::npos);
    EXPECT_NE(message("strength_distribution = \"normal\"\nstrength_cv = 1.5\n").find("bonding.strength_cv: 1.5 is outside (0, 1]"),
              std::string::npos);
    EXPECT_NE(message("strength_cv = 0.2\n").find("bonding.strength_cv: is only used with"), std::string::npos);
    EXPECT_NE(message("strength_distribution = \"lognormal\"\n").find("bonding.strength_distribution"), std::string::npos);
}

}  // namespace
}  // namespace rockdem
