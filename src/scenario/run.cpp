#include "scenario/run.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/threads.hpp"
#include "io/output.hpp"

namespace rockdem {

namespace {

template <int D>
nlohmann::json vec_json(const Vec<D>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (int k = 0; k < D; ++k) a.push_back(v[k]);
    return a;
}

template <int D>
nlohmann::json run_world(Scenario& sc, World<D>& world, Experiment<D>* experiment, const RunOptions& opt) {
    namespace fs = std::filesystem;
    fs::create_directories(opt.out_dir);
    const std::string dir = opt.out_dir + "/";

    real duration = sc.control.duration;
    if (sc.control.steps < 0 && duration < 0) duration = experiment ? experiment->time_limit(world) : 0.0;
    const long total_steps = sc.control.steps >= 0 ? sc.control.steps : long(std::ceil(duration / world.time_step() - 1e-9));
    const long bonds_initial = world.intact_bond_count();
    write_specimen_csv(dir + "specimen.csv", world);
    HistoryWriter<D> history(dir + "history.csv", world,
                             experiment ? experiment->history_columns() : std::vector<std::string>{});
    auto write_history_row = [&] { history.write_row(world, experiment ? experiment->history_values() : std::vector<real>{}); };
    std::vector<real> peak_force(world.walls.size(), 0.0);

    const auto start = std::chrono::steady_clock::now();
    auto last_report = start;
    std::string failure;
    bool interrupted = false;
    long done = 0;
    try {
        for (; done < total_steps; ++done) {
            if (opt.stop_requested && opt.stop_requested()) {
                interrupted = true;
                break;
            }
            if (experiment) experiment->before_step(world);
            world.step();
            if (experiment) experiment->after_step(world);
            for (std::size_t w = 0; w < world.walls.size(); ++w)
                peak_force[w] = std::max(peak_force[w], norm(world.walls[w].force));
            const bool stop = experiment && experiment->finished();
            if (world.step_count() % sc.control.output_interval == 0 || done + 1 == total_steps || stop) write_history_row();
            if (stop) {
                ++done;
                break;
            }
            if (opt.progress && (done & 63) == 0) {
                const auto now = std::chrono::steady_clock::now();
                if (now - last_report > std::chrono::milliseconds(500)) {
                    opt.progress(world.time(), done + 1, total_steps);
                    last_report = now;
                }
            }
        }
    } catch (const RunError& e) {
        failure = e.what();
    }
    const double wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    history.flush();
    write_particles_csv(dir + "particles.csv", world);
    write_broken_bonds_csv(dir + "broken_bonds.csv", world);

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
    s["bonds_initial"] = bonds_initial;
    s["bonds_intact"] = world.intact_bond_count();
    s["bonds_broken"] = world.broken_bond_count();
    s["contacts"] = world.touching_contact_count();
    s["kinetic_energy"] = world.kinetic_energy();
    s["elastic_energy"] = world.elastic_energy();
    s["neighbour_rebuilds"] = world.neighbour_rebuilds();
    s["wall_seconds"] = wall_seconds;
    s["threads"] = thread_count();
    s["particle_steps_per_second"] = wall_seconds > 0 ? double(world.particles.size()) * double(done) / wall_seconds : 0.0;
    nlohmann::json walls = nlohmann::json::array();
    for (std::size_t w = 0; w < world.walls.size(); ++w) {
        const auto& wall = world.walls[w];
        walls.push_back({{"name", wall.name},
                         {"force", vec_json<D>(wall.force)},
                         {"peak_force_magnitude", peak_force[w]},
                         {"displacement", vec_json<D>(wall.displacement)},
                         {"work", wall.work}});
    }
    s["walls"] = walls;
    s["type"] = sc.type;
    if (!sc.specimen.is_null()) s["specimen"] = sc.specimen;
    if (experiment) {
        s["results"] = experiment->results(world);
        s["result_table"] = experiment->result_table(world);
        experiment->write_files(world, opt.out_dir);
    }
    s["notices"] = world.notices;
    s["status"] = !failure.empty() ? "failed" : interrupted ? "interrupted" : "completed";
    if (!failure.empty()) s["error"] = failure;
    std::ofstream(dir + "summary.json") << s.dump(2) << '\n';
    if (!failure.empty()) throw RunError(failure + " (outputs so far are in " + opt.out_dir + ")");
    return s;
}

}  // namespace

nlohmann::json run_scenario(Scenario& scenario, const RunOptions& options) {
    if (scenario.control.threads > 0) set_thread_count(scenario.control.threads);
    if (scenario.dimension == 2)
        return run_world(scenario, *std::get<std::unique_ptr<World<2>>>(scenario.world),
                         std::get<std::unique_ptr<Experiment<2>>>(scenario.experiment).get(), options);
    return run_world(scenario, *std::get<std::unique_ptr<World<3>>>(scenario.world),
                     std::get<std::unique_ptr<Experiment<3>>>(scenario.experiment).get(), options);
}

}  // namespace rockdem
