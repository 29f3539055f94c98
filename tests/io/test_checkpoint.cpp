// Checkpoint and restart (io/checkpoint.hpp): a run of 2N steps and a run of N steps, saved, loaded into a
// fresh world built from the same scenario and continued for N steps, end with the same bits (2D cutting
// and 3D compression, with walls and breaking bonds); the run loop's restart (run_scenario) writes the same
// particles.csv, history.csv and results; a truncated, corrupt or foreign checkpoint is an InputError.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "scenario/scenario_file.hpp"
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

// Under a confining pressure the surface found at the last rebuild is state: it is saved and restored.
TEST(Checkpoint, ConfinedCutting2DRestartedIsBitwiseIdentical) {
    std::string text = kCutting2D;
    const std::string type = "type = \"cutting\"\n";
    text.replace(text.find(type), type.size(), type + "confining_pressure = 20e6\n");
    straight_against_restarted<2>(text, 300, "confined2d");
}

TEST(Checkpoint, Compression3DRestartedIsBitwiseIdentical) {
    straight_against_restarted<3>(kCompression3D, 250, "comp3d");
}

// A parallel bond's history (its declared fields, saved by name) and the couples go through the checkpoint too.
TEST(Checkpoint, ParallelBondCompression3DRestartedIsBitwiseIdentical) {
    std::string text = kCompression3D.substr(0, kCompression3D.find("normal_stiffness = 2e7"));
    text += "model = \"parallel_bond\"\nnormal_stiffness = 2e7\nshear_stiffness = 1e7\nfriction_coefficient = 0.5\n"
            "bond_normal_stiffness = 6e12\nbond_shear_stiffness = 3e12\nbond_tensile_strength = 2e7\nbond_cohesion = 4e7\n";
    straight_against_restarted<3>(text, 250, "pbond3d");
}

