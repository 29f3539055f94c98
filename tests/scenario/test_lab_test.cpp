// Laboratory tests on small specimens (fast): compression gives a modulus below the affine (Voigt) bound of
// VALIDATION A7 and above 0.3 of it, a peak, and stops by its stop rule; tension and Brazilian give a
// positive strength; every summary carries the keys the issue asks for.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "io/scenario_file.hpp"
#include "scenario/builtin.hpp"
#include "scenario/run.hpp"

namespace rockdem {
namespace {

// The paper's micro-parameters (section 6) on a small specimen of the paper's discs (r 1-1.5 mm).
std::string lab_scenario(const std::string& type, const std::string& specimen) {
    return fmt::format(R"(
[simulation]
dimension = 2
time_step = "auto"
output_interval = 1000
threads = 1

[scenario]
type = "{}"

{}

[specimen]
material = "rock"
radius_min = 0.001
radius_max = 0.0015
seed = 1
{}
)",
                       type, paper_rock_toml(), specimen);
}

// 30 x 30 mm, 145 discs (solid fraction 0.81, 3.7 bonds per disc), and a 30 mm disc as dense. Small and fast
// (well under a second each), yet with few enough overlaps that no explosive release blurs the peak.
const char* kSquare = "shape = \"box\"\nsize = [0.03, 0.03]\ncount = 145\n";
const char* kDisc = "shape = \"circle\"\nsize = [0.03]\nsolid_fraction = 0.81\n";

nlohmann::json run(const std::string& text, const std::string& name) {
    Scenario sc = read_scenario(text, name + ".toml");
    RunOptions opt;
    opt.out_dir = (std::filesystem::path(testing::TempDir()) / ("rockdem_lab_" + name)).string();
    opt.quiet = true;
    return run_scenario(sc, opt);
}

void expect_keys(const nlohmann::json& r, std::initializer_list<const char*> keys) {
    for (const char* k : keys) EXPECT_TRUE(r.contains(k)) << "results lack '" << k << "'";
}

TEST(LabTest, CompressionModulusBelowVoigtBoundWithPeakAndStopRule) {
    const std::string text = lab_scenario("compression", kSquare);
    // The affine (Voigt) estimate from the specimen's own bonds: D2 = N_c <l^2> / A, and
    // E_V = D2 k_n (k_n + k_t) / (3 k_n + k_t) = D2 k / 2 for k_n = k_t = k (VALIDATION A7).
    Scenario probe = read_scenario(text, "probe.toml");
    const World<2>& w = *std::get<std::unique_ptr<World<2>>>(probe.world);
    real sum_l2 = 0;
    long bonds = 0;
    for (std::size_t k = 0; k < w.contacts.size(); ++k)
        if (w.contacts.bonded(k)) sum_l2 += w.contacts.bond_length[k] * w.contacts.bond_length[k], ++bonds;
    ASSERT_GT(bonds, 0);
    const real area = 0.03 * 0.03;
    const real k = 2e10;
    const real e_voigt = sum_l2 / area * k * (k + k) / (3 * k + k);

    const nlohmann::json s = run(text, "compression");
    ASSERT_EQ(s["status"], "completed");
    const nlohmann::json& r = s["results"];
    expect_keys(r, {"youngs_modulus", "poisson_ratio", "peak_stress", "strain_at_peak", "particles", "bonds_initial", "bonds_broken"});
    const real e = r["youngs_modulus"].get<real>();
    EXPECT_LT(e, e_voigt) << "E = " << e << " Pa, E_V = " << e_voigt << " Pa";
    EXPECT_GT(e, 0.3 * e_voigt) << "E = " << e << " Pa, E_V = " << e_voigt << " Pa";
    EXPECT_EQ(r["bonds_initial"].get<long>(), bonds);
    EXPECT_GT(r["bonds_broken"].get<long>(), 0);
    // A peak: the stress fell below the stop fraction (0.7) of a positive peak, before the strain limit.
    EXPECT_GT(r["peak_stress"].get<real>(), 0);
    EXPECT_GT(r["strain_at_peak"].get<real>(), 0);
    EXPECT_TRUE(r["reached_stop_rule"].get<bool>());
    EXPECT_LT(r["strain_at_peak"].get<real>(), 0.05);
    const real nu = r["poisson_ratio"].get<real>();
    EXPECT_GT(nu, -0.5);
    EXPECT_LT(nu, 1.0);
}

TEST(LabTest, DirectTensionGivesPositiveStrength) {
    const nlohmann::json s = run(lab_scenario("tension", kSquare), "tension");
    ASSERT_EQ(s["status"], "completed");
    const nlohmann::json& r = s["results"];
    expect_keys(r, {"youngs_modulus", "tensile_strength", "peak_stress", "strain_at_peak", "particles", "bonds_initial", "bonds_broken"});
    EXPECT_GT(r["tensile_strength"].get<real>(), 0);
    EXPECT_GT(r["youngs_modulus"].get<real>(), 0);
    EXPECT_GT(r["bonds_broken"].get<long>(), 0);
    EXPECT_TRUE(r["reached_stop_rule"].get<bool>());
}

TEST(LabTest, BrazilianGivesPositiveStrength) {
    const nlohmann::json s = run(lab_scenario("brazilian", kDisc), "brazilian");
    ASSERT_EQ(s["status"], "completed");
    const nlohmann::json& r = s["results"];
    expect_keys(r, {"tensile_strength", "peak_stress", "strain_at_peak", "particles", "bonds_initial", "bonds_broken"});
    EXPECT_GT(r["tensile_strength"].get<real>(), 0);
    EXPECT_GT(r["bonds_broken"].get<long>(), 0);
    EXPECT_TRUE(r["reached_stop_rule"].get<bool>());
}

}  // namespace
}  // namespace rockdem
