#include "scenario/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/threads.hpp"
#include "engine/simd_lanes.hpp"
#include "io/checkpoint.hpp"
#include "io/output.hpp"
#include "io/picture.hpp"
#include "scenario/scenario_file.hpp"
#include "io/vtk_writer.hpp"
#include "scenario/builtin.hpp"
#include "scenario/run_length.hpp"

namespace rockdem {

namespace {

template <int D>
nlohmann::json vec_json(const Vec<D>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (int k = 0; k < D; ++k) a.push_back(v[k]);
    return a;
}

template <int D>
std::array<real, 3> padded(const Vec<D>& v) {
    std::array<real, 3> a{};
    for (int k = 0; k < D; ++k) a[std::size_t(k)] = v[k];
    return a;
}
inline std::array<real, 3> padded(real spin_2d) { return {0, 0, spin_2d}; }

/// The checks that stop a run that has gone unstable, every kCheckEvery steps (the world itself stops on
/// a non-finite position, every step): an energy blow-up, and a particle leaving the domain.
template <int D>
class StabilityMonitor {
public:
    static constexpr long kCheckEvery = 100;
    static constexpr long kEarlySteps = 1000;
    static constexpr real kGrowth = 1e6;   ///< over the largest kinetic energy of the first kEarlySteps steps
    static constexpr real kSupply = 1e3;   ///< over the energy put in so far

    StabilityMonitor(const World<D>& w, real domain_limit) {
        const auto& p = w.particles;
        Vec<D> lo, hi;
        for (int k = 0; k < D; ++k) lo[k] = std::numeric_limits<real>::max(), hi[k] = -lo[k];
        real r_min = std::numeric_limits<real>::max();
        for (Index i = 0; i < p.size(); ++i) {
            for (int k = 0; k < D; ++k)
                lo[k] = std::min(lo[k], p.initial_position[i][k] - p.radius[i]),
                hi[k] = std::max(hi[k], p.initial_position[i][k] + p.radius[i]);
            r_min = std::min(r_min, p.radius[i]);
        }
        centre_ = 0.5 * (lo + hi);
        find_kinematic(w);
        limit_ = domain_limit > 0 ? domain_limit : 100.0 * norm(hi - lo);
        for (int a = 0; a < w.interactions.material_count(); ++a)
            for (int b = 0; b < w.interactions.material_count(); ++b)
                if (w.interactions.get(a, b).defined)
                    stiffness_ = std::max({stiffness_, w.interactions.get(a, b).normal_stiffness,
                                           w.interactions.get(a, b).shear_stiffness});
        estimate_ = w.critical_time_step();
        // An energy scale for a world at rest: every particle in a contact compressed by 1% of the smallest radius.
        floor_ = real(p.size()) * 0.5 * stiffness_ * (0.01 * r_min) * (0.01 * r_min);
    }

    /// The state at the start of a run (not of a restart: that comes from the checkpoint).
    void start(const World<D>& w, RunLoopState& loop) const {
        loop.initial_energy = w.elastic_energy() + free_kinetic_energy(w);
        loop.kinetic_early_max = free_kinetic_energy(w);
        loop.kinematic_work = 0;
    }

    /// After every step: the work of the particles moving at a prescribed velocity; every kCheckEvery steps
    /// the checks. Throws RunError naming the step and the likely cause.
    void after_step(const World<D>& w, RunLoopState& loop) const {
        const auto& p = w.particles;
        for (Index i : kinematic_) loop.kinematic_work -= dot(p.force[i], p.velocity[i]) * w.time_step();
        const long step = w.step_count();
        if (step % kCheckEvery != 0) return;
        // (a) energy blow-up: far above what the run has seen early on and far above all the energy put in
        const real ke = free_kinetic_energy(w);
        real supplied = loop.initial_energy + loop.kinematic_work;
        for (const auto& wall : w.walls) supplied += wall.work;
        if (norm2(w.settings.gravity) > 0)
            for (Index i = 0; i < p.size(); ++i)
                if (p.constraint[i] == Constraint::Free)
                    supplied += p.mass[i] * dot(w.settings.gravity, p.position[i] - p.initial_position[i]);
        const real scale = std::max(supplied, floor_);
        if (!std::isfinite(ke) || (ke > kGrowth * loop.kinetic_early_max && ke > kSupply * scale))
            throw RunError(fmt::format(
                "step {} (t = {:.6g} s): the run went unstable (energy blow-up): the kinetic energy {:.4g} {} is {:.3g} "
                "times its largest value of the first {} steps and {:.3g} times the energy put in so far ({:.4g} {}: "
                "initial elastic and kinetic energy, work of walls, gravity and moving particles). {}",
                step, w.time(), ke, D == 2 ? "J/m" : "J", loop.kinetic_early_max > 0 ? ke / loop.kinetic_early_max : ke,
                kEarlySteps, ke / scale, scale, D == 2 ? "J/m" : "J", hint(w)));
        // (b) a particle far outside the initial specimen
        real far2 = 0;
        Index far = -1;
        for (Index i = 0; i < p.size(); ++i) {
            const real d2 = norm2(p.position[i] - centre_);
            if (d2 > far2) far2 = d2, far = i;
        }
        if (far >= 0 && far2 > limit_ * limit_)
            throw RunError(fmt::format(
                "step {} (t = {:.6g} s): particle {} left the domain (numbered in the input's order): it is {:.4g} m from the centre of the initial "
                "specimen, beyond the limit of {:.4g} m (simulation.domain_limit; default 100 x the specimen's size). "
                "The run went unstable or the particle was flung out. {}",
                step, w.time(), p.id[std::size_t(far)], std::sqrt(far2), limit_, hint(w)));
        if (step <= kEarlySteps) loop.kinetic_early_max = std::max(loop.kinetic_early_max, ke);
    }