// The triaxial test's servo state (the walls' phase, the consolidated reference, the lateral curve) is saved and
// restored; the checkpoint falls in the axial loading, after the consolidation.
TEST(Checkpoint, Triaxial3DRestartedIsBitwiseIdentical) {
    std::string text = kCompression3D;
    const std::string type = "type = \"compression\"\n";
    text.replace(text.find(type), type.size(), "type = \"triaxial\"\nconfining_pressure = 2e5\n");
    straight_against_restarted<3>(text, 400, "triax3d");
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
        written_ = std::make_unique<Scenario>(read_scenario(kCutting2D, "cut.toml"));
        setup_ = setup_of<2>(*written_);
        advance<2>(*written_, 120);
        loop_.steps_done = 120;
        loop_.peak_force.assign(world_of<2>(*written_).walls.size(), 0.0);
        write_checkpoint<2>(file_, world_of<2>(*written_), experiment_of<2>(*written_), setup_, loop_);
        good_ = read_file(file_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    /// Loads `bytes` as a checkpoint into a fresh scenario; returns the InputError message ("" if it loaded).
    std::string load(const std::string& bytes, const std::string& text = kCutting2D) {
        write_file(file_, bytes);
        // A failed load changes nothing: the fresh scenario is reused until a load succeeds.
        if (!fresh_ || text != fresh_text_) {
            fresh_ = std::make_unique<Scenario>(read_scenario(text, "cut.toml")), fresh_text_ = text;
            fresh_setup_ = fresh_->dimension == 2 ? setup_of<2>(*fresh_) : setup_of<3>(*fresh_);
        }
        Scenario& sc = *fresh_;
        try {
            if (sc.dimension == 2)
                loaded_loop_ = read_checkpoint<2>(file_, world_of<2>(sc), experiment_of<2>(sc), fresh_setup_);
            else
                loaded_loop_ = read_checkpoint<3>(file_, world_of<3>(sc), experiment_of<3>(sc), fresh_setup_);
        } catch (const InputError& e) {
            return e.what();
        }
        loaded_ = std::move(fresh_);  // the loaded state, for a look; the next load reads the scenario again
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

    /// The checkpoint of the saved state with one change made to it, written by write_checkpoint: its
    /// checksum fits.
    std::string written_with(const std::function<void(World<2>&, RunLoopState&)>& change) {
        World<2> w = world_of<2>(*written_);
        RunLoopState loop = loop_;
        change(w, loop);
        write_checkpoint<2>(file_, w, experiment_of<2>(*written_), setup_, loop);
        return read_file(file_);
    }

    std::string dir_, file_, good_;
    std::unique_ptr<Scenario> written_, fresh_, loaded_;
    CheckpointSetup setup_, fresh_setup_;
    RunLoopState loop_, loaded_loop_;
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
    wrong_version[12] = 10;
    EXPECT_NE(load(wrong_version).find("version"), std::string::npos);
    // A checkpoint of format 8 (before the contact lists were saved field by field) is refused with that reason.
    wrong_version[12] = 8;
    EXPECT_NE(load(wrong_version).find("format version 8; this rockdem reads version 9 (version 9 names each contact field"),
              std::string::npos);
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

/// One number of the state a checkpoint holds, and what it may be.
struct StateField {
    enum class Allowed {
        Finite,          ///< any finite number
        Magnitude,       ///< finite, |v| <= 1e9 (the coordinate and velocity limit of the scenario reader)
        NonNegative,     ///< finite, >= 0
        AsTheScenario,   ///< only the scenario's own value (the set-up fixes it: radius, mass, initial position, bond length)
    };
    const char* name;   ///< the field, as the message names it
    const char* entry;  ///< the entry, as the message names it ("particle 12")
    Allowed allowed;
    std::function<std::size_t(const World<2>&)> count;
    std::function<real&(World<2>&, RunLoopState&, std::size_t)> value;
    /// The entry the message names for the k-th value (default: k).
    std::function<std::size_t(World<2>&, std::size_t)> entry_of = [](World<2>&, std::size_t k) { return k; };

    /// Whether the state with entry k of this field at `v` (`was` before) is valid: by the field's rule alone.
    bool valid(real was, real v) const {
        switch (allowed) {
            case Allowed::Finite: return std::isfinite(v);
            case Allowed::Magnitude: return std::isfinite(v) && std::abs(v) <= 1e9;
            case Allowed::NonNegative: return std::isfinite(v) && v >= 0;
            case Allowed::AsTheScenario: return v == was;
        }
        return false;
    }
};

std::vector<StateField> state_fields() {
    using A = StateField::Allowed;
    auto particles = [](const World<2>& w) { return std::size_t(w.particles.size()); };
    auto contacts = [](const World<2>& w) { return w.contacts.size(); };
    auto bonds = [](const World<2>& w) { return std::size_t(w.intact_bond_count()); };
    auto kth_bond = [](World<2>& w, std::size_t k) {  // the slot of the k-th intact bond
        for (std::size_t s = 0;; ++s)
            if (w.contacts.bonded(s) && k-- == 0) return s;
    };
    StateField bond_length{"contacts.bond_length", "contact", A::AsTheScenario, bonds,
                           [=](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.contacts.bond_length[kth_bond(w, k)]; }};
    bond_length.entry_of = kth_bond;
    auto walls = [](const World<2>& w) { return w.walls.size(); };
    auto wall_contacts = [](const World<2>& w) { return w.wall_contacts.size(); };
    return {
        {"particles.position", "particle", A::Magnitude, particles, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.particles.position[k][0]; }},
        {"particles.velocity", "particle", A::Magnitude, particles, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.particles.velocity[k][1]; }},
        {"particles.angular_velocity", "particle", A::Finite, particles, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.particles.angular_velocity[k]; }},
        {"particles.orientation", "particle", A::Finite, particles, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.particles.orientation[k]; }},
        {"particles.radius", "particle", A::AsTheScenario, particles, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.particles.radius[k]; }},
        {"particles.mass", "particle", A::AsTheScenario, particles, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.particles.mass[k]; }},
        {"particles.inertia", "particle", A::AsTheScenario, particles, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.particles.inertia[k]; }},
        {"particles.prescribed_velocity", "particle", A::Magnitude, particles, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.particles.prescribed_velocity[k][0]; }},
        {"particles.force", "particle", A::Finite, particles, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.particles.force[k][1]; }},
        {"particles.torque", "particle", A::Finite, particles, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.particles.torque[k]; }},
        {"particles.initial_position", "particle", A::AsTheScenario, particles, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.particles.initial_position[k][1]; }},
        bond_length,
        {"contacts.normal_force", "contact", A::Finite, contacts, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.contacts.normal_force[k]; }},
        {"contacts.shear_displacement", "contact", A::Finite, contacts, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.contacts.shear_displacement[k]; }},
        {"contacts.force", "contact", A::Finite, contacts, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.contacts.load[k].force[0]; }},
        {"contacts.torque", "contact", A::Finite, contacts, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.contacts.load[k].torque[1]; }},
        {"wall_contacts.normal_force", "contact", A::Finite, wall_contacts, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.wall_contacts.normal_force[k]; }},
        {"walls.velocity", "wall", A::Magnitude, walls, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.walls[k].velocity[0]; }},
        {"walls.centre", "wall", A::Magnitude, walls, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.walls[k].centre[1]; }},
        {"walls.force", "wall", A::Finite, walls, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.walls[k].force[0]; }},
        {"walls.work", "wall", A::Finite, walls, [](World<2>& w, RunLoopState&, std::size_t k) -> real& { return w.walls[k].work; }},
        {"run.peak_force", "wall", A::NonNegative, walls, [](World<2>&, RunLoopState& loop, std::size_t k) -> real& { return loop.peak_force[k]; }},
    };
}

