// Contact models in the engine (contact/contact_models.hpp): a parallel-bond specimen gives the same bits on 1 and
// 2 threads (2D cut, 3D compression), the 3D SIMD lanes hand every group holding a parallel-bond slot back to the
// scalar loop (never computing one) and give the scalar bits, and the model's law really ran (its history moved).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "core/threads.hpp"
#include "engine/simd_lanes.hpp"
#include "scenario/scenario_file.hpp"
#include "support/same_state.hpp"
#include "support/small_scenarios.hpp"

namespace rockdem {
namespace {

/// `text` with its rock-rock interaction replaced by `interaction` (from "[[interactions]]" to the end).
std::string with_interaction(std::string text, const std::string& interaction) {
    return text.substr(0, text.find("[[interactions]]")) + interaction;
}

const std::string kParallelBond2D = R"([[interactions]]
materials = ["rock", "rock"]
model = "parallel_bond"
normal_stiffness = 2e10
shear_stiffness = 2e10
friction_coefficient = 0.5
bond_normal_stiffness = 1.7e13
bond_shear_stiffness = 1.7e13
bond_tensile_strength = 8e7
bond_cohesion = 2e8
bond_friction_angle = 30
)";

const std::string kCompression3D = R"([simulation]
dimension = 3
steps = 400
output_interval = 25
renumber_interval = 100

[scenario]
type = "compression"
loading_speed = 2.0
ramp_time = 1e-5
platen_friction = 0.3

[specimen]
material = "rock"
size = [0.01, 0.01, 0.012]
radius_min = 0.0009
radius_max = 0.0012
count = 120
seed = 5

[[materials]]
name = "rock"
density = 2650.0
translational_damping = 0.05

[[interactions]]
materials = ["rock", "rock"]
model = "parallel_bond"
normal_stiffness = 2e7
shear_stiffness = 1e7
friction_coefficient = 0.5
bond_normal_stiffness = 6e12
bond_shear_stiffness = 3e12
bond_tensile_strength = 2e7
bond_cohesion = 4e7
bond_friction_angle = 20
moment_contribution = 1.0
)";

template <int D>
World<D>& world_of(Scenario& sc) {
    return *std::get<std::unique_ptr<World<D>>>(sc.world);
}

template <int D>
Scenario run(const std::string& text, long steps, int threads) {
    set_thread_count(threads);
    Scenario sc = read_scenario(text, "parallel_bond.toml");
    World<D>& w = world_of<D>(sc);
    Experiment<D>& e = *std::get<std::unique_ptr<Experiment<D>>>(sc.experiment);
    for (long k = 0; k < steps; ++k) {
        e.before_step(w);
        w.step();
        e.after_step(w);
    }
    return sc;
}

/// Whether the parallel bond's law moved its history: some bond bending moment is not zero.
template <int D>
bool bond_moments_moved(const World<D>& w) {
    const auto& h = std::get<model_number<ParallelBond>()>(w.contacts.history);
    for (const auto& m : h.bond_bending_moment)
        if constexpr (D == 2) {
            if (m != 0) return true;
        } else {
            if (norm2(m) != 0) return true;
        }
    return false;
}

TEST(ContactModels, ParallelBondCut2DIsTheSameOnOneAndTwoThreads) {
    const int before = thread_count();
    const std::string text = with_interaction(test::kSmallCut2D, kParallelBond2D);
    Scenario one = run<2>(text, 500, 1);
    Scenario two = run<2>(text, 500, 2);
    set_thread_count(before);
    const World<2>& a = world_of<2>(one);
    ASSERT_TRUE(a.contacts.uses_model(model_number<ParallelBond>()));
    EXPECT_TRUE(bond_moments_moved(a));
    EXPECT_GT(a.broken_bond_count(), 0) << "the tool must break parallel bonds for the test to mean anything";
    test::expect_identical(a, world_of<2>(two));
}

TEST(ContactModels, ParallelBondCompression3DIsTheSameOnOneAndTwoThreadsAndNeverInTheLanes) {
    const SimdLanes lanes_before = simd_lanes();
    const int before = thread_count();
    set_simd_lanes(SimdLanes::Scalar);
    Scenario reference = run<3>(kCompression3D, 400, 1);
    const World<3>& a = world_of<3>(reference);
    EXPECT_EQ(a.pair_lane_groups(), 0);
    EXPECT_TRUE(bond_moments_moved(a));
    EXPECT_GT(a.broken_bond_count(), 0) << "the platens must break parallel bonds";
    EXPECT_TRUE(a.contacts.uses_couple());
    Scenario two = run<3>(kCompression3D, 400, 2);
    test::expect_identical(a, world_of<3>(two));
    for (const SimdLanes lanes : {SimdLanes::Avx2, SimdLanes::Avx512}) {
        try {
            set_simd_lanes(lanes);
        } catch (const std::invalid_argument&) {
            continue;  // this processor has no such lanes
        }
        SCOPED_TRACE(simd_lanes_name(lanes));
        Scenario in_lanes = run<3>(kCompression3D, 400, 2);
        const World<3>& b = world_of<3>(in_lanes);
        // Every slot is a parallel bond's, so every group of the lanes was handed back, none computed in them.
        EXPECT_GT(b.pair_lane_groups(), 0);
        EXPECT_EQ(b.pair_lane_groups_handed_back(), b.pair_lane_groups());
        test::expect_identical(a, b);
    }
    set_simd_lanes(lanes_before);
    set_thread_count(before);
}

}  // namespace
}  // namespace rockdem