    /// The particles moving at a prescribed velocity; found again after a restart or a renumbering.
    void find_kinematic(const World<D>& w) {
        kinematic_.clear();
        for (Index i = 0; i < w.particles.size(); ++i)
            if (w.particles.constraint[i] == Constraint::PrescribedVelocity) kinematic_.push_back(i);
    }
private:
    static real free_kinetic_energy(const World<D>& w) {
        const auto& p = w.particles;
        real e = 0;
        for (Index i = 0; i < p.size(); ++i)
            if (p.constraint[i] == Constraint::Free)
                e += 0.5 * p.mass[i] * norm2(p.velocity[i]) + 0.5 * p.inertia[i] * dot(p.angular_velocity[i], p.angular_velocity[i]);
        return e;
    }
    std::string hint(const World<D>& w) const {
        const real estimate = estimate_;
        return fmt::format(
            "Likely cause: the time step {:.4g} s is {:.3g} times the critical estimate {:.4g} s (at the start) for the contact "
            "stiffness (stiffest contact k = {:.4g} {}); use time_step = \"auto\", a smaller step or softer contacts",
            w.time_step(), w.time_step() / estimate, estimate, stiffness_, D == 2 ? "Pa" : "N/m");
    }
    Vec<D> centre_{};
    real limit_ = 0, stiffness_ = 0, floor_ = 0, estimate_ = 0;
    std::vector<Index> kinematic_;
};

/// history.csv of a restarted run: the rows of an earlier history.csv up to `step` (without its header).
std::string history_rows_up_to(const std::string& path, long step) {
    std::ifstream in(path);
    std::string line, kept;
    if (!in || !std::getline(in, line)) return kept;  // no file, or no header
    while (std::getline(in, line)) {
        const auto comma = line.find(',');
        if (comma == std::string::npos) break;
        char* end = nullptr;
        const long s = std::strtol(line.c_str() + comma + 1, &end, 10);
        if (end == line.c_str() + comma + 1 || s > step) break;
        kept += line;
        kept += '\n';
    }
    return kept;
}

/// history.csv = the header of `part`, the kept rows, then the rows of `part`; written atomically.
void merge_history(const std::string& target, const std::string& kept, const std::string& part) {
    std::ifstream in(part);
    std::string header, line;
    std::getline(in, header);
    const std::string tmp = target + ".tmp";
    {
        std::ofstream out = open_output(tmp);
        out << header << '\n' << kept;
        while (std::getline(in, line)) out << line << '\n';
        close_output(out, tmp);
    }
    std::error_code ec;
    std::filesystem::rename(tmp, target, ec);
    if (ec) throw RunError("cannot rename " + tmp + " to " + target + ": " + ec.message());
}

}  // namespace

// ======================================================================================================
// The dimension-free interface the Simulation forwards to; Runner<D> below is the run loop of one world.
// ======================================================================================================

struct Simulation::Impl {
    virtual ~Impl() = default;
    virtual long advance(long steps, real until_time) = 0;
    virtual bool finished() const = 0;
    virtual long steps_total_estimate() const = 0;
    virtual nlohmann::json summary() const = 0;
    virtual nlohmann::json finish() = 0;
    virtual real time() const = 0;
    virtual long step() const = 0;
    virtual real time_step() const = 0;
    virtual int components(ParticleField f) const = 0;
    virtual void copy_particle_values(ParticleField f, real* out) const = 0;
    virtual std::vector<Constraint> particle_constraints() const = 0;
    virtual PairTable pairs(PairSelection selection) const = 0;
    virtual std::vector<WallState> walls() const = 0;
    virtual std::vector<CrackRecord> crack_log() const = 0;
    virtual long intact_bond_count() const = 0;
    virtual long broken_bond_count() const = 0;
    virtual real kinetic_energy() const = 0;
    virtual real elastic_energy() const = 0;
    virtual real critical_time_step() const = 0;
    virtual nlohmann::json results() const = 0;
    virtual std::string result_table() const = 0;
    virtual const std::vector<std::string>& notices() const = 0;
    virtual const std::vector<Index>& id_of_slot() const = 0;
    virtual long renumber_count() const = 0;
    virtual void prescribe_wall_velocity(const std::string& wall, const std::vector<real>* velocity) = 0;
    virtual void set_constraint(const std::vector<Index>& ids, bool fixed) = 0;
    virtual void set_interaction_parameter(const std::string& a, const std::string& b, const std::string& parameter,
                                           real value) = 0;
    virtual void set_material_parameter(const std::string& material, const std::string& parameter, real value) = 0;

    Scenario sc;
    SimulationOptions options;
    Simulation* owner = nullptr;  ///< the Simulation that holds this (for the per-step callback)
    std::function<void(real, long, long)> progress;
    std::function<bool()> stop_poll;
    std::atomic<bool> stop_flag{false};
    std::function<void(Simulation&)> on_step;
    std::function<void(const std::vector<Index>&)> on_renumber;
    std::vector<Index> slot_of_id;  ///< the inverse of id_of_slot()
    bool interrupted = false;
    std::string failure;

