// Confined compression, biaxial (2D) and triaxial (3D): on regular lattices, whose elastic solution is exact, the
// servo-controlled lateral walls hold sigma_3 in every step and d sigma_1 = E d eps_1 at constant sigma_3; the
// paper's rock is stronger under confinement; the test is quasi-static; 1 and 2 threads give the same bits.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "scenario/builtin.hpp"
#include "scenario/lab_test.hpp"
#include "scenario/run.hpp"
#include "scenario/scenario_file.hpp"
#include "support/world_builder.hpp"

namespace rockdem {
namespace {

// The paper's rock (section 6) on a 30 x 30 mm specimen of 145 discs.
std::string confined_scenario(const std::string& type) {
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
shape = "box"
size = [0.03, 0.03]
count = 145
radius_min = 0.001
radius_max = 0.0015
seed = 1
)",
                       type, paper_rock_toml());
}

nlohmann::json run(const std::vector<std::string>& overrides, const std::string& name) {
    Scenario sc = read_scenario(confined_scenario("biaxial"), name + ".toml", overrides);
    RunOptions opt;
    opt.out_dir = (std::filesystem::path(testing::TempDir()) / ("rockdem_confined_" + name)).string();
    opt.quiet = true;
    const nlohmann::json s = run_scenario(sc, opt);
    EXPECT_EQ(s["status"], "completed");
    return s;
}

