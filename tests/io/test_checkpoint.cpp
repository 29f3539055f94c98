// Checkpoint and restart (io/checkpoint.hpp): a run of 2N steps and a run of N steps, saved, loaded into a
// fresh world built from the same scenario and continued for N steps, end with the same bits (2D cutting
// and 3D compression, with walls and breaking bonds); the run loop's restart (run_scenario) writes the same
// particles.csv, history.csv and results; a truncated, corrupt or foreign checkpoint is an InputError.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/scenario_file.hpp"
#include "scenario/run.hpp"
#include "support/same_state.hpp"
#include "support/small_scenarios.hpp"

namespace rockdem {
namespace {

using test::expect_identical;

namespace fs = std::filesystem;

const std::string& kCutting2D = test::kSmallCut2D;

// A small bonded block of spheres squeezed fast between platens, with weak bonds.
const std::string kCompression3D = R"([simulation]
dimension = 3
steps = 600
output_interval = 25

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
normal_stiffness = 2e7
shear_stiffness = 1e7
friction_coefficient = 0.5
bond_tensile_strength = 2.0
bond_shear_strength = 5.0
)";

std::string temp_dir(const std::string& name) {
    const fs::path p = fs::temp_directory_path() / fmt::format("rockdem_ckpt_{}_{}", name, ::getpid());
    fs::remove_all(p);
    fs::create_directories(p);
    return p.string();
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void write_file(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
}

template <int D>
World<D>& world_of(Scenario& sc) {
    return *std::get<std::unique_ptr<World<D>>>(sc.world);
}
template <int D>
Experiment<D>* experiment_of(Scenario& sc) {
    return std::get<std::unique_ptr<Experiment<D>>>(sc.experiment).get();
}

/// The set-up of a scenario as read (before any step).
template <int D>
CheckpointSetup setup_of(Scenario& sc) {
    return checkpoint_setup<D>(world_of<D>(sc), sc.type, sc.inputs);
}

template <int D>
void advance(Scenario& sc, long steps) {
    World<D>& w = world_of<D>(sc);
    Experiment<D>* e = experiment_of<D>(sc);
    for (long k = 0; k < steps; ++k) {
        e->before_step(w);
        w.step();
        e->after_step(w);
    }
}

/// 2N steps straight, against N steps + checkpoint + a fresh scenario + load + N steps.
template <int D>
void straight_against_restarted(const std::string& text, long n, const std::string& name) {
    const std::string dir = temp_dir(name);
    const std::string file = dir + "/checkpoint.bin";

    Scenario straight = read_scenario(text, name + ".toml");
    advance<D>(straight, 2 * n);

    Scenario first = read_scenario(text, name + ".toml");
    const CheckpointSetup setup = setup_of<D>(first);
    advance<D>(first, n);
    RunLoopState loop;
    loop.steps_done = n;
    loop.peak_force.assign(world_of<D>(first).walls.size(), 1.5);
    loop.kinetic_early_max = 0.25;
    write_checkpoint<D>(file, world_of<D>(first), experiment_of<D>(first), setup, loop);
    EXPECT_FALSE(fs::exists(file + ".tmp"));

    Scenario second = read_scenario(text, name + ".toml");
    const long rebuilds_before = world_of<D>(second).neighbour_rebuilds();
    const RunLoopState back = read_checkpoint<D>(file, world_of<D>(second), experiment_of<D>(second), setup_of<D>(second));
    EXPECT_EQ(back.steps_done, n);
    EXPECT_EQ(back.peak_force, loop.peak_force);
    EXPECT_EQ(back.kinetic_early_max, 0.25);
    EXPECT_EQ(world_of<D>(second).step_count(), n);
    expect_identical(world_of<D>(first), world_of<D>(second));
    advance<D>(second, n);

    const World<D>& a = world_of<D>(straight);
    const World<D>& b = world_of<D>(second);
    ASSERT_GT(a.broken_bond_count(), world_of<D>(first).broken_bond_count())
        << "bonds must break after the checkpoint for the test to mean anything";
    ASSERT_GT(world_of<D>(first).broken_bond_count(), 0);
    ASSERT_GT(a.neighbour_rebuilds(), rebuilds_before + 1);
    expect_identical(a, b);
    EXPECT_EQ(experiment_of<D>(straight)->results(a).dump(), experiment_of<D>(second)->results(b).dump());
    EXPECT_EQ(experiment_of<D>(straight)->history_values(), experiment_of<D>(second)->history_values());
    fs::remove_all(dir);
}

TEST(Checkpoint, Cutting2DRestartedIsBitwiseIdentical) { straight_against_restarted<2>(kCutting2D, 300, "cut2d"); }

TEST(Checkpoint, Compression3DRestartedIsBitwiseIdentical) {
    straight_against_restarted<3>(kCompression3D, 250, "comp3d");
}

/// The run loop: a run with checkpoints, then a restart from its last checkpoint into the same folder
/// (history.csv has rows after the checkpoint: they are replaced) and into a new folder.
TEST(Checkpoint, RunScenarioRestartWritesTheSameOutputs) {
    const std::string dir = temp_dir("run");
    const std::string a = dir + "/a", b = dir + "/b";
    RunOptions opt;
    opt.quiet = true;
    opt.out_dir = a;
    opt.checkpoint_every = 250;  // checkpoints at 250 and 500 of 700 steps
    Scenario sc = read_scenario(kCutting2D, "cut.toml");
    const nlohmann::json straight = run_scenario(sc, opt);
    ASSERT_EQ(straight["status"], "completed");
    ASSERT_EQ(straight["checkpoint"]["step"], 500);
    ASSERT_GT(straight["bonds_broken"].get<long>(), 0);
    const std::string particles = read_file(a + "/particles.csv"), history = read_file(a + "/history.csv");
    const std::string bonds = read_file(a + "/broken_bonds.csv");

    // Into a new folder: the history up to step 500 comes from the checkpoint's folder.
    Scenario again = read_scenario(kCutting2D, "cut.toml");
    RunOptions ropt;
    ropt.quiet = true;
    ropt.out_dir = b;
    ropt.restart_file = a + "/checkpoint.bin";
    const nlohmann::json restarted = run_scenario(again, ropt);
    EXPECT_EQ(restarted["status"], "completed");
    EXPECT_EQ(restarted["restarted_from"]["step"], 500);
    EXPECT_EQ(read_file(b + "/particles.csv"), particles);
    EXPECT_EQ(read_file(b + "/history.csv"), history);
    EXPECT_EQ(read_file(b + "/broken_bonds.csv"), bonds);
    EXPECT_EQ(restarted["results"].dump(), straight["results"].dump());
    EXPECT_EQ(restarted["walls"].dump(), straight["walls"].dump());
    EXPECT_FALSE(fs::exists(b + "/history.csv.part"));

    // In place, with checkpoints again: history.csv is cut back to step 500 and continued.
    Scenario third = read_scenario(kCutting2D, "cut.toml");
    ropt.out_dir = a;
    ropt.checkpoint_every = 100;
    const nlohmann::json in_place = run_scenario(third, ropt);
    EXPECT_EQ(read_file(a + "/particles.csv"), particles);
    EXPECT_EQ(read_file(a + "/history.csv"), history);
    EXPECT_EQ(in_place["results"].dump(), straight["results"].dump());
    EXPECT_EQ(in_place["checkpoint"]["step"], 700);
    fs::remove_all(dir);
}

/// Ctrl-C with checkpoints on: a checkpoint at the interruption, and the restart finishes the run.
TEST(Checkpoint, InterruptedRunLeavesACheckpointToContinueFrom) {
    const std::string dir = temp_dir("interrupt");
    RunOptions opt;
    opt.quiet = true;
    opt.out_dir = dir + "/full";
    Scenario sc = read_scenario(kCutting2D, "cut.toml");
    const nlohmann::json full = run_scenario(sc, opt);

    long polls = 0;
    opt.out_dir = dir + "/cut";
    opt.checkpoint_every = 1000;  // none on the way: only the one at the interruption
    opt.stop_requested = [&] { return ++polls > 333; };
    Scenario first = read_scenario(kCutting2D, "cut.toml");
    const nlohmann::json stopped = run_scenario(first, opt);
    ASSERT_EQ(stopped["status"], "interrupted");
    ASSERT_EQ(stopped["checkpoint"]["step"], 333);

    RunOptions ropt;
    ropt.quiet = true;
    ropt.out_dir = dir + "/cut";
    ropt.restart_file = dir + "/cut/checkpoint.bin";
    Scenario second = read_scenario(kCutting2D, "cut.toml");
    const nlohmann::json done = run_scenario(second, ropt);
    EXPECT_EQ(done["status"], "completed");
    EXPECT_EQ(read_file(dir + "/cut/particles.csv"), read_file(dir + "/full/particles.csv"));
    EXPECT_EQ(read_file(dir + "/cut/history.csv"), read_file(dir + "/full/history.csv"));
    EXPECT_EQ(done["results"].dump(), full["results"].dump());
    fs::remove_all(dir);
}

class CheckpointFiles : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = temp_dir("bad");
        file_ = dir_ + "/checkpoint.bin";
        Scenario sc = read_scenario(kCutting2D, "cut.toml");
        const CheckpointSetup setup = setup_of<2>(sc);
        advance<2>(sc, 120);
        RunLoopState loop;
        loop.steps_done = 120;
        loop.peak_force.assign(world_of<2>(sc).walls.size(), 0.0);
        write_checkpoint<2>(file_, world_of<2>(sc), experiment_of<2>(sc), setup, loop);
        good_ = read_file(file_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    /// Loads `bytes` as a checkpoint into a fresh scenario; returns the InputError message ("" if it loaded).
    std::string load(const std::string& bytes, const std::string& text = kCutting2D) {
        write_file(file_, bytes);
        // A failed load changes nothing, and a successful one only the state: the fresh scenario is reused.
        if (!fresh_ || text != fresh_text_) fresh_ = std::make_unique<Scenario>(read_scenario(text, "cut.toml")), fresh_text_ = text;
        Scenario& sc = *fresh_;
        try {
            if (sc.dimension == 2)
                read_checkpoint<2>(file_, world_of<2>(sc), experiment_of<2>(sc), setup_of<2>(sc));
            else
                read_checkpoint<3>(file_, world_of<3>(sc), experiment_of<3>(sc), setup_of<3>(sc));
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    }

    /// The checkpoint with its payload replaced and the header's size and checksum made to fit (a file that
    /// passes the checksum but holds nonsense).
    std::string resigned(std::string payload) const {
        std::string out = good_.substr(0, 56) + payload;
        const std::uint64_t size = payload.size();
        std::uint64_t h = 14695981039346656037ull;
        for (unsigned char c : payload) h = (h ^ c) * 1099511628211ull;
        std::memcpy(out.data() + 40, &size, 8);
        std::memcpy(out.data() + 48, &h, 8);
        return out;
    }

    std::string dir_, file_, good_;
    std::unique_ptr<Scenario> fresh_;
    std::string fresh_text_;
};

TEST_F(CheckpointFiles, TheGoodFileLoads) { EXPECT_EQ(load(good_), ""); }

TEST_F(CheckpointFiles, MissingFileIsAnInputError) {
    Scenario sc = read_scenario(kCutting2D, "cut.toml");
    EXPECT_THROW(read_checkpoint<2>(dir_ + "/none.bin", world_of<2>(sc), experiment_of<2>(sc), setup_of<2>(sc)), InputError);
}

TEST_F(CheckpointFiles, TruncatedFilesAreInputErrors) {
    for (std::size_t n : {std::size_t(0), std::size_t(5), std::size_t(11), std::size_t(30), std::size_t(55), std::size_t(56),
                          std::size_t(100), good_.size() / 2, good_.size() - 1}) {
        const std::string msg = load(good_.substr(0, n));
        EXPECT_NE(msg, "") << n;
        if (n >= 56) {
            EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
        }
    }
    EXPECT_NE(load(good_ + "x"), "");
}

TEST_F(CheckpointFiles, CorruptBytesAreInputErrors) {
    std::mt19937_64 rng(11);
    for (int k = 0; k < 120; ++k) {
        std::string bad = good_;
        const std::size_t at = k < 56 ? std::size_t(k) : std::size_t(rng() % bad.size());
        bad[at] = char(bad[at] ^ char(1 + rng() % 255));
        EXPECT_NE(load(bad), "") << "byte " << at;
    }
    std::string wrong_magic = good_;
    wrong_magic[0] = 'X';
    EXPECT_NE(load(wrong_magic).find("not a rockdem checkpoint"), std::string::npos);
    std::string wrong_version = good_;
    wrong_version[12] = 9;
    EXPECT_NE(load(wrong_version).find("version"), std::string::npos);
}

/// Nonsense that passes the checksum: every mutation is refused or loads; none crashes (ASan, UBSan).
TEST_F(CheckpointFiles, ResignedNonsenseNeverCrashes) {
    const std::string payload = good_.substr(56);
    EXPECT_EQ(load(resigned(payload)), "");
    std::mt19937_64 rng(5);
    int refused = 0;
    for (int k = 0; k < 150; ++k) {
        std::string p = payload;
        switch (k % 3) {
            case 0: p.resize(rng() % p.size()); break;                       // cut short
            case 1:                                                           // scribble over some bytes
                for (int m = 0; m < 4; ++m) p[rng() % p.size()] = char(rng());
                break;
            default: {                                                        // a huge length somewhere
                const std::size_t at = rng() % (p.size() - 8);
                const std::uint64_t big = (rng() % 2) ? ~0ull : (1ull << (20 + rng() % 40));
                std::memcpy(p.data() + at, &big, 8);
            }
        }
        refused += load(resigned(p)).empty() ? 0 : 1;
    }
    EXPECT_GE(refused, 50);
}

TEST_F(CheckpointFiles, AnotherScenarioIsRefused) {
    auto with = [](std::string text, const std::string& from, const std::string& to) {
        const auto at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return text.replace(at, from.size(), to);
    };
    const std::string other_count = load(good_, with(kCutting2D, "count = 190", "count = 180"));
    EXPECT_NE(other_count.find("another scenario"), std::string::npos) << other_count;
    EXPECT_NE(other_count.find("190 particles"), std::string::npos) << other_count;
    const std::string other_seed = load(good_, with(kCutting2D, "seed = 3", "seed = 4"));
    EXPECT_NE(other_seed.find("another scenario"), std::string::npos) << other_seed;
    std::string granite = kCutting2D;
    for (auto at = granite.find("rock"); at != std::string::npos; at = granite.find("rock", at)) granite.replace(at, 4, "granite");
    const std::string other_material = load(good_, granite);
    EXPECT_NE(other_material.find("materials"), std::string::npos) << other_material;
    const std::string other_stiffness = load(good_, with(kCutting2D, "normal_stiffness = 2e10", "normal_stiffness = 3e10"));
    EXPECT_NE(other_stiffness.find("another scenario"), std::string::npos) << other_stiffness;
    const std::string other_dimension = load(good_, kCompression3D);
    EXPECT_NE(other_dimension.find("2D"), std::string::npos) << other_dimension;
    // Run control is not part of the set-up: a restart may run longer.
    EXPECT_EQ(load(good_, with(kCutting2D, "steps = 700", "steps = 900")), "");
}

/// Through the command line's path: run_scenario with a foreign checkpoint throws InputError (exit 2).
TEST_F(CheckpointFiles, RunScenarioRefusesAForeignCheckpoint) {
    Scenario sc = read_scenario(kCompression3D, "comp.toml");
    RunOptions opt;
    opt.quiet = true;
    opt.out_dir = dir_ + "/out";
    opt.restart_file = file_;
    EXPECT_THROW(run_scenario(sc, opt), InputError);
}

}  // namespace
}  // namespace rockdem