    explicit Impl(Scenario s, SimulationOptions o) : sc(std::move(s)), options(std::move(o)) {}
};

namespace {

template <int D>
class Runner final : public Simulation::Impl {
public:
    Runner(Scenario s, SimulationOptions o)
        : Impl(std::move(s), std::move(o)),
          world_(*std::get<std::unique_ptr<World<D>>>(sc.world)),
          experiment_(std::get<std::unique_ptr<Experiment<D>>>(sc.experiment).get()),
          monitor_(world_, sc.control.domain_limit) {
        namespace fs = std::filesystem;
        const bool files = !options.out_dir.empty();
        if (files) prepare_output_folder(options.out_dir);
        dir_ = options.out_dir + "/";

        // All of this from the world as the scenario built it, so that a restart computes the same.
        duration_ = sc.control.duration;
        if (sc.control.steps < 0 && duration_ < 0) duration_ = experiment_ ? experiment_->time_limit(world_) : 0.0;
        // A run given in steps makes exactly that many; a run given in time (or limited by its experiment) runs
        // until the simulated time reaches the duration, so that a time step that shrinks on the way (more
        // contacts) does not end it early. total_steps is then the estimate at the current step, for progress.
        by_time_ = sc.control.steps < 0;
        total_steps_ = by_time_ ? steps_left_estimate(0) : sc.control.steps;
        bonds_initial_ = world_.intact_bond_count();
        if (!files && options.checkpoint_every > 0)
            throw InputError("", "checkpoint_every", "checkpoints need an output folder (none given: no files are written)");
        checkpoint_every_ = !files ? 0 : options.checkpoint_every >= 0 ? options.checkpoint_every : sc.control.checkpoint_interval;
        checkpoint_path_ = dir_ + "checkpoint.bin";
        // The set-up a checkpoint records and a restart compares, of the world as the scenario built it; only a
        // run that writes or reads checkpoints needs it.
        if (!options.restart_file.empty() || checkpoint_every_ > 0) setup_ = checkpoint_setup(world_, sc.type, sc.inputs);
        loop_.peak_force.assign(world_.walls.size(), 0.0);
        monitor_.start(world_, loop_);

        // A restart: the state from the checkpoint, and the history rows up to its step.
        restarted_ = !options.restart_file.empty();
        if (restarted_) {
            loop_ = read_checkpoint<D>(options.restart_file, world_, experiment_, *setup_);
            monitor_.find_kinematic(world_);  // the checkpoint's numbering may differ from the scenario's
            if (files) {
                std::string source = dir_ + "history.csv";
                if (!fs::exists(source)) source = (fs::path(options.restart_file).parent_path() / "history.csv").string();
                kept_history_ = history_rows_up_to(source, loop_.steps_done);
            }
        }
        history_path_ = dir_ + "history.csv", part_path_ = dir_ + "history.csv.part";
        if (files) {
            write_specimen_csv(dir_ + "specimen.csv", world_);
            history_ = std::make_unique<HistoryWriter<D>>(restarted_ ? part_path_ : history_path_, world_,
                                                          experiment_ ? experiment_->history_columns() : std::vector<std::string>{});
            // ParaView frames every vtk_interval steps (the first at the start) and PNG snapshots at chosen times.
            if (sc.control.vtk_interval > 0) {
                vtk_ = std::make_unique<VtkSeries<D>>(options.out_dir + "/vtk", sc.name);
                if (world_.step_count() == 0) write_vtk_frame();
            }
            snapshots_ = !sc.control.snapshot_times.empty();
        }
        while (next_snapshot_ < sc.control.snapshot_times.size() && sc.control.snapshot_times[next_snapshot_] < world_.time()) ++next_snapshot_;
        snapshot_colouring_ = sc.control.snapshot_colouring == "fragments" ? Colouring::Fragment
                              : sc.control.snapshot_colouring == "speed"   ? Colouring::Speed
                                                                           : Colouring::IntactBondFraction;
        done_ = done_at_start_ = loop_.steps_done;
        // A checkpoint written at the step the experiment's stop rule was met continues with no step.
        stopped_by_rule_ = restarted_ && experiment_ && experiment_->finished();
        renumbers_seen_ = world_.renumber_count();
        slot_of_id = world_.index_of_id();
    }

    ~Runner() override {
        std::error_code ec;  // a restart's new rows, merged into history.csv by finish() and each checkpoint
        if (restarted_ && history_) std::filesystem::remove(part_path_, ec);
    }

    // ---- stepping ---------------------------------------------------------------------------------------
    long advance(long steps, real until_time) override {
        if (!failure.empty()) throw RunError("the run failed before: " + failure);
        if (in_advance_) throw std::logic_error("Simulation::advance called from its own step callback");
        struct Guard {
            bool& flag;
            ~Guard() { flag = false; }
        } guard{in_advance_ = true};
        interrupted = false;
        const auto start = std::chrono::steady_clock::now();
        if (!started_) started_ = true, last_report_ = start;
        advance_start_ = start;
        const long done_before = done_;
        const bool to_time = std::isfinite(until_time);
        try {
            for (long s = 0; s < steps && !finished(); ++s) {
                if (to_time && world_.time() >= until_time - 1e-6 * world_.time_step()) break;
                if (stop_flag.exchange(false) || (stop_poll && stop_poll())) {
                    interrupted = true;
                    if (checkpoint_every_ > 0) {
                        loop_.steps_done = done_;
                        save_checkpoint();
                        checkpointed_ = true;
                    }
                    break;
                }
                one_step();
                if (on_step) on_step(*owner);
            }
        } catch (const RunError& e) {
            failure = e.what();
            wall_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            throw;
        }
        wall_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return done_ - done_before;
    }

    bool finished() const override {
        return stopped_by_rule_ || (by_time_ ? time_reached() : done_ >= total_steps_);
    }
    long steps_total_estimate() const override { return by_time_ ? steps_left_estimate(done_) : total_steps_; }

    // ---- the final outputs ------------------------------------------------------------------------------
    nlohmann::json finish() override {
        const bool files = !options.out_dir.empty();
        if (files) {
            history_->flush();
            if (restarted_) merge_history(history_path_, kept_history_, part_path_);
            write_particles_csv(dir_ + "particles.csv", world_);
            write_broken_bonds_csv(dir_ + "broken_bonds.csv", world_);
        }
        nlohmann::json s = summary();
        if (files) {
            if (experiment_) experiment_->write_files(world_, options.out_dir);
            write_output(dir_ + "summary.json", s.dump(2) + '\n');
        }
        return s;
    }

