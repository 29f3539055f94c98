// rockdem: the command line. Errors become exit codes here only: 2 for bad input, 1 for a failed run.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "core/error.hpp"
#include "io/scenario_file.hpp"
#include "scenario/run.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_interrupt(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"rockdem: discrete element simulation of rock cutting (bonded discs in 2D, spheres in 3D)"};
    app.set_version_flag("--version", std::string("rockdem ") + ROCKDEM_VERSION);
    app.require_subcommand(1);

    auto* run = app.add_subcommand("run", "Run a scenario file and write its outputs");
    std::string scenario_path, out_dir;
    std::vector<std::string> overrides;
    bool quiet = false;
    run->add_option("scenario", scenario_path, "Scenario file (TOML)")->required();
    run->add_option("--out", out_dir, "Output folder (default runs/<scenario name>)");
    run->add_option("--set", overrides, "Override a key: section.key=value (TOML value), repeatable");
    run->add_flag("--quiet", quiet, "No progress output");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }

    try {
        if (run->parsed()) {
            rockdem::Scenario sc = rockdem::load_scenario_file(scenario_path, overrides);
            rockdem::RunOptions opt;
            opt.out_dir = out_dir.empty() ? "runs/" + sc.name : out_dir;
            opt.quiet = quiet;
            std::signal(SIGINT, on_interrupt);
            opt.stop_requested = [] { return g_stop.load(); };
            if (!quiet)
                opt.progress = [](double t, long done, long total) {
                    std::fprintf(stderr, "t = %.6g s, step %ld of %ld (%.0f%%)\n", t, done, total,
                                 100.0 * double(done) / double(std::max(1L, total)));
                };
            const auto summary = rockdem::run_scenario(sc, opt);
            for (const auto& n : summary["notices"]) std::cerr << n.get<std::string>() << '\n';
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
