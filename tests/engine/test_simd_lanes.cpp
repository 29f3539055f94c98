// The 3D pair loop in SIMD lanes (contact/bonded_pairs_in_lanes.hpp) gives the scalar pair loop's bits: a bonded
// block of spheres cut by a fast wedge (bonds stretched, sheared and broken, frictional contacts, neighbour
// rebuilds, renumbering) is run once with the scalar law alone on one thread and once with each instruction set
// this processor has on two, and every state array is compared byte for byte.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>

#include "core/threads.hpp"
#include "engine/simd_lanes.hpp"
#include "scenario/cutting.hpp"
#include "specimen/packing.hpp"
#include "support/same_state.hpp"
#include "support/world_builder.hpp"

using namespace rockdem;

namespace {

using test::same_bits;

struct CutRun3 {
    World<3> world;
    std::unique_ptr<CuttingTest<3>> cut;
};

CutRun3 wedge_cut(SimdLanes lanes, long steps, int threads) {
    set_simd_lanes(lanes);
    set_thread_count(threads);
    CutRun3 r;
    r.world = test::small_world<3>({2650.0, 2e7, 1e7, 0.5, 2.0, 4.0, 0.2});
    PackingSpec<3> s;
    s.size = Vec3{{0.012, 0.008, 0.008}};
    s.radius_min = 0.0004;
    s.radius_max = 0.0006;
    s.count = 900;
    s.seed = 11;
    const Packing<3> pk = generate_packing(s);
    for (std::size_t k = 0; k < pk.radius.size(); ++k) test::add_ball<3>(r.world, pk.position[k], pk.radius[k]);
    r.world.bond_touching_pairs(1e-5);
    r.world.settings.renumber_interval = 200;
    CuttingSpec c;
    c.depth = 0.003;
    c.speed = 10.0;      // fast, so that the tool breaks bonds within the test
    c.start_gap = 1e-5;  // m: the tool starts at the rock face
    c.tool_normal_stiffness = 2e7, c.tool_shear_stiffness = 1e7;
    r.cut = std::make_unique<CuttingTest<3>>(c);
    r.cut->setup(r.world);
    r.world.prepare();
    test::run_steps(r.world, *r.cut, steps);
    return r;
}

}  // namespace

TEST(SimdLanes, EveryInstructionSetGivesTheScalarBits) {
    const SimdLanes before = simd_lanes();
    const int threads_before = thread_count();
    const long steps = 700;
    // The reference on one thread, the lanes on two: the lanes' groups are split between the threads.
    const CutRun3 reference = wedge_cut(SimdLanes::Scalar, steps, 1);
    EXPECT_EQ(reference.world.pair_lane_groups(), 0);
    ASSERT_GT(reference.world.broken_bond_count(), 20) << "the test must break bonds";
    ASSERT_GT(reference.world.neighbour_rebuilds(), 1) << "the test must rebuild the contact list";
    ASSERT_GT(reference.world.renumber_count(), 0) << "the test must renumber";
    int tested = 0;
    for (const SimdLanes lanes : {SimdLanes::Avx2, SimdLanes::Avx512}) {
        try {
            set_simd_lanes(lanes);
        } catch (const std::invalid_argument&) {
            continue;  // this processor has no such lanes
        }
        ++tested;
        SCOPED_TRACE(simd_lanes_name(lanes));
        const CutRun3 run = wedge_cut(lanes, steps, 2);
        const World<3>& a = reference.world;
        const World<3>& b = run.world;
        // Both ways through the lanes are taken: groups computed in lanes, groups handed back to the scalar law.
        EXPECT_GT(b.pair_lane_groups(), 2 * b.pair_lane_groups_handed_back());
        EXPECT_GT(b.pair_lane_groups_handed_back(), 0);
        // Every state array, the walls, the counters and the crack log (as a restarted run is checked), and the
        // two things that comparison leaves out: the particles' input numbers and the slots' normal forces.
        test::expect_identical(a, b);
        EXPECT_EQ(a.particles.id, b.particles.id);
        EXPECT_TRUE(same_bits(a.contacts.normal_force, b.contacts.normal_force));
    }
    set_simd_lanes(before);
    set_thread_count(threads_before);
    if (tested == 0) GTEST_SKIP() << "this processor has neither AVX2 nor AVX-512: only the scalar pair loop runs";
}

TEST(SimdLanes, NamesAreParsedAndAnUnknownNameIsAnError) {
    EXPECT_EQ(parse_simd_lanes("scalar", "test"), SimdLanes::Scalar);
    EXPECT_EQ(parse_simd_lanes("avx2", "test"), SimdLanes::Avx2);
    EXPECT_EQ(parse_simd_lanes("avx512", "test"), SimdLanes::Avx512);
    try {
        parse_simd_lanes("sse9", "environment variable ROCKDEM_SIMD_LANES");
        FAIL() << "an unknown name must be an error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("ROCKDEM_SIMD_LANES"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("scalar, avx2, avx512"), std::string::npos);
    }
    EXPECT_EQ(simd_lanes_kernel(SimdLanes::Scalar).width, 1);
}