    nlohmann::json summary() const override {
        const World<D>& world = world_;
        const double first_step_seconds = done_ > done_at_start_ ? first_step_seconds_ : 0.0;
        const double later_steps_seconds = done_ > done_at_start_ ? wall_seconds_ - first_step_seconds_ : 0.0;
        nlohmann::json s;
        s["rockdem_version"] = ROCKDEM_VERSION;
        s["scenario"] = sc.name;
        s["scenario_file"] = sc.file;
        s["dimension"] = D;
        s["units"] = D == 2 ? "SI; 2D: forces, stiffnesses, strengths and energies per metre of thickness" : "SI";
        if constexpr (D == 2) s["thickness"] = world.settings.thickness;
        s["particles"] = world.particles.size();
        s["steps"] = world.step_count();
        s["time"] = world.time();
        s["time_step"] = world.time_step();
        s["time_step_mode"] = world.settings.auto_time_step ? "auto" : "fixed";
        s["critical_time_step_estimate"] = world.critical_time_step();
        s["bonds_initial"] = bonds_initial_;
        s["bonds_intact"] = world.intact_bond_count();
        s["bonds_broken"] = world.broken_bond_count();
        s["contacts"] = world.touching_contact_count();
        s["kinetic_energy"] = world.kinetic_energy();
        s["elastic_energy"] = world.elastic_energy();
        s["neighbour_rebuilds"] = world.neighbour_rebuilds();
        s["renumberings"] = world.renumber_count();  // along the space-filling curve, at load and during the run
        s["wall_seconds"] = wall_seconds_;
        if (world.settings.confining_pressure != 0) s["confining_search_seconds"] = world.confining_search_seconds();  // within wall_seconds
        s["threads"] = thread_count();
        s["omp_wait_policy"] = wait_policy();
        // The instruction set of the 3D pair loop's lanes (the same bits whichever), and how much of the list they took.
        if constexpr (D == 3) {
            s["simd_lanes"] = simd_lanes_name(simd_lanes());
            s["pair_lane_groups"] = world.pair_lane_groups();
            s["pair_lane_groups_handed_back"] = world.pair_lane_groups_handed_back();
        } else {
            s["simd_lanes"] = "scalar";
        }
        s["particle_steps_per_second"] = wall_seconds_ > 0 ? double(world.particles.size()) * double(done_ - done_at_start_) / wall_seconds_ : 0.0;
        // The stepping without this run's first step (which builds the neighbour list): what bench/peers times.
        s["wall_seconds_first_step"] = first_step_seconds;
        s["particle_steps_per_second_after_first_step"] =
            later_steps_seconds > 0 ? double(world.particles.size()) * double(done_ - done_at_start_ - 1) / later_steps_seconds : 0.0;
        nlohmann::json walls = nlohmann::json::array();
        for (std::size_t w = 0; w < world.walls.size(); ++w) {
            const auto& wall = world.walls[w];
            walls.push_back({{"name", wall.name},
                             {"force", vec_json<D>(wall.force)},
                             {"peak_force_magnitude", loop_.peak_force[w]},
                             {"displacement", vec_json<D>(wall.displacement)},
                             {"work", wall.work}});
        }
        s["walls"] = walls;
        s["type"] = sc.type;
        s["inputs"] = sc.inputs;
        if (!sc.specimen.is_null()) s["specimen"] = sc.specimen;
        if (!sc.bond_strengths.is_null()) s["bond_strengths"] = sc.bond_strengths;
        if (experiment_) {
            s["results"] = experiment_->results(world);
            s["result_table"] = experiment_->result_table(world);
        }
        s["notices"] = world.notices;
        if (restarted_) s["restarted_from"] = {{"file", options.restart_file}, {"step", done_at_start_}};
        if (checkpointed_) s["checkpoint"] = {{"file", checkpoint_path_}, {"step", loop_.steps_done}, {"every", checkpoint_every_}};
        s["status"] = !failure.empty() ? "failed" : interrupted ? "interrupted" : finished() ? "completed" : "stopped";
        if (!failure.empty()) s["error"] = failure;
        return s;
    }

    // ---- reading ----------------------------------------------------------------------------------------
    real time() const override { return world_.time(); }
    long step() const override { return world_.step_count(); }
    real time_step() const override { return world_.time_step(); }

    int components(ParticleField f) const override {
        switch (f) {
            case ParticleField::AngularVelocity:
            case ParticleField::Torque: return D == 2 ? 1 : 3;
            case ParticleField::Radius:
            case ParticleField::Mass: return 1;
            default: return D;
        }
    }
    void copy_particle_values(ParticleField f, real* out) const override {
        const auto& p = world_.particles;
        const int c = components(f);
        auto put_vec = [&](const std::vector<Vec<D>>& a) {
            for (Index s = 0; s < p.size(); ++s)
                for (int k = 0; k < D; ++k) out[std::size_t(p.id[std::size_t(s)]) * std::size_t(c) + std::size_t(k)] = a[std::size_t(s)][k];
        };
        auto put_spin = [&](const std::vector<Spin<D>>& a) {
            for (Index s = 0; s < p.size(); ++s) {
                const std::size_t row = std::size_t(p.id[std::size_t(s)]) * std::size_t(c);
                if constexpr (D == 2)
                    out[row] = a[std::size_t(s)];
                else
                    for (int k = 0; k < 3; ++k) out[row + std::size_t(k)] = a[std::size_t(s)][k];
            }
        };
        auto put_scalar = [&](const std::vector<real>& a) {
            for (Index s = 0; s < p.size(); ++s) out[std::size_t(p.id[std::size_t(s)])] = a[std::size_t(s)];
        };
        switch (f) {
            case ParticleField::Position: put_vec(p.position); break;
            case ParticleField::Velocity: put_vec(p.velocity); break;
            case ParticleField::AngularVelocity: put_spin(p.angular_velocity); break;
            case ParticleField::Radius: put_scalar(p.radius); break;
            case ParticleField::Mass: put_scalar(p.mass); break;
            case ParticleField::Force: put_vec(p.force); break;
            case ParticleField::Torque: put_spin(p.torque); break;
            case ParticleField::InitialPosition: put_vec(p.initial_position); break;
            case ParticleField::Displacement:
                for (Index s = 0; s < p.size(); ++s)
                    for (int k = 0; k < D; ++k)
                        out[std::size_t(p.id[std::size_t(s)]) * D + std::size_t(k)] =
                            p.position[std::size_t(s)][k] - p.initial_position[std::size_t(s)][k];
                break;
        }
    }
    std::vector<Constraint> particle_constraints() const override {
        const auto& p = world_.particles;
        std::vector<Constraint> c(std::size_t(p.size()));
        for (Index s = 0; s < p.size(); ++s) c[std::size_t(p.id[std::size_t(s)])] = p.constraint[std::size_t(s)];
        return c;
    }

