// Automatic calibration (scenario/calibration.hpp) on a small specimen (30 x 30 mm, 145 discs of the paper's
// sizes): targets that the code itself produced from known micro-parameters are recovered within 5%, in a
// few iterations, from a start far from them; and a strength ratio that bonded discs cannot give ends in a
// clear "cannot reach", not a hang.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "scenario/scenario_file.hpp"
#include "scenario/calibration.hpp"

namespace rockdem {
namespace {

// Starting micro-parameters far from the known ones: k_n and R_n off by 2x, R_t/R_n = 4 instead of 1.55.
const char* kStart = R"(
[simulation]
dimension = 2
time_step = "auto"
output_interval = 1000

[[materials]]
name = "rock"
density = 2650.0
translational_damping = 0.2
rotational_damping = 0.2

[[interactions]]
materials = ["rock", "rock"]
normal_stiffness = 1e10
shear_stiffness = 1e10
friction_coefficient = 0.839
bond_tensile_strength = 2e5
bond_shear_strength = 8e5

[specimen]
material = "rock"
shape = "box"
size = [0.03, 0.03]
radius_min = 0.001
radius_max = 0.0015
count = 145
seed = 1
)";

CalibrationOptions small_options(const std::string& name) {
    CalibrationOptions o;
    o.scenario_text = kStart;
    o.seeds = 1;
    o.threads = 1;
    o.keep_trial_files = false;
    o.out_dir = (std::filesystem::path(testing::TempDir()) / ("rockdem_calibration_" + name)).string();
    return o;
}

// The known parameters. R_t/R_n = 1.55 lies where sigma_c/sigma_t still responds smoothly to R_t/R_n on this
// specimen: above about 1.65 no bond fails in shear before the peak and the ratio saturates (any R_t/R_n
// there gives the same targets), and below about 1.4 single shear breaks make the response jagged at the
// few-% level, so that R_t/R_n could not be pinned to 5% from the targets.
MicroParameters known() {
    MicroParameters p;
    p.normal_stiffness = 2e10;
    p.stiffness_ratio = 1.0;
    p.tensile_strength = 1e5;
    p.strength_ratio = 1.55;
    p.friction = 0.839;
    return p;
}

TEST(Calibration, RecoversKnownParametersFromTheirOwnMacroProperties) {
    CalibrationOptions o = small_options("recover");
    const MicroParameters truth = known();
    const MacroProperties m = simulate_macro_properties(o, truth, 1);
    ASSERT_GT(m.youngs_modulus, 0);
    ASSERT_GT(m.tensile_strength, 0);
    CalibrationTargets t;
    t.youngs_modulus = m.youngs_modulus;
    t.compressive_strength = m.compressive_strength;
    t.tensile_strength = m.tensile_strength;
    o.tolerance = 0.005;  // tight on the macro side, so that the parameters come out within 5%
    o.max_iterations = 10;
    const CalibrationResult r = calibrate(t, o);
    ASSERT_EQ(r.status, CalibrationStatus::Converged) << r.message;
    EXPECT_LE(r.iterations, 9);  // 8 on this specimen at 0.5%
    const MicroParameters& p = r.parameters;
    EXPECT_NEAR(p.normal_stiffness / truth.normal_stiffness, 1.0, 0.05);
    EXPECT_NEAR(p.tensile_strength / truth.tensile_strength, 1.0, 0.05);
    EXPECT_NEAR(p.strength_ratio / truth.strength_ratio, 1.0, 0.05);
    EXPECT_DOUBLE_EQ(p.stiffness_ratio, 1.0);  // nu not targeted: k_t/k_n kept
    EXPECT_DOUBLE_EQ(p.friction, 0.839);
    EXPECT_EQ(r.simulated_tests, 2 * int(r.trials.size()));
    // The material file and the record of every trial.
    const std::filesystem::path dir(o.out_dir);
    ASSERT_TRUE(std::filesystem::exists(dir / "calibrated_rock.toml"));
    ASSERT_TRUE(std::filesystem::exists(dir / "calibration.json"));
    std::ifstream in(dir / "calibration.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["status"], "converged");
    EXPECT_EQ(j["trials"].size(), r.trials.size());
    EXPECT_TRUE(j["trials"][0].contains("parameters"));
    EXPECT_TRUE(j["trials"][0].contains("seconds"));

    // The calibrated rock can be included by another scenario and gives back the parameters.
    std::ofstream(dir / "uses_rock.toml") << R"(include = ["calibrated_rock.toml"]
[simulation]
dimension = 2
duration = 1e-6
[[particles]]
position = [0.0, 0.0]
radius = 0.001
material = "rock"
)";
    Scenario sc = load_scenario_file((dir / "uses_rock.toml").string());
    const World<2>& w = *std::get<std::unique_ptr<World<2>>>(sc.world);
    const ContactParams c = w.interactions.get(0, 0);
    EXPECT_NEAR(c.normal_stiffness / p.normal_stiffness, 1.0, 1e-5);
    EXPECT_NEAR(c.bond_shear_strength / p.shear_strength(), 1.0, 1e-5);
}

TEST(Calibration, UnreachableStrengthRatioSaysCannotReach) {
    CalibrationOptions o = small_options("unreachable");
    const MacroProperties m = simulate_macro_properties(o, known(), 1);
    CalibrationTargets t;
    t.youngs_modulus = m.youngs_modulus;
    t.tensile_strength = m.tensile_strength;
    t.compressive_strength = 20 * m.tensile_strength;  // sigma_c/sigma_t = 20: far beyond bonded discs
    o.max_iterations = 10;
    const CalibrationResult r = calibrate(t, o);
    EXPECT_EQ(r.status, CalibrationStatus::CannotReach);
    EXPECT_NE(r.message.find("cannot reach sigma_c/sigma_t"), std::string::npos) << r.message;
    EXPECT_LE(r.iterations, 6);
    // The compromise matches E and the strength level sqrt(sigma_c sigma_t) on the calibration specimen.
    EXPECT_NEAR(r.on_calibration_specimen.youngs_modulus / t.youngs_modulus, 1.0, 0.1);
}

// --seeds auto: the verification runs seeds until the standard error of every target's mean is below the
// tolerance (at least kAutoSeedsMin), and reports mean, spread and standard error = spread / sqrt(seeds).
TEST(Calibration, AutoSeedsRunUntilTheStandardErrorIsBelowTheTolerance) {
    CalibrationOptions o = small_options("auto_seeds");
    const MacroProperties m = simulate_macro_properties(o, known(), 1);
    CalibrationTargets t;
    t.youngs_modulus = m.youngs_modulus;
    t.compressive_strength = m.compressive_strength;
    t.tensile_strength = m.tensile_strength;
    o.seeds = 0;  // auto
    o.max_iterations = 1;
    // Specimens of 145 discs scatter by 20-35% (sd) from seed to seed; at 40% a few seeds do.
    const real tol = 0.4;
    o.tolerance = tol;
    const CalibrationResult r = calibrate(t, o);
    const int n = int(r.seeds.size());
    ASSERT_GE(n, kAutoSeedsMin);
    ASSERT_LT(n, kAutoSeedsMax);  // this specimen's scatter needs fewer
    ASSERT_EQ(r.scatter.size(), 3u);
    for (const auto& x : r.scatter) {
        EXPECT_TRUE(x.within_tolerance) << x.target;
        EXPECT_LE(x.seeds_needed, n) << x.target;
    }
    EXPECT_LT(r.standard_error.tensile_strength, tol * t.tensile_strength);
    EXPECT_NEAR(r.standard_error.tensile_strength, r.spread.tensile_strength / std::sqrt(real(n)), 1e-9 * t.tensile_strength);
    EXPECT_GT(r.spread.tensile_strength, 0);
    EXPECT_EQ(r.simulated_tests, 2 * int(r.trials.size()));  // one iteration and n - 1 verification seeds, 2 tests each
    std::ifstream in(std::filesystem::path(o.out_dir) / "calibration.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["seeds"].size(), std::size_t(n));
    EXPECT_TRUE(j["seed_scatter"]["tensile_strength"]["standard_error_below_tolerance"].get<bool>());
    EXPECT_NEAR(j["standard_error"]["youngs_modulus"].get<double>(), r.standard_error.youngs_modulus, 1e-6 * t.youngs_modulus);
    std::ifstream rock(std::filesystem::path(o.out_dir) / "calibrated_rock.toml");
    const std::string text((std::istreambuf_iterator<char>(rock)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find(fmt::format("# Over {} specimen seeds (mean +- standard error", n)), std::string::npos) << text;
    EXPECT_NE(text.find("# Standard error below the 40% tolerance: E yes, sigma_c yes, sigma_t yes."), std::string::npos) << text;

    // A fixed count too small for the scatter says so, with the seeds it would take.
    o.seeds = 2;
    o.tolerance = 0.05;
    o.out_dir += "_two";
    const CalibrationResult two = calibrate(t, o);
    ASSERT_EQ(two.seeds.size(), 2u);
    ASSERT_EQ(two.scatter.size(), 3u);
    EXPECT_EQ(two.scatter[2].target, "tensile_strength");
    EXPECT_EQ(two.scatter[2].seeds_needed,
              std::max(2, int(std::ceil(std::pow(two.spread.tensile_strength / (o.tolerance * t.tensile_strength), 2)))));
    EXPECT_EQ(two.scatter[2].within_tolerance, two.standard_error.tensile_strength < o.tolerance * t.tensile_strength);
}

TEST(Calibration, ContradictoryInputIsAnError) {
    CalibrationOptions o = small_options("bad");
    CalibrationTargets t;
    t.youngs_modulus = 14e9;
    t.compressive_strength = 60e6;
    t.tensile_strength = 0;  // missing
    EXPECT_THROW(calibrate(t, o), InputError);
    t.tensile_strength = 10e6;
    o.dimension = 3;  // the starting scenario is 2D
    EXPECT_THROW(calibrate(t, o), InputError);
    o.dimension = 0;
    t.poisson_ratio = 1.5;
    EXPECT_THROW(calibrate(t, o), InputError);
}

/// kStart with the rock-rock pair a parallel bond (linear springs k_n = 1e10 Pa and k_t = 0.5 k_n, kb_n = 5e12 Pa/m,
/// kb_s = 0.4 kb_n, sigma_c = 50 MPa, c = 100 MPa), `extra` added to the pair.
std::string parallel_bond_start(const std::string& extra = "") {
    std::string s = kStart;
    const std::string brittle = "normal_stiffness = 1e10\nshear_stiffness = 1e10\nfriction_coefficient = 0.839\n"
                                "bond_tensile_strength = 2e5\nbond_shear_strength = 8e5\n";
    const std::size_t at = s.find(brittle);
    if (at == std::string::npos) return "";
    return s.replace(at, brittle.size(),
                     "model = \"parallel_bond\"\nnormal_stiffness = 1e10\nshear_stiffness = 5e9\nfriction_coefficient = 0.5\n"
                     "radius_multiplier = 0.8\nmoment_contribution = 0.5\nbond_friction_angle = 20\n"
                     "bond_normal_stiffness = 5e12\nbond_shear_stiffness = 2e12\nbond_tensile_strength = 5e7\nbond_cohesion = 1e8\n" +
                         extra);
}

TEST(Calibration, ParallelBondStartingParametersMoveAtTheirProportions) {
    // The iteration's k_n moves the four stiffnesses at their starting proportions (kb_n / k_n and
    // (kb_s / kb_n) / (k_t / k_n) kept), R_n is the bond's sigma_c and R_t/R_n its c / sigma_c.
    CalibrationOptions o = small_options("pbond_start");
    o.scenario_text = parallel_bond_start();
    ASSERT_FALSE(o.scenario_text.empty());
    const MicroParameters p = starting_parameters(o);
    EXPECT_TRUE(p.parallel_bond);
    EXPECT_DOUBLE_EQ(p.normal_stiffness, 1e10);
    EXPECT_DOUBLE_EQ(p.stiffness_ratio, 0.5);
    EXPECT_DOUBLE_EQ(p.bond_normal_stiffness(), 5e12);
    EXPECT_NEAR(p.bond_shear_stiffness(), 2e12, 1e-3);
    EXPECT_DOUBLE_EQ(p.tensile_strength, 5e7);
    EXPECT_DOUBLE_EQ(p.strength_ratio, 2.0);
    MicroParameters q = p;
    q.normal_stiffness = 3e10, q.stiffness_ratio = 0.25;  // x3, and k_t/k_n halved
    EXPECT_NEAR(q.bond_normal_stiffness(), 1.5e13, 1e-2);
    EXPECT_NEAR(q.bond_shear_stiffness(), 0.3e13, 1e-2);  // kb_s/kb_n halved with k_t/k_n: 0.2
    EXPECT_NE(micro_parameters_line(q, 2).find("kb_n = 1.5e+13 Pa/m"), std::string::npos) << micro_parameters_line(q, 2);
    EXPECT_NE(micro_parameters_line(q, 2).find("c/sigma_c = 2"), std::string::npos) << micro_parameters_line(q, 2);
}

TEST(Calibration, ParallelBondWithoutItsStrengthsIsAnError) {
    CalibrationOptions o = small_options("pbond_bad");
    std::string text = parallel_bond_start();
    text.replace(text.find("bond_cohesion = 1e8"), 19, "bond_cohesion = 0.0");
    o.scenario_text = text;
    try {
        starting_parameters(o);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("bond_cohesion c > 0"), std::string::npos) << e.what();
    }
    text = parallel_bond_start();
    text.replace(text.find("\"parallel_bond\""), 15, "\"flat_joint\"");
    o.scenario_text = text;
    try {
        starting_parameters(o);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("interactions.model"), std::string::npos) << e.what();
    }
}

TEST(Calibration, DeeplyNestedStartingScenarioIsRefusedBeforeParsing) {
    // A table header 60,000 levels deep overflowed the stack in the TOML parser.
    CalibrationOptions o = small_options("deep");
    std::string header = "a";
    for (int k = 1; k < 60000; ++k) header += ".a";
    o.scenario_text = "[" + header + "]\n";
    CalibrationTargets t;
    t.youngs_modulus = 14e9;
    t.compressive_strength = 60e6;
    t.tensile_strength = 10e6;
    try {
        calibrate(t, o);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 1);
        EXPECT_NE(std::string(e.what()).find("nest more than 100 levels deep"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace rockdem