std::string read_file(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

constexpr real kR = 1e-3;

/// A confined test on `world` (material 0), run to max_strain: its results.
template <int D>
nlohmann::json run_confined(World<D>& world, real sigma3, real max_strain) {
    LabTestSpec spec;
    spec.kind = LabTestKind::ConfinedCompression;
    spec.confining_pressure = sigma3;
    spec.max_strain = max_strain;
    LabTest<D> test(spec);
    test.setup(world);
    world.prepare();
    while (!test.finished()) {
        test.before_step(world);
        world.step();
        test.after_step(world);
    }
    return test.results(world);
}

/// A square (2D) or simple cubic (3D) lattice of n^D equal discs or spheres of radius R, touching, bonded by
/// unbreakable bonds with k_t = k_n = k, so that every bond force is k times the relative displacement: under a
/// uniform stress the affine displacement is the exact solution, particle by particle up to the faces (each
/// face particle has one bond inward along its normal, and no bond across the load carries a force), with
/// E = k (2D, per metre: force k 2R eps per column of width 2R) or k / (2R) (3D: over (2R)^2), and nu = 0.
/// The test's walls lie on the faces, so its area is the lattice's section. The platen contacts (k_w = k) sit
/// in series with the n - 1 bonds of each column: the closing is eps (n - 1) 2R + 2 f / k, f = sigma 2R (2D)
/// or sigma 4R^2 (3D), over the gauge length 2nR, which gives the apparent modulus E_app = E n / (n + 1).
template <int D>
void expect_lattice_response(real stiffness, int n) {
    test::SmallWorldParams p;
    p.normal_stiffness = p.shear_stiffness = stiffness;
    p.bond_tensile_strength = p.bond_shear_strength = 1e30;
    p.damping = 0.2;
    World<D> world = test::small_world<D>(p);
    for (int c = 0; c < (D == 2 ? n * n : n * n * n); ++c) {
        Vec<D> x{};
        for (int k = 0, rest = c; k < D; ++k, rest /= n) x[k] = 2 * kR * (rest % n);
        test::add_ball<D>(world, x, kR);
    }
    world.bond_touching_pairs(1e-6 * kR);
    const real sigma3 = 5e6;
    const nlohmann::json r = run_confined(world, sigma3, 1e-3);
    const real modulus = D == 2 ? stiffness : stiffness / (2 * kR);
    EXPECT_EQ(r["bonds_broken"].get<long>(), 0);
    // The walls' stress in every step of the loading: within 2% (measured: 2D 0.10%, 3D 0.26%).
    EXPECT_LT(r["lateral_stress_max_relative_error"].get<double>(), 0.02);
    EXPECT_NEAR(r["lateral_stress_at_peak"].get<double>(), sigma3, 0.02 * sigma3);
    // d sigma_1 = E_app d eps_1 at constant sigma_3: within 0.5% (measured: 2D 0.006%, 3D 0.06%).
    EXPECT_NEAR(r["youngs_modulus"].get<double>() / (modulus * n / (n + 1)), 1.0, 0.005) << r.dump(1);
    EXPECT_NEAR(r["poisson_ratio"].get<double>(), 0.0, 1e-3);
    EXPECT_NEAR(r["peak_stress"].get<double>() - r["peak_deviatoric_stress"].get<double>(), sigma3, 1e-9 * sigma3);
}

TEST(ConfinedTest, BiaxialSquareLatticeHoldsSigma3AndHasItsExactModulus) { expect_lattice_response<2>(2e10, 10); }

TEST(ConfinedTest, TriaxialCubicLatticeHoldsSigma3AndHasItsExactModulus) { expect_lattice_response<3>(2e7, 5); }

TEST(ConfinedTest, PaperRockIsStrongerUnderConfinement) {
    const nlohmann::json free = run({"scenario.confining_pressure=0"}, "peak_0")["results"];
    const nlohmann::json confined = run({"scenario.confining_pressure=20e6"}, "peak_20")["results"];
    ASSERT_GT(free["bonds_broken"].get<long>(), 0);
    ASSERT_GT(confined["bonds_broken"].get<long>(), 0);
    // Mohr-Coulomb's slope q = d sigma_1 / d sigma_3 = (1 + sin phi)/(1 - sin phi): above 1.5 (phi > 11.5 deg)
    // for a frictional, bonded rock (measured 4.5, phi = 40 deg).
    const double q = (confined["peak_stress"].get<double>() - free["peak_stress"].get<double>()) / 20e6;
    EXPECT_GT(q, 1.5);
    EXPECT_LT(q, 10.0);
    // The servo's mean hold up to the peak, bond-break waves included (measured 0.6%).
    EXPECT_LT(confined["lateral_stress_mean_relative_error"].get<double>(), 0.02);
}

// A11, as for the unconfined test (test_quasi_static.cpp): at sigma_3 = 10 MPa half the platen speed changes the
// peak and E by less than 3% (measured -0.2% and +0.05%), and the platens agree within 2% at half the peak.
TEST(ConfinedTest, HalvingThePlatenSpeedChangesThePeakByLessThanThreePercent) {
    const nlohmann::json fast = run({"scenario.confining_pressure=10e6"}, "speed_default")["results"];
    const nlohmann::json slow =
        run({"scenario.confining_pressure=10e6", "scenario.loading_speed=0.025"}, "speed_half")["results"];
    EXPECT_NEAR(slow["peak_stress"].get<double>() / fast["peak_stress"].get<double>(), 1.0, 0.03);
    EXPECT_NEAR(slow["youngs_modulus"].get<double>() / fast["youngs_modulus"].get<double>(), 1.0, 0.03);
    EXPECT_LT(fast["platen_force_mismatch_at_half_peak"].get<double>(), 0.02);
}

// On 636 discs (60 x 60 mm), whose ~1,400 bonds are above the size at which the pair loops go parallel
// (kMinParallelItems), through the consolidation and the first breaks (8,000 steps at 0.2 m/s).
TEST(ConfinedTest, OneAndTwoThreadsGiveTheSameBits) {
    const std::vector<std::string> set = {"specimen.size=[0.06,0.06]", "specimen.count=636", "scenario.confining_pressure=5e6",
                                          "scenario.max_strain=8e-3", "scenario.loading_speed=0.2"};
    std::vector<std::string> two_threads = set;
    two_threads.push_back("simulation.threads=2");
    const nlohmann::json one = run(set, "threads_1");
    const nlohmann::json two = run(two_threads, "threads_2");
    ASSERT_GT(one["bonds_broken"].get<long>(), 10);  // measured 20
    EXPECT_EQ(one["results"].dump(), two["results"].dump());
    const auto dir = std::filesystem::path(testing::TempDir());
    for (const char* file : {"history.csv", "particles.csv", "broken_bonds.csv"})
        EXPECT_EQ(read_file((dir / "rockdem_confined_threads_1" / file).string()), read_file((dir / "rockdem_confined_threads_2" / file).string()))
            << file;
}

}  // namespace
}  // namespace rockdem