    PairTable pairs(PairSelection selection) const override {
        const auto& c = world_.contacts;
        const auto& id = world_.particles.id;
        PairTable t;
        for (std::size_t k = 0; k < c.size(); ++k) {
            if (selection == PairSelection::Touching && !c.touching(k)) continue;
            if (selection == PairSelection::IntactBonds && !c.bonded(k)) continue;
            t.id_i.push_back(id[std::size_t(c.i[k])]);
            t.id_j.push_back(id[std::size_t(c.j[k])]);
            t.bonded.push_back(c.bonded(k) ? 1 : 0);
            t.touching.push_back(c.touching(k) ? 1 : 0);
            t.normal_force.push_back(c.normal_force[k]);
            for (int d = 0; d < D; ++d) t.force.push_back(c.load[k].force[d]);
        }
        return t;
    }

    std::vector<WallState> walls() const override {
        std::vector<WallState> out;
        for (std::size_t w = 0; w < world_.walls.size(); ++w) {
            const auto& wall = world_.walls[w];
            WallState s;
            s.name = wall.name;
            s.velocity = padded<D>(wall.velocity);
            s.force = padded<D>(wall.force);
            if constexpr (D == 2)
                s.moment = padded(wall.moment);
            else
                s.moment = padded<3>(wall.moment);
            s.displacement = padded<D>(wall.displacement);
            s.work = wall.work;
            s.peak_force = loop_.peak_force[w];
            for (const auto& held : wall_velocity_) s.velocity_prescribed_by_script |= std::size_t(held.wall) == w;
            out.push_back(s);
        }
        return out;
    }

    std::vector<CrackRecord> crack_log() const override {
        std::vector<CrackRecord> out;
        out.reserve(world_.broken_bonds.size());
        const auto& id = world_.particles.id;
        for (const auto& b : world_.broken_bonds)
            out.push_back({b.time, b.step, id[std::size_t(b.i)], id[std::size_t(b.j)], padded<D>(b.point),
                           break_mode_name(b.mode), b.normal_force, b.shear_force});
        return out;
    }
    long intact_bond_count() const override { return world_.intact_bond_count(); }
    long broken_bond_count() const override { return world_.broken_bond_count(); }
    real kinetic_energy() const override { return world_.kinetic_energy(); }
    real elastic_energy() const override { return world_.elastic_energy(); }
    real critical_time_step() const override { return world_.critical_time_step(); }
    nlohmann::json results() const override { return experiment_ ? experiment_->results(world_) : nlohmann::json(); }
    std::string result_table() const override { return experiment_ ? experiment_->result_table(world_) : std::string(); }
    const std::vector<std::string>& notices() const override { return world_.notices; }
    const std::vector<Index>& id_of_slot() const override { return world_.particles.id; }
    long renumber_count() const override { return world_.renumber_count(); }

    // ---- edits ------------------------------------------------------------------------------------------
    void prescribe_wall_velocity(const std::string& name, const std::vector<real>* velocity) override {
        const Index w = wall_index(name);
        const std::string key = "walls." + name + ".velocity";
        auto held = std::find_if(wall_velocity_.begin(), wall_velocity_.end(), [&](const auto& e) { return e.wall == w; });
        if (!velocity) {  // back to the velocity it had before the script took it (the experiment's next step may set another)
            if (held != wall_velocity_.end()) world_.walls[std::size_t(w)].velocity = held->before, wall_velocity_.erase(held);
            return;
        }
        if (velocity->size() != std::size_t(D))
            throw InputError("", key, fmt::format("{} numbers given; a {}D velocity has {} (m/s)", velocity->size(), D, D));
        Vec<D> v;
        for (int k = 0; k < D; ++k) {
            v[k] = (*velocity)[std::size_t(k)];
            if (!std::isfinite(v[k])) throw InputError("", key, fmt::format("component {} is {}: must be finite (m/s)", k, v[k]));
        }
        if (held == wall_velocity_.end())
            wall_velocity_.push_back({w, v, world_.walls[std::size_t(w)].velocity});
        else
            held->velocity = v;
        world_.walls[std::size_t(w)].velocity = v;  // seen already by a reader before the next step
    }

    void set_constraint(const std::vector<Index>& ids, bool fixed) override {
        const auto& p = world_.particles;
        for (Index id : ids) {
            const std::string key = fmt::format("particles[{}].constraint", id);
            if (id < 0 || id >= p.size())
                throw InputError("", key, fmt::format("no particle {}: input ids are 0 to {}", id, p.size() - 1));
            if (p.constraint[std::size_t(slot_of_id[std::size_t(id)])] == Constraint::PrescribedVelocity)
                throw InputError("", key, "the particle moves at a prescribed velocity (the experiment's grip); only free, "
                                          "fixed or pinned particles can be fixed or freed");
        }
        std::vector<Constraint> before;
        for (Index id : ids) before.push_back(p.constraint[std::size_t(slot_of_id[std::size_t(id)])]);
        const auto velocities = p.velocity;
        const auto spins = p.angular_velocity;
        for (Index id : ids) world_.set_constraint(slot_of_id[std::size_t(id)], fixed ? Constraint::Fixed : Constraint::Free);
        try {
            world_.reset_time_step();  // the critical step depends on which particles are free
        } catch (const InputError&) {
            for (std::size_t k = 0; k < ids.size(); ++k) world_.set_constraint(slot_of_id[std::size_t(ids[k])], before[k]);
            world_.particles.velocity = velocities, world_.particles.angular_velocity = spins;
            throw;
        }
    }