/// Bad values written into every field of a checkpoint (with a checksum that fits): each one refused with an
/// InputError naming the file, the field, the entry and what is allowed; a value the field allows loads.
TEST_F(CheckpointFiles, EveryValueOutOfRangeIsRefused) {
    const std::vector<StateField> fields = state_fields();
    const real nan = std::numeric_limits<real>::quiet_NaN(), inf = std::numeric_limits<real>::infinity();
    int refused = 0, valid = 0;
    for (const StateField& f : fields) {
        const std::size_t n = f.count(world_of<2>(*written_));
        ASSERT_GE(n, 1u) << f.name;
        const std::size_t k = n / 2;  // an entry in the middle
        for (real bad : {-1.0, 0.0, 1e10, 1e300, nan, inf, -inf}) {
            real was = 0;
            const std::string bytes = written_with([&](World<2>& w, RunLoopState& loop) {
                real& v = f.value(w, loop, k);
                was = v, v = bad;
            });
            const std::string msg = load(bytes);
            if (f.valid(was, bad)) {
                EXPECT_EQ(msg, "") << f.name << " = " << bad;
                ++valid;
                continue;
            }
            ++refused;
            EXPECT_NE(msg.find(file_ + ": " + f.name + ": "), std::string::npos) << f.name << " = " << bad << ": " << msg;
            EXPECT_NE(msg.find(fmt::format("{} {}: ", f.entry, f.entry_of(world_of<2>(*written_), k))), std::string::npos) << msg;
            const bool names_range = msg.find("outside [") != std::string::npos || msg.find("outside (") != std::string::npos ||
                                     msg.find("not a finite number in [") != std::string::npos ||
                                     msg.find("not a finite number in (") != std::string::npos;
            if (f.allowed == StateField::Allowed::AsTheScenario)
                EXPECT_TRUE(names_range || msg.find("the scenario's") != std::string::npos) << msg;
            else
                EXPECT_TRUE(names_range) << msg;
        }
    }
    // The issue's cases: a radius of -1 and of 0, a mass of -1 and a position of 1e10 were loaded (exit 0).
    for (const auto& [field, bad] : std::vector<std::pair<std::string, real>>{
             {"particles.radius", -1.0}, {"particles.radius", 0.0}, {"particles.radius", 1e300},
             {"particles.mass", -1.0}, {"particles.position", 1e10}}) {
        const std::string msg = load(written_with([&](World<2>& w, RunLoopState&) {
            if (field == "particles.radius") w.particles.radius[7] = bad;
            if (field == "particles.mass") w.particles.mass[7] = bad;
            if (field == "particles.position") w.particles.position[7][0] = bad;
        }));
        EXPECT_NE(msg.find(field + ": particle 7: "), std::string::npos) << msg;
    }
    EXPECT_NE(load(written_with([](World<2>& w, RunLoopState&) { w.particles.radius[7] = 1e300; }))
                  .find("particles.radius: particle 7: 1e+300 is outside (0, 1e+09] m"),
              std::string::npos);
    // 22 fields x 7 values. Refused: 5 x 5 beyond 1e9 or not finite (positions, velocities, wall centres), 11 x 3 not
    // finite (forces, springs, spins, works), 4 negative or not finite (peak force), 5 x 7 not the scenario's
    // (radius, mass, inertia, initial position, bond length). The rest are valid (a force of -1 or 1e300, ...).
    EXPECT_EQ(refused + valid, 22 * 7);
    EXPECT_EQ(refused, 5 * 5 + 11 * 3 + 4 + 5 * 7);
    EXPECT_EQ(valid, 5 * 2 + 11 * 4 + 3);

    // The world's private numbers, at their place after the WRLD tag: time, step, time step, skin.
    const std::string payload = good_.substr(56);
    const std::size_t wrld = payload.find("WRLD");
    ASSERT_NE(wrld, std::string::npos);
    auto with_number = [&](std::size_t at, real v) {
        std::string p = payload;
        std::memcpy(p.data() + wrld + 4 + at, &v, 8);
        return resigned(p);
    };
    for (real bad : {-1.0, nan, inf}) EXPECT_NE(load(with_number(0, bad)).find(": time: "), std::string::npos) << bad;
    for (real bad : {-1.0, 0.0, 1.0, nan, inf}) EXPECT_NE(load(with_number(16, bad)).find(": time_step: "), std::string::npos) << bad;
    for (real bad : {-1.0, 0.0, 1e300, nan}) EXPECT_NE(load(with_number(24, bad)).find(": skin: "), std::string::npos) << bad;
    long step = -5;
    std::string p = payload;
    std::memcpy(p.data() + wrld + 4 + 8, &step, 8);
    EXPECT_NE(load(resigned(p)).find(": step: "), std::string::npos);
}

