// rockdem: the command line. Errors become exit codes here only: 2 for bad input, 1 for a failed run
// (3: `rockdem calibrate` did not reach its targets).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "analysis/analytical.hpp"
#include "core/error.hpp"
#include "core/threads.hpp"
#include "io/input_file.hpp"
#include "io/output.hpp"
#include "scenario/scenario_file.hpp"
#include "scenario/builtin.hpp"
#include "scenario/simulation.hpp"
#include "scenario/calibration.hpp"
#include "scenario/run.hpp"
#include "scenario/strength_envelope.hpp"
#include "scenario/sweep.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_interrupt(int) { g_stop = true; }

/// Progress of a long run on stderr: a bar redrawn in place on a terminal, a plain line every 5 s otherwise.
class ProgressReporter {
public:
    explicit ProgressReporter(bool terminal) : terminal_(terminal), start_(std::chrono::steady_clock::now()) {}
    void operator()(double t, long done, long total) {
        const auto now = std::chrono::steady_clock::now();
        const double elapsed = std::chrono::duration<double>(now - start_).count();
        if (!terminal_ && elapsed - last_ < 5.0) return;
        last_ = elapsed;
        const double fraction = total > 0 ? double(done) / double(total) : 0.0;
        const double rate = elapsed > 0 ? double(done) / elapsed : 0.0;
        const double eta = rate > 0 ? double(total - done) / rate : 0.0;
        const std::string text = fmt::format("{:5.1f}%  t = {:.4g} s  step {}/{}  {:.0f} steps/s  ETA {:.0f} s", 100 * fraction, t,
                                             done, total, rate, eta);
        if (terminal_) {
            const int width = 30, filled = int(fraction * width);
            std::fprintf(stderr, "\r[%s%s] %s   ", std::string(std::size_t(filled), '=').c_str(),
                         std::string(std::size_t(width - filled), ' ').c_str(), text.c_str());
        } else {
            std::fprintf(stderr, "%s\n", text.c_str());
        }
        std::fflush(stderr);
        drew_ = true;
    }
    ~ProgressReporter() = default;
    bool terminal() const { return terminal_; }

private:
    bool terminal_;
    std::chrono::steady_clock::time_point start_;
    double last_ = -1e9;
    bool drew_ = false;
};
}  // namespace