    void set_interaction_parameter(const std::string& a, const std::string& b, const std::string& parameter,
                                   real value) override {
        const std::string key = fmt::format("interactions[{}, {}].{}", a, b, parameter);
        const Index ma = material_index(a, key), mb = material_index(b, key);
        if (!world_.interactions.get(ma, mb).defined)
            throw InputError("", key, fmt::format("materials '{}' and '{}' have no [[interactions]] entry", a, b));
        // The pair's model's parameters that a script may change, with their ranges (contact/contact_models.hpp).
        with_contact_model(world_.interactions.get(ma, mb).model, [&](auto model) {
            using M = decltype(model);
            const ModelParameter<typename M::Parameters>* e = nullptr;
            std::string names;
            for (const auto& q : M::parameters) {
                if (!q.editable) continue;
                if (parameter == q.key) e = &q;
                names += (names.empty() ? "" : ", ") + std::string(q.key);
            }
            if (!e) throw InputError("", key, fmt::format("not an editable parameter of model \"{}\" (editable: {})", M::name, names));
            if (!std::isfinite(value) || !e->contains(value))
                throw InputError("", key, fmt::format("{} is outside {}{:g}, {:g}{}", value, e->min_open ? "(" : "[", e->min, e->max,
                                                      e->max_open ? ")" : "]"));
            const int pair = world_.interactions.pair_index(ma, mb);
            const typename M::Parameters before = world_.interactions.template parameters<M>(pair);
            typename M::Parameters changed = before;
            changed.*(e->member) = e->to_member == 1 ? value : value * e->to_member;
            world_.interactions.template set_model<M>(ma, mb, changed);
            if (!e->stiffness) return;
            try {
                world_.reset_time_step();  // Eqs. (10)-(11) with the new stiffness
            } catch (const InputError& err) {
                world_.interactions.template set_model<M>(ma, mb, before);
                throw InputError("", key, std::string(err.what()));
            }
        });
    }

    void set_material_parameter(const std::string& material, const std::string& parameter, real value) override {
        const std::string key = fmt::format("materials.{}.{}", material, parameter);
        const Index m = material_index(material, key);
        real Material::*field = parameter == "translational_damping" ? &Material::translational_damping
                                : parameter == "rotational_damping"  ? &Material::rotational_damping
                                                                     : nullptr;
        if (!field)
            throw InputError("", key, "not an editable parameter (editable: translational_damping, rotational_damping; the "
                                      "density is not: masses and the time step follow from it)");
        if (!(value >= 0 && value < 1)) throw InputError("", key, fmt::format("{} is outside [0, 1)", value));
        world_.materials[std::size_t(m)].*field = value;
    }

private:
    /// One step of the run loop with its observers (the file's header has the order).
    void one_step() {
        if (experiment_) experiment_->before_step(world_);
        for (const auto& held : wall_velocity_) world_.walls[std::size_t(held.wall)].velocity = held.velocity;
        world_.step();
        if (world_.renumber_count() != renumbers_seen_) {  // the step renumbered the particles
            renumbers_seen_ = world_.renumber_count();
            if (experiment_) experiment_->renumber(world_.renumbering());
            monitor_.find_kinematic(world_);
            slot_of_id = world_.index_of_id();
            if (on_renumber) on_renumber(world_.renumbering());
        }
        if (experiment_) experiment_->after_step(world_);
        for (std::size_t w = 0; w < world_.walls.size(); ++w)
            loop_.peak_force[w] = std::max(loop_.peak_force[w], norm(world_.walls[w].force));
        monitor_.after_step(world_, loop_);
        const bool stop = experiment_ && experiment_->finished();
        const bool last_step = by_time_ ? time_reached() : done_ + 1 == total_steps_;
        if (history_ && (world_.step_count() % sc.control.output_interval == 0 || last_step || stop))
            history_->write_row(world_, experiment_ ? experiment_->history_values() : std::vector<real>{});
        if (vtk_ && world_.step_count() % sc.control.vtk_interval == 0) write_vtk_frame();
        while (snapshots_ && next_snapshot_ < sc.control.snapshot_times.size() &&
               world_.time() >= sc.control.snapshot_times[next_snapshot_]) {
            write_particle_snapshot<D>(fmt::format("{}snapshot_{:03d}.png", dir_, next_snapshot_), world_, snapshot_colouring_,
                                       fmt::format("{}: t = {:.4g} ms", sc.name, world_.time() * 1e3));
            ++next_snapshot_;
        }
        if (checkpoint_every_ > 0 && world_.step_count() % checkpoint_every_ == 0) {
            loop_.steps_done = done_ + 1;
            save_checkpoint();
            checkpointed_ = true;
        }
        if (done_ == done_at_start_)
            first_step_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - advance_start_).count();
        ++done_;
        if (stop) stopped_by_rule_ = true;
        if (progress && ((done_ - 1) & 63) == 0) {
            const auto now = std::chrono::steady_clock::now();
            if (now - last_report_ > std::chrono::milliseconds(500)) {
                progress(world_.time(), done_, steps_total_estimate());
                last_report_ = now;
            }
        }
    }

    /// A ParaView frame, with the tool's wear depth as cell data when it wears.
    void write_vtk_frame() {
        vtk_->write_frame(world_, experiment_ ? experiment_->wall_wear_depth(world_) : std::vector<real>{});
    }