/// Random changes of one value of the state (a bit of the top twelve of a double: sign and exponent), written
/// with a checksum that fits. Whether each leaves a valid state is decided by the field's rule alone
/// (StateField::valid): every invalid one must be refused naming its field, and every valid one must load with
/// the value as changed.
class CheckpointFlips : public CheckpointFiles {
protected:
    /// `count` changes of values of `fields`, drawn with `seed`; returns (refused, valid).
    std::pair<int, int> flips(const std::vector<StateField>& fields, std::uint64_t seed, int count) {
        std::mt19937_64 rng(seed);
        int refused = 0, valid = 0;
        for (int t = 0; t < count; ++t) {
            const StateField& f = fields[rng() % fields.size()];
            const std::size_t k = rng() % f.count(world_of<2>(*written_));
            const int bit = 52 + int(rng() % 12);
            real was = 0, now = 0;
            const std::string bytes = written_with([&](World<2>& w, RunLoopState& loop) {
                real& v = f.value(w, loop, k);
                std::uint64_t b;
                std::memcpy(&b, &v, 8);
                b ^= std::uint64_t(1) << bit;
                was = v;
                std::memcpy(&v, &b, 8);
                now = v;
            });
            const std::string msg = load(bytes);
            if (f.valid(was, now)) {
                ++valid;
                EXPECT_EQ(msg, "") << f.name << " " << k << ": " << was << " -> " << now;
                if (msg.empty()) {  // loaded as changed (the same entry: the loaded world has the checkpoint's numbering)
                    EXPECT_EQ(f.value(world_of<2>(*loaded_), loaded_loop_, k), now) << f.name;
                }
            } else {
                ++refused;
                EXPECT_NE(msg.find(f.name + std::string(": ")), std::string::npos)
                    << f.name << " " << k << ": " << was << " -> " << now << ": " << msg;
            }
        }
        return {refused, valid};
    }
};

TEST_F(CheckpointFlips, RandomFlipsOfAValueAreRefusedUnlessValid) {
    // Any field: most changes of a velocity, a force or a spring leave a valid (other) state, which loads; with
    // seed 21, 5 of the 30 do not (all refused) and 25 do (all loaded as changed).
    const auto [refused, valid] = flips(state_fields(), 21, 30);
    EXPECT_EQ(refused + valid, 30);
    EXPECT_EQ(refused, 5) << refused << " of 30 random flips refused, " << valid << " valid";
    // The values the set-up fixes (radius, mass, inertia, initial position, bond length): every change is refused.
    std::vector<StateField> fixed;
    for (const StateField& f : state_fields())
        if (f.allowed == StateField::Allowed::AsTheScenario) fixed.push_back(f);
    ASSERT_EQ(fixed.size(), 5u);
    const auto [fixed_refused, fixed_valid] = flips(fixed, 22, 30);
    EXPECT_EQ(fixed_refused, 30) << fixed_refused << " of 30 random flips refused";
    EXPECT_EQ(fixed_valid, 0);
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
    EXPECT_NE(other_stiffness.find("the set-up differs in interactions[0].normal_stiffness (20000000000.0 in the checkpoint, "
                                   "30000000000.0 in the scenario); interactions (the world's"),
              std::string::npos)
        << other_stiffness;
    // The tool's speed, which the fingerprint left out before the set-up record.
    const std::string other_speed = load(good_, with(kCutting2D, "speed = 20.0", "speed = 10.0"));
    EXPECT_NE(other_speed.find("scenario.speed (20.0 in the checkpoint, 10.0 in the scenario)"), std::string::npos) << other_speed;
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