int main(int argc, char** argv) {
    rockdem::apply_default_wait_policy(argc, argv);  // on a busy machine: starts again, once, with OMP_WAIT_POLICY=passive
    CLI::App app{"rockdem: discrete element simulation of rock cutting (bonded discs in 2D, spheres in 3D)"};
    app.set_version_flag("--version", std::string("rockdem ") + ROCKDEM_VERSION);
    app.require_subcommand(1);

    auto* run = app.add_subcommand("run", "Run a scenario file and write its outputs");
    std::string scenario_path, out_dir;
    std::vector<std::string> overrides;
    bool quiet = false;
    run->add_option("scenario", scenario_path,
                    "Scenario file (TOML) or built-in scenario name (see `rockdem list`); default: paper-cutting");
    int threads = 0;
    run->add_option("--threads", threads, "OpenMP threads (default: all cores; results are identical for any count)")
        ->check(CLI::Range(1, 1024));

    auto* sweep = app.add_subcommand("sweep", "Run a scenario over lists of values (e.g. rake angles and depths of cut) and tabulate the results");
    std::string sweep_scenario = "paper-cutting", sweep_out = "runs/sweep";
    std::vector<std::string> sweep_vary, sweep_set;
    bool sweep_quiet = false;
    sweep->add_option("scenario", sweep_scenario, "Scenario file or built-in name (default paper-cutting)");
    sweep->add_option("--vary", sweep_vary, "section.key=v1,v2,... (repeatable: the Cartesian product is run)")->required();
    sweep->add_option("--set", sweep_set, "Override a key in every run: section.key=value");
    sweep->add_option("--out", sweep_out, "Output folder (default runs/sweep): run_NNN/ per run, sweep.csv, sweep.json");
    sweep->add_flag("--quiet", sweep_quiet, "No progress output");

    // rockdem strength-envelope: a confined test at several confining pressures, fitted (scenario/strength_envelope.hpp).
    auto* envelope = app.add_subcommand("strength-envelope", "Run a biaxial (2D) or triaxial (3D) scenario at several confining pressures and fit Mohr-Coulomb (phi, c) and Hoek-Brown (m_i)");
    std::string env_scenario, env_confinements, env_out = "runs/strength_envelope";
    std::vector<std::string> env_set;
    bool env_quiet = false;
    envelope->add_option("scenario", env_scenario, "Scenario file or built-in name, of scenario.type biaxial or triaxial (or made so by --set)")->required();
    envelope->add_option("--confinements", env_confinements, "confining pressures sigma_3 [Pa], comma-separated, e.g. 0,5e6,10e6,20e6")->required();
    envelope->add_option("--set", env_set, "Override a key in every run: section.key=value");
    envelope->add_option("--out", env_out, "Output folder (default runs/strength_envelope): run_NNN/, envelope.csv, envelope.json, envelope.png");
    envelope->add_flag("--quiet", env_quiet, "No progress output");

    auto* list = app.add_subcommand("list", "List the built-in scenarios");
    auto* show = app.add_subcommand("show", "Print a built-in scenario as a scenario file");
    std::string show_name;
    show->add_option("name", show_name, "Built-in scenario name")->required();
    run->add_option("--out", out_dir, "Output folder (default runs/<scenario name>)");
    run->add_option("--set", overrides, "Override a key: section.key=value (TOML value), repeatable");
    run->add_flag("--quiet", quiet, "No progress output");
    long checkpoint_every = -1;
    std::string restart_file;
    long stop_after_steps = -1;
    run->add_option("--stop-after-steps", stop_after_steps,
                    "Stop after N steps, writing the outputs as at the end (summary.json status \"stopped\"): a quick check")
        ->check(CLI::NonNegativeNumber);
    run->add_option("--checkpoint-every", checkpoint_every,
                    "Write the full state to OUT/checkpoint.bin every N steps (default: simulation.checkpoint_interval; 0: never)")
        ->check(CLI::NonNegativeNumber);
    run->add_option("--restart", restart_file,
                    "Continue from a checkpoint written by --checkpoint-every for the same scenario (default --out: the "
                    "checkpoint's folder)");

    // rockdem formula evans|nishimatsu: the analytical cutting forces, Eqs. (1) and (2).
    auto* formula = app.add_subcommand("formula", "Analytical cutting force: Evans (1) or Nishimatsu (2), SI units, angles in degrees");
    formula->require_subcommand(1);
    bool as_json = false;
    double tensile = 0, compressive = 0, shear = 0, depth = 0, width = 1.0, rake = 0, phi_deg = -1, phi_rt_deg = -1,
           mu_rt = -1, n_factor = 1.0;
    std::string phi_from = "paper";
    auto* evans = formula->add_subcommand("evans", "Evans (1965): F_c = 2 sigma_t d w sin(theta)/(1 - sin(theta)), theta = (90 - alpha)/2");
    evans->add_option("--tensile-strength", tensile, "sigma_t [Pa]")->required()->check(CLI::PositiveNumber);
    auto* nishimatsu = formula->add_subcommand("nishimatsu", "Nishimatsu (1972): F = 2 tau_u d w cos(phi)/((n+1)(1 - sin(phi_rt + phi - alpha)))");
    nishimatsu->add_option("--shear-strength", shear, "tau_u [Pa] (default: from sigma_c and sigma_t, the paper's approximation)")->check(CLI::PositiveNumber);
    nishimatsu->add_option("--compressive-strength", compressive, "sigma_c [Pa]")->check(CLI::PositiveNumber);
    nishimatsu->add_option("--tensile-strength", tensile, "sigma_t [Pa]")->check(CLI::PositiveNumber);
    nishimatsu->add_option("--friction-angle", phi_deg, "phi, internal friction angle [deg] (default: derived, see --phi-from)")->check(CLI::Range(0.0, 89.0));
    nishimatsu->add_option("--phi-from", phi_from, "how to derive phi when not given: paper (arctan formula, 48.45 deg for the paper's rock) or mohr-coulomb")->check(CLI::IsMember({"paper", "mohr-coulomb"}));
    auto* phirt = nishimatsu->add_option("--rock-tool-friction-angle", phi_rt_deg, "phi_rt [deg]")->check(CLI::Range(0.0, 89.0));
    nishimatsu->add_option("--rock-tool-friction", mu_rt, "mu_rt: phi_rt = atan(mu_rt)")->check(CLI::NonNegativeNumber)->excludes(phirt);
    nishimatsu->add_option("--stress-distribution-factor", n_factor, "n (default 1)")->check(CLI::NonNegativeNumber);
    for (auto* f : {evans, nishimatsu}) {
        f->add_option("--depth", depth, "depth of cut d [m]")->required()->check(CLI::PositiveNumber);
        f->add_option("--width", width, "tool width w [m] (default 1: per metre)")->check(CLI::PositiveNumber);
        f->add_option("--rake", rake, "rake angle alpha [deg]")->required()->check(CLI::Range(-89.0, 89.0));
        f->add_flag("--json", as_json, "print a JSON object whose 'force' key holds the force [N]");
    }

    // rockdem calibrate: find the micro-parameters from macro targets by simulated lab tests (scenario/calibration.hpp).
    auto* calibrate = app.add_subcommand("calibrate", "Find the rock's micro-parameters (k_n, k_t/k_n, R_n, R_t/R_n; for the parallel bond also kb_n, kb_s, sigma_c and c) that give target E, sigma_c, sigma_t (and nu) in simulated lab tests");
    std::string cal_scenario, cal_out = "runs/calibration", cal_tensile = "direct";
    double cal_e = 0, cal_sc = 0, cal_st = 0, cal_nu = -2, cal_tol = 0.05;
    int cal_dim = 0, cal_iter = 10, cal_threads = 1;
    bool cal_quiet = false;
    calibrate->add_option("scenario", cal_scenario, "Starting scenario: a file with [specimen], [[materials]], [[interactions]] (default: built-in paper-compression in 2D, a 20 mm box of spheres in 3D)");
    calibrate->add_option("--youngs-modulus", cal_e, "target E [Pa]")->required()->check(CLI::PositiveNumber);
    calibrate->add_option("--compressive-strength", cal_sc, "target sigma_c [Pa]")->required()->check(CLI::PositiveNumber);
    calibrate->add_option("--tensile-strength", cal_st, "target sigma_t [Pa]")->required()->check(CLI::PositiveNumber);
    calibrate->add_option("--poisson-ratio", cal_nu, "target nu (optional; without it k_t/k_n keeps its starting value)")->check(CLI::Range(-0.99, 0.99));
    calibrate->add_option("--tensile-test", cal_tensile, "test giving sigma_t: direct (default, as the paper) or brazilian (2D)")->check(CLI::IsMember({"direct", "brazilian"}));
    std::string cal_seeds_text = "auto";
    calibrate->add_option("--seeds", cal_seeds_text, "specimen seeds the result is verified on: N in [1, 100], or auto (default): until the standard error of every target is below the tolerance (5-40 seeds)")
        ->check(CLI::Validator([](std::string& v) { return v == "auto" || CLI::Range(1, 100)(v).empty() ? std::string() : "'" + v + "' is neither auto nor an integer in [1, 100]"; }, "auto|1..100"));
    int cal_fit_seeds = 1;
    calibrate->add_option("--calibration-seeds", cal_fit_seeds, "specimens each iteration runs on, fitting their mean (default 1: the first seed)")->check(CLI::Range(1, 100));
    calibrate->add_option("--dimension", cal_dim, "2 or 3 (default: the scenario's; 2 without one)")->check(CLI::IsMember({2, 3}));
    calibrate->add_option("--tolerance", cal_tol, "relative tolerance on every target (default 0.05)")->check(CLI::Range(0.001, 0.5));
    calibrate->add_option("--max-iterations", cal_iter, "iterations before giving up (default 10)")->check(CLI::Range(1, 100));
    calibrate->add_option("--threads", cal_threads, "OpenMP threads of each simulated test (default 1)")->check(CLI::Range(1, 1024));
    calibrate->add_option("--out", cal_out, "Output folder: calibrated_rock.toml, calibration.json, trials/ (default runs/calibration)");
    calibrate->add_flag("--quiet", cal_quiet, "No line per trial");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }

    try {
        if (formula->parsed()) {
            nlohmann::json out;
            double force = 0;
            const double alpha = rockdem::degrees_to_radians(rake);
            if (evans->parsed()) {
                force = rockdem::evans_cutting_force(tensile, depth, width, alpha);
                out = {{"model", "evans"}, {"tensile_strength", tensile}};
            } else {
                double phi = 0;
                std::string phi_source = "given";
                if (phi_deg >= 0) {
                    phi = rockdem::degrees_to_radians(phi_deg);
                } else {
                    if (!(compressive > 0 && tensile > 0))
                        throw rockdem::InputError("formula nishimatsu", "--friction-angle",
                                                  "give phi, or sigma_c and sigma_t (--compressive-strength, --tensile-strength) to derive it");
                    phi = phi_from == "paper" ? rockdem::internal_friction_angle_paper(compressive, tensile)
                                              : rockdem::internal_friction_angle_mohr_coulomb(compressive, tensile);
                    phi_source = phi_from;
                }
                if (!(shear > 0)) {
                    if (!(compressive > 0 && tensile > 0))
                        throw rockdem::InputError("formula nishimatsu", "--shear-strength",
                                                  "give tau_u, or sigma_c and sigma_t to derive it");
                    shear = rockdem::shear_strength_from(compressive, tensile);
                }
                if (phi_rt_deg < 0 && mu_rt < 0)
                    throw rockdem::InputError("formula nishimatsu", "--rock-tool-friction",
                                              "give mu_rt (--rock-tool-friction) or phi_rt (--rock-tool-friction-angle)");
                const double phi_rt = phi_rt_deg >= 0 ? rockdem::degrees_to_radians(phi_rt_deg) : std::atan(mu_rt);
                force = rockdem::nishimatsu_cutting_force(shear, depth, width, alpha, phi, phi_rt, n_factor);
                out = {{"model", "nishimatsu"}, {"shear_strength", shear},
                       {"friction_angle_deg", rockdem::radians_to_degrees(phi)}, {"friction_angle_source", phi_source},
                       {"rock_tool_friction_angle_deg", rockdem::radians_to_degrees(phi_rt)},
                       {"stress_distribution_factor", n_factor}};
            }
            out["force"] = force;
            out["depth"] = depth;
            out["width"] = width;
            out["rake_angle_deg"] = rake;
            out["unit"] = "N";
            if (as_json)
                std::cout << out.dump(2) << '\n';
            else
                std::cout << fmt::format("{} cutting force: {:.6g} N ({:.4g} MN{})\n", out["model"].get<std::string>(), force,
                                         force / 1e6, width == 1.0 ? " per metre of tool width" : "");
            return 0;
        }
        // A scenario given by a file name or a built-in name: its text.
        auto scenario_text = [](const std::string& scenario) {
            if (const auto* b = rockdem::find_builtin_scenario(scenario); b && !std::ifstream(scenario)) return b->text;
            return rockdem::read_input_file(scenario, "scenario file", rockdem::kMaxTomlFileBytes);
        };
        if (envelope->parsed()) {
            const auto confinements = rockdem::parse_confinements(env_confinements);
            const auto j = rockdem::run_strength_envelope(scenario_text(env_scenario), env_scenario, confinements, env_set, env_out, env_quiet);
            const auto& mc = j["mohr_coulomb"];
            const auto& hb = j["hoek_brown"];
            for (const auto& p : j["points"])
                std::cout << fmt::format("  sigma_3 = {:8.4g} MPa: peak sigma_1 = {:8.4g} MPa, sigma_1 - sigma_3 = {:8.4g} MPa\n",
                                         p["confining_pressure"].get<double>() / 1e6, p["peak_stress"].get<double>() / 1e6,
                                         p["peak_deviatoric_stress"].get<double>() / 1e6);
            std::cout << fmt::format("Mohr-Coulomb: phi = {:.2f} deg, c = {:.4g} MPa (sigma_1 = {:.4g} MPa + {:.4g} sigma_3)\n",
                                     mc["friction_angle_deg"].is_number() ? mc["friction_angle_deg"].get<double>() : std::nan(""),
                                     mc["cohesion"].is_number() ? mc["cohesion"].get<double>() / 1e6 : std::nan(""),
                                     mc["intercept"].get<double>() / 1e6, mc["slope"].get<double>());
            std::cout << fmt::format("Hoek-Brown: m_i = {:.4g}, sigma_c = {:.4g} MPa ({}); {}/envelope.csv, envelope.json, envelope.png\n",
                                     hb["m_i"].get<double>(), hb["ucs"].get<double>() / 1e6, hb["ucs_source"].get<std::string>(), env_out);
            return 0;
        }
        if (sweep->parsed()) {
            const std::string name = sweep_scenario, text = scenario_text(sweep_scenario);
            std::vector<rockdem::SweepAxis> axes;
            for (const auto& v : sweep_vary) axes.push_back(rockdem::parse_sweep_axis(v));
            const auto table = rockdem::run_sweep(text, name, axes, sweep_set, sweep_out, sweep_quiet);
            std::cout << fmt::format("{} runs; table in {}/sweep.csv\n", table.size(), sweep_out);
            return 0;
        }
        if (calibrate->parsed()) {
            rockdem::CalibrationTargets targets;
            targets.youngs_modulus = cal_e;
            targets.compressive_strength = cal_sc;
            targets.tensile_strength = cal_st;
            if (cal_nu > -2) targets.poisson_ratio = cal_nu;
            rockdem::CalibrationOptions copt;
            if (!cal_scenario.empty()) {
                if (const auto* b = rockdem::find_builtin_scenario(cal_scenario); b && !std::ifstream(cal_scenario)) {
                    copt.scenario_text = b->text;
                } else {
                    copt.scenario_text = rockdem::read_input_file(cal_scenario, "scenario file", rockdem::kMaxTomlFileBytes);
                    copt.scenario_file = cal_scenario;
                }
            }
            copt.dimension = cal_dim;
            copt.seeds = cal_seeds_text == "auto" ? 0 : std::stoi(cal_seeds_text);
            copt.calibration_seeds = cal_fit_seeds;
            copt.tensile_test = cal_tensile == "brazilian" ? rockdem::TensileTestKind::Brazilian : rockdem::TensileTestKind::Direct;
            copt.tolerance = cal_tol;
            copt.max_iterations = cal_iter;
            copt.threads = cal_threads;
            copt.out_dir = cal_out;
            if (!cal_quiet) copt.log = [](const std::string& line) { std::cerr << line << std::endl; };
            const auto r = rockdem::calibrate(targets, copt);
            const auto& p = r.parameters;
            std::cout << fmt::format("calibration {}: {}\n", rockdem::status_name(r.status), r.message);
            std::cout << fmt::format("  {}\n", rockdem::micro_parameters_line(p, r.dimension));
            std::cout << fmt::format("  over {} seeds (mean +- standard error): E = {:.4g} +- {:.2g} GPa, nu = {:.3f} +- {:.3f}, sigma_c = {:.4g} +- {:.2g} MPa, sigma_t = {:.4g} +- {:.2g} MPa\n",
                                     r.per_seed.size(), r.mean.youngs_modulus / 1e9, r.standard_error.youngs_modulus / 1e9, r.mean.poisson_ratio,
                                     r.standard_error.poisson_ratio, r.mean.compressive_strength / 1e6, r.standard_error.compressive_strength / 1e6,
                                     r.mean.tensile_strength / 1e6, r.standard_error.tensile_strength / 1e6);
            std::cout << fmt::format("  {}\n", rockdem::seed_scatter_line(r, cal_tol));
            std::cout << fmt::format("  {} iterations, {} simulated tests, {:.0f} s; {}/calibrated_rock.toml, {}/calibration.json\n",
                                     r.iterations, r.simulated_tests, r.seconds, cal_out, cal_out);
            return r.status == rockdem::CalibrationStatus::Converged ? 0 : 3;
        }
        if (list->parsed()) {
            for (const auto& b : rockdem::builtin_scenarios()) std::cout << fmt::format("{:<20} {}\n", b.name, b.description);
            return 0;
        }
        if (show->parsed()) {
            const auto* b = rockdem::find_builtin_scenario(show_name);
            if (!b) throw rockdem::InputError("", show_name, "no built-in scenario of this name (see `rockdem list`)");
            std::cout << b->text;
            return 0;
        }
        if (run->parsed()) {
            if (scenario_path.empty()) scenario_path = "paper-cutting";
            const auto* builtin = rockdem::builtin_unless_file(scenario_path);  // nullptr: a file
            rockdem::RunOptions opt;
            opt.out_dir = out_dir.empty() ? "runs/" + std::filesystem::path(builtin ? builtin->name : scenario_path).stem().string() : out_dir;
            if (!restart_file.empty() && out_dir.empty()) {
                const std::string folder = std::filesystem::path(restart_file).parent_path().string();
                opt.out_dir = folder.empty() ? "." : folder;
            }
            rockdem::prepare_output_folder(opt.out_dir);  // before the specimen is built
            rockdem::Scenario sc = builtin ? rockdem::read_scenario(builtin->text, builtin->name, overrides)
                                           : rockdem::load_scenario_file(scenario_path, overrides);
            if (threads > 0) rockdem::set_thread_count(threads);
            opt.quiet = quiet;
            opt.checkpoint_every = checkpoint_every;
            opt.restart_file = restart_file;
            opt.stop_after_steps = stop_after_steps;
            std::signal(SIGINT, on_interrupt);
            opt.stop_requested = [] { return g_stop.load(); };
            if (!quiet) opt.progress = ProgressReporter(isatty(STDERR_FILENO) != 0);
            const auto summary = rockdem::run_scenario(sc, opt);
            if (!quiet && isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
            for (const auto& n : summary["notices"]) std::cerr << n.get<std::string>() << '\n';
            if (!quiet && summary.contains("result_table")) std::cout << summary["result_table"].get<std::string>();
            if (!quiet)
                std::cout << fmt::format("{}: {} particles, {} steps of {:.4g} s, {} bonds broken; outputs in {}\n",
                                         sc.name, summary["particles"].get<long>(), summary["steps"].get<long>(),
                                         summary["time_step"].get<double>(), summary["bonds_broken"].get<long>(),
                                         opt.out_dir);
            return summary["status"] == "interrupted" ? 130 : 0;
        }
    } catch (const rockdem::InputError& e) {
        std::cerr << "error: " << e.what() << '\n';
        return 2;
    } catch (const rockdem::RunError& e) {
        std::cerr << "run failed: " << e.what() << '\n';
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "run failed: " << e.what() << '\n';
        return 1;
    }
    return 0;
}