    void save_checkpoint() {
        write_checkpoint<D>(checkpoint_path_, world_, experiment_, *setup_, loop_);
        if (restarted_) {
            history_->flush();
            merge_history(history_path_, kept_history_, part_path_);
        }
    }

    long steps_left_estimate(long done_so_far) const {
        return done_so_far + std::max(0L, long(std::ceil((duration_ - world_.time()) / world_.time_step() - 1e-9)));
    }
    // (1e-6 dt: far below a step, far above the rounding of the sum of the steps)
    bool time_reached() const { return world_.time() >= duration_ - 1e-6 * world_.time_step(); }

    Index wall_index(const std::string& name) const {
        std::string names;
        for (std::size_t w = 0; w < world_.walls.size(); ++w) {
            if (world_.walls[w].name == name) return Index(w);
            names += (names.empty() ? "" : ", ") + world_.walls[w].name;
        }
        throw InputError("", "walls." + name, "no wall of this name (walls: " + (names.empty() ? "none" : names) + ")");
    }
    Index material_index(const std::string& name, const std::string& key) const {
        const Index m = world_.find_material(name);
        if (m >= 0) return m;
        std::string names;
        for (const auto& mat : world_.materials) names += (names.empty() ? "" : ", ") + mat.name;
        throw InputError("", key, "no material '" + name + "' (materials: " + names + ")");
    }

    World<D>& world_;
    Experiment<D>* experiment_;
    StabilityMonitor<D> monitor_;
    RunLoopState loop_;
    std::string dir_, checkpoint_path_, history_path_, part_path_, kept_history_;
    real duration_ = 0;
    bool by_time_ = false, restarted_ = false, checkpointed_ = false, stopped_by_rule_ = false;
    bool snapshots_ = false, started_ = false, in_advance_ = false;
    long total_steps_ = 0, bonds_initial_ = 0, checkpoint_every_ = 0, done_ = 0, done_at_start_ = 0, renumbers_seen_ = 0;
    std::optional<CheckpointSetup> setup_;
    std::unique_ptr<HistoryWriter<D>> history_;
    std::unique_ptr<VtkSeries<D>> vtk_;
    std::size_t next_snapshot_ = 0;
    Colouring snapshot_colouring_ = Colouring::IntactBondFraction;
    /// The walls whose velocity a script prescribes: the wall, its velocity, and the one it had before.
    struct HeldWall {
        Index wall;
        Vec<D> velocity, before;
    };
    std::vector<HeldWall> wall_velocity_;
    // Wall time of the stepping: all advances together, and the end of this run's first step.
    double wall_seconds_ = 0;
    double first_step_seconds_ = 0;
    std::chrono::steady_clock::time_point last_report_, advance_start_;
};

}  // namespace

// ======================================================================================================
// Simulation
// ======================================================================================================

Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) { impl_->owner = this; }

Simulation::Simulation(Scenario scenario, const SimulationOptions& options) {
    if (!options.overrides.empty())
        throw InputError(scenario.file, "overrides", "a scenario already read takes no overrides (they apply while reading)");
    check_run_length(scenario);
    if (options.threads > 0)
        set_thread_count(options.threads);
    else if (scenario.control.threads > 0)
        set_thread_count(scenario.control.threads);
    if (scenario.dimension == 2)
        impl_ = std::make_unique<Runner<2>>(std::move(scenario), options);
    else
        impl_ = std::make_unique<Runner<3>>(std::move(scenario), options);
    impl_->owner = this;
}

namespace {
SimulationOptions without_overrides(SimulationOptions o) {
    o.overrides.clear();
    return o;
}
}  // namespace

Simulation Simulation::from_file(const std::string& path, const SimulationOptions& options) {
    return Simulation(load_scenario_file(path, options.overrides), without_overrides(options));
}

Simulation Simulation::from_builtin(const std::string& name, const SimulationOptions& options) {
    const BuiltinScenario* b = find_builtin_scenario(name);
    if (!b) {
        std::string names;
        for (const auto& bi : builtin_scenarios()) names += (names.empty() ? "" : ", ") + bi.name;
        throw InputError(name, "", "there is no built-in scenario of this name (built-ins: " + names + ")");
    }
    return Simulation(read_scenario(b->text, b->name, options.overrides), without_overrides(options));
}

Simulation Simulation::from_text(const std::string& toml_text, const std::string& name, const SimulationOptions& options) {
    return Simulation(read_scenario(toml_text, name, options.overrides), without_overrides(options));
}

Simulation Simulation::from_name_or_file(const std::string& name_or_path, const SimulationOptions& options) {
    return Simulation(load_scenario_by_name(name_or_path, options.overrides), without_overrides(options));
}

const BuiltinScenario* builtin_unless_file(const std::string& name_or_path) {
    const auto* builtin = find_builtin_scenario(name_or_path);
    if (builtin && std::ifstream(name_or_path)) builtin = nullptr;  // a file of that name comes first
    if (!builtin && !std::ifstream(name_or_path)) {
        std::string names;
        for (const auto& bi : builtin_scenarios()) names += (names.empty() ? "" : ", ") + bi.name;
        throw InputError(name_or_path, "",
                         "cannot open the scenario file, and there is no built-in scenario of this name (built-ins: " + names + ")");
    }
    return builtin;
}

Scenario load_scenario_by_name(const std::string& name_or_path, const std::vector<std::string>& overrides) {
    const auto* builtin = builtin_unless_file(name_or_path);
    return builtin ? read_scenario(builtin->text, builtin->name, overrides) : load_scenario_file(name_or_path, overrides);
}

Simulation::Simulation(Simulation&& o) noexcept : impl_(std::move(o.impl_)) {
    if (impl_) impl_->owner = this;
}
Simulation& Simulation::operator=(Simulation&& o) noexcept {
    impl_ = std::move(o.impl_);
    if (impl_) impl_->owner = this;
    return *this;
}
Simulation::~Simulation() = default;

long Simulation::advance(long steps) {
    if (steps < 0) throw InputError("", "steps", fmt::format("{} steps: advance needs a count >= 0", steps));
    return steps > 0 ? impl_->advance(steps, std::numeric_limits<real>::infinity()) : 0;
}
long Simulation::advance_to(real time) {
    if (!std::isfinite(time)) throw InputError("", "time", fmt::format("{} s: advance_to needs a finite time", time));
    return impl_->advance(std::numeric_limits<long>::max(), time);
}
long Simulation::run() { return impl_->advance(std::numeric_limits<long>::max(), std::numeric_limits<real>::infinity()); }
bool Simulation::finished() const { return impl_->finished(); }
bool Simulation::interrupted() const { return impl_->interrupted; }
bool Simulation::failed() const { return !impl_->failure.empty(); }
const std::string& Simulation::failure() const { return impl_->failure; }
real Simulation::time() const { return impl_->time(); }
long Simulation::step() const { return impl_->step(); }
real Simulation::time_step() const { return impl_->time_step(); }
long Simulation::steps_total_estimate() const { return impl_->steps_total_estimate(); }
nlohmann::json Simulation::finish() { return impl_->finish(); }
nlohmann::json Simulation::summary() const { return impl_->summary(); }

void Simulation::on_progress(std::function<void(real, long, long)> progress) { impl_->progress = std::move(progress); }
void Simulation::on_stop_request(std::function<bool()> poll) { impl_->stop_poll = std::move(poll); }
void Simulation::request_stop() { impl_->stop_flag = true; }
void Simulation::on_step(std::function<void(Simulation&)> callback) { impl_->on_step = std::move(callback); }
void Simulation::on_renumber(std::function<void(const std::vector<Index>&)> callback) { impl_->on_renumber = std::move(callback); }

int Simulation::dimension() const { return impl_->sc.dimension; }
const std::string& Simulation::name() const { return impl_->sc.name; }
const std::string& Simulation::type() const { return impl_->sc.type; }
Index Simulation::particle_count() const { return Index(impl_->slot_of_id.size()); }
int Simulation::components(ParticleField field) const { return impl_->components(field); }
std::vector<real> Simulation::particle_values(ParticleField field) const {
    std::vector<real> v(std::size_t(particle_count()) * std::size_t(components(field)));
    impl_->copy_particle_values(field, v.data());
    return v;
}
void Simulation::copy_particle_values(ParticleField field, real* out) const { impl_->copy_particle_values(field, out); }
std::vector<Constraint> Simulation::particle_constraints() const { return impl_->particle_constraints(); }
std::vector<std::uint8_t> Simulation::particle_fixed() const {
    const auto c = particle_constraints();
    std::vector<std::uint8_t> f(c.size());
    for (std::size_t k = 0; k < c.size(); ++k) f[k] = c[k] == Constraint::Fixed ? 1 : 0;
    return f;
}
PairTable Simulation::pairs(PairSelection selection) const { return impl_->pairs(selection); }
std::vector<WallState> Simulation::walls() const { return impl_->walls(); }
WallState Simulation::wall(const std::string& name) const {
    std::string names;
    for (auto& w : walls()) {
        if (w.name == name) return w;
        names += (names.empty() ? "" : ", ") + w.name;
    }
    throw InputError("", "walls." + name, "no wall of this name (walls: " + (names.empty() ? "none" : names) + ")");
}
std::vector<CrackRecord> Simulation::crack_log() const { return impl_->crack_log(); }
long Simulation::intact_bond_count() const { return impl_->intact_bond_count(); }
long Simulation::broken_bond_count() const { return impl_->broken_bond_count(); }
real Simulation::kinetic_energy() const { return impl_->kinetic_energy(); }
real Simulation::elastic_energy() const { return impl_->elastic_energy(); }
real Simulation::critical_time_step() const { return impl_->critical_time_step(); }
nlohmann::json Simulation::results() const { return impl_->results(); }
std::string Simulation::result_table() const { return impl_->result_table(); }
const std::vector<std::string>& Simulation::notices() const { return impl_->notices(); }
const std::vector<Index>& Simulation::id_of_slot() const { return impl_->id_of_slot(); }
const std::vector<Index>& Simulation::slot_of_id() const { return impl_->slot_of_id; }
long Simulation::renumber_count() const { return impl_->renumber_count(); }
const World<2>& Simulation::world2() const {
    if (dimension() != 2) throw std::logic_error("world2() of a 3D simulation");
    return *std::get<std::unique_ptr<World<2>>>(impl_->sc.world);
}
const World<3>& Simulation::world3() const {
    if (dimension() != 3) throw std::logic_error("world3() of a 2D simulation");
    return *std::get<std::unique_ptr<World<3>>>(impl_->sc.world);
}
const Scenario& Simulation::scenario() const { return impl_->sc; }
Scenario Simulation::release_scenario() { return std::move(impl_->sc); }

void Simulation::prescribe_wall_velocity(const std::string& wall, const std::vector<real>& velocity) {
    impl_->prescribe_wall_velocity(wall, &velocity);
}
void Simulation::release_wall_velocity(const std::string& wall) { impl_->prescribe_wall_velocity(wall, nullptr); }
void Simulation::fix_particles(const std::vector<Index>& ids) { impl_->set_constraint(ids, true); }
void Simulation::free_particles(const std::vector<Index>& ids) { impl_->set_constraint(ids, false); }
void Simulation::set_interaction_parameter(const std::string& a, const std::string& b, const std::string& parameter,
                                           real value) {
    impl_->set_interaction_parameter(a, b, parameter, value);
}
void Simulation::set_material_parameter(const std::string& material, const std::string& parameter, real value) {
    impl_->set_material_parameter(material, parameter, value);
}

}  // namespace rockdem
