#include "scenario/calibration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/error.hpp"
#include "io/input_file.hpp"
#include "io/output.hpp"
#include "scenario/scenario_file.hpp"
#include "io/toml_text.hpp"
#include "scenario/builtin.hpp"
#include "scenario/run.hpp"

namespace rockdem {

namespace {

namespace fs = std::filesystem;

// Bounds of the ratios the iteration may use, and the largest change of one step.
constexpr real kStrengthRatioMin = 0.1, kStrengthRatioMax = 100.0;
constexpr real kStiffnessRatioMin = 0.02, kStiffnessRatioMax = 2.0;
const real kMaxStepU = std::log(4.0);  // R_t/R_n changes by at most x4 per iteration
const real kMaxStepW = std::log(2.0);  // k_t/k_n by at most x2
constexpr real kFlatSlope = 0.02;      // |d log Q / d log(R_t/R_n)| below this: the ratio does not respond

const char* kThreeDimensionalStart = R"(# rockdem calibration start, 3D: a 30 mm box of about 1900 spheres of radii 1-1.5 mm.
[simulation]
dimension = 3
time_step = "auto"
output_interval = 200

[scenario]
loading_speed = 0.05            # m/s each platen or grip

[[materials]]
name = "rock"
density = 2650.0
translational_damping = 0.2
rotational_damping = 0.2

[[interactions]]
materials = ["rock", "rock"]
normal_stiffness = 5e7          # k_n [N/m] (about 20 GPa x 2.5 mm)
shear_stiffness = 5e7           # k_t [N/m]
friction_coefficient = 0.839
bond_tensile_strength = 100.0   # R_n [N]
bond_shear_strength = 1000.0    # R_t [N]

[specimen]
material = "rock"
shape = "box"
size = [0.03, 0.03, 0.03]       # m
radius_min = 0.001
radius_max = 0.0015
solid_fraction = 0.6
seed = 1
)";


void apply_includes(toml::table& root, const std::string& file, int depth) {
    const toml::node* inc = root.get("include");
    if (!inc) return;
    if (depth > 8) throw InputError(file, "include", "includes nest more than 8 deep (a loop?)");
    std::vector<std::string> paths;
    if (inc->is_string()) {
        paths.emplace_back(*inc->value<std::string>());
    } else if (const toml::array* a = inc->as_array()) {
        for (auto& e : *a) {
            if (!e.is_string()) throw InputError(file, "include", "must be a file name or an array of file names");
            paths.emplace_back(*e.value<std::string>());
        }
    } else {
        throw InputError(file, "include", "must be a file name or an array of file names");
    }
    root.erase("include");
    for (std::string path : paths) {
        if (!path.empty() && path[0] != '/') path = (fs::path(file).parent_path() / path).string();
        std::string text;
        try {
            text = read_input_file(path, "TOML file", kMaxTomlFileBytes);
        } catch (const InputError& e) {
            throw InputError(file, "include", "'" + path + "': " + e.reason());
        }
        toml::table other = parse_toml(text, path);
        apply_includes(other, path, depth + 1);
        merge_scenario_tables(root, other);
    }
}

real number_or(const toml::table& t, const char* key, real fallback) {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    const std::optional<double> v = n->value<double>();
    return v ? *v : fallback;
}

/// The starting scenario, parsed, with the rock-rock interaction located.
struct Problem {
    toml::table root;
    std::string file;           ///< name given to read_scenario (relative paths resolve beside the input)
    int dimension = 2;
    std::string rock;           ///< the specimen's material
    std::size_t interaction = 0;  ///< index of the rock-rock entry of [[interactions]]
    MicroParameters start;
    long base_seed = 1;
    CalibrationOptions options;
};

Problem make_problem(const CalibrationOptions& opt) {
    Problem pb;
    pb.options = opt;
    const std::string input = opt.scenario_file.empty() ? std::string("calibration start") : opt.scenario_file;
    const std::string text = opt.scenario_text.empty() ? default_calibration_scenario(opt.dimension == 3 ? 3 : 2) : opt.scenario_text;
    pb.root = parse_toml(text, input);
    apply_includes(pb.root, opt.scenario_file.empty() ? std::string("./start.toml") : opt.scenario_file, 0);
    pb.file = opt.scenario_file.empty() ? std::string("calibration-trial.toml")
                                        : (fs::path(opt.scenario_file).parent_path() / "calibration-trial.toml").string();

    int dim = 0;
    if (const toml::table* sim = pb.root["simulation"].as_table())
        if (const toml::node* d = sim->get("dimension"); d && d->is_integer()) dim = int(*d->value<int64_t>());
    if (dim == 0) dim = opt.dimension == 0 ? 2 : opt.dimension;
    if (dim != 2 && dim != 3) throw InputError(input, "simulation.dimension", "must be 2 or 3");
    if (opt.dimension != 0 && opt.dimension != dim)
        throw InputError(input, "simulation.dimension",
                         fmt::format("the starting scenario is {}D but {}D was asked for (--dimension)", dim, opt.dimension));
    pb.dimension = dim;
    if (opt.tensile_test == TensileTestKind::Brazilian && dim == 3)
        throw InputError(input, "--tensile-test", "the Brazilian test is 2D only here (a 3D disc would need a horizontal cylinder specimen); use direct tension");

    const toml::table* spec = pb.root["specimen"].as_table();
    if (!spec) throw InputError(input, "specimen", "calibration needs a generated or imported [specimen] (the lab tests are run on it)");
    if (!(*spec)["material"].is_string()) throw InputError(input, "specimen.material", "missing: the name of the rock material");
    pb.rock = *(*spec)["material"].value<std::string>();
    if (opt.tensile_test == TensileTestKind::Brazilian && spec->contains("file"))
        throw InputError(input, "specimen.file", "the Brazilian disc is generated from the specimen's particle sizes; an imported specimen cannot be used");
    if (const toml::node* s = spec->get("seed"); s && s->is_integer()) pb.base_seed = long(*s->value<int64_t>());

    toml::array* inter = pb.root["interactions"].as_array();
    bool found = false;
    if (inter) {
        for (std::size_t k = 0; k < inter->size(); ++k) {
            const toml::table* t = (*inter)[k].as_table();
            if (!t) continue;
            const toml::array* m = (*t)["materials"].as_array();
            if (m && m->size() == 2 && (*m)[0].value<std::string>() == pb.rock && (*m)[1].value<std::string>() == pb.rock) {
                pb.interaction = k;
                found = true;
            }
        }
    }
    if (!found) throw InputError(input, "interactions", "no [[interactions]] entry for the pair [\"" + pb.rock + "\", \"" + pb.rock + "\"]");
    const toml::table& it = *(*inter)[pb.interaction].as_table();
    MicroParameters& p = pb.start;
    const std::string model = it["model"].value_or(std::string("brittle"));
    if (model != "brittle" && model != "parallel_bond")
        throw InputError(input, "interactions.model", fmt::format("'{}': calibrate knows \"brittle\" and \"parallel_bond\"", model));
    p.parallel_bond = model == "parallel_bond";
    p.normal_stiffness = number_or(it, "normal_stiffness", 0);
    if (!(p.normal_stiffness > 0)) throw InputError(input, "interactions.normal_stiffness", "the rock-rock normal stiffness must be > 0");
    p.stiffness_ratio = number_or(it, "shear_stiffness", p.normal_stiffness) / p.normal_stiffness;
    if (p.parallel_bond) {
        const real kb_n = number_or(it, "bond_normal_stiffness", 0);
        if (!(kb_n > 0))
            throw InputError(input, "interactions.bond_normal_stiffness", "the rock-rock parallel bond needs kb_n > 0 [Pa/m] to calibrate");
        p.bond_stiffness_ratio = kb_n / p.normal_stiffness;
        p.bond_shear_factor = number_or(it, "bond_shear_stiffness", kb_n) / kb_n / p.stiffness_ratio;
        p.tensile_strength = number_or(it, "bond_tensile_strength", 0);
        const real c = number_or(it, "bond_cohesion", 0);
        if (!(p.tensile_strength > 0) || !(c > 0))
            throw InputError(input, "interactions.bond_tensile_strength",
                             "the rock-rock parallel bond needs sigma_c > 0 and bond_cohesion c > 0 [Pa] to calibrate");
        p.strength_ratio = c / p.tensile_strength;
    } else {
        p.tensile_strength = number_or(it, "bond_tensile_strength", 0);
        const real rt = number_or(it, "bond_shear_strength", 0);
        if (!(p.tensile_strength > 0) || !(rt > 0))
            throw InputError(input, "interactions.bond_tensile_strength", "the rock-rock pair needs bond strengths R_n > 0 and R_t > 0 to calibrate");
        p.strength_ratio = rt / p.tensile_strength;
    }
    p.friction = number_or(it, "friction_coefficient", 0);
    if (!(p.stiffness_ratio >= kStiffnessRatioMin && p.stiffness_ratio <= kStiffnessRatioMax))
        throw InputError(input, "interactions.shear_stiffness", fmt::format("k_t/k_n = {:g} is outside [{:g}, {:g}]", p.stiffness_ratio, kStiffnessRatioMin, kStiffnessRatioMax));
    p.strength_ratio = std::clamp(p.strength_ratio, kStrengthRatioMin, kStrengthRatioMax);
    return pb;
}

/// The scenario of one test: the starting scenario's specimen, materials and interactions, with the rock-rock
/// pair set to `p`, the specimen seed set, and [scenario] the test.
std::string trial_text(const Problem& pb, const MicroParameters& p, const std::string& type, long seed) {
    toml::table t;
    toml::table sim;
    if (const toml::table* s = pb.root["simulation"].as_table()) sim = *s;
    sim.insert_or_assign("dimension", pb.dimension);
    sim.erase("duration");
    sim.erase("steps");
    sim.erase("checkpoint_interval");
    sim.insert_or_assign("threads", pb.options.threads);
    if (!sim.contains("output_interval")) sim.insert("output_interval", 200);
    t.insert("simulation", sim);

    toml::table sc;
    sc.insert("type", type);
    if (const toml::table* in = pb.root["scenario"].as_table())
        for (const char* key : {"loading_speed", "ramp_time", "max_strain", "side_band"})
            if (const toml::node* n = in->get(key)) sc.insert(key, *n);
    sc.insert("stop_fraction", type == "tension" ? 0.5 : 0.7);
    t.insert("scenario", sc);

    toml::table spec = *pb.root["specimen"].as_table();
    spec.insert_or_assign("seed", int64_t(seed));
    if (type == "brazilian") {
        // A disc as wide as the square's smaller side, at the square's solid fraction.
        const toml::array* size = spec["size"].as_array();
        const real rmin = number_or(spec, "radius_min", 0), rmax = number_or(spec, "radius_max", 0);
        if (!size || size->size() < 2 || !(rmin > 0) || !(rmax >= rmin))
            throw InputError(pb.file, "specimen", "the Brazilian disc needs a box specimen with size, radius_min and radius_max");
        const real w = (*size)[0].value<double>().value_or(0), h = (*size)[1].value<double>().value_or(0);
        real fraction = number_or(spec, "solid_fraction", 0);
        if (const toml::node* c = spec.get("count"); c && c->is_integer()) {
            const real mean_r2 = rmax - rmin > 1e-15 * rmax ? (rmax * rmax * rmax - rmin * rmin * rmin) / (3 * (rmax - rmin)) : rmin * rmin;
            fraction = real(*c->value<int64_t>()) * std::numbers::pi * mean_r2 / (w * h);
        }
        spec.erase("count");
        spec.insert_or_assign("solid_fraction", fraction);
        spec.insert_or_assign("shape", "circle");
        toml::array d;
        d.push_back(std::min(w, h));
        spec.insert_or_assign("size", d);
        spec.erase("origin");
    }
    t.insert("specimen", spec);

    t.insert("materials", *pb.root["materials"].as_array());
    toml::array inter = *pb.root["interactions"].as_array();
    toml::table& rr = *inter[pb.interaction].as_table();
    rr.insert_or_assign("normal_stiffness", p.normal_stiffness);
    rr.insert_or_assign("shear_stiffness", p.shear_stiffness());
    rr.insert_or_assign("bond_tensile_strength", p.tensile_strength);
    if (p.parallel_bond) {
        rr.insert_or_assign("bond_normal_stiffness", p.bond_normal_stiffness());
        rr.insert_or_assign("bond_shear_stiffness", p.bond_shear_stiffness());
        rr.insert_or_assign("bond_cohesion", p.shear_strength());
    } else {
        rr.insert_or_assign("bond_shear_strength", p.shear_strength());
    }
    rr.insert_or_assign("friction_coefficient", p.friction);
    t.insert("interactions", inter);
    std::stringstream ss;
    ss << t;
    return ss.str();
}

struct TestRun {
    nlohmann::json results;
    double seconds = 0;
    real mean_radius = 0;
    std::string dir;
};

TestRun run_test(const Problem& pb, const MicroParameters& p, const std::string& type, long seed, const std::string& dir) {
    const auto start = std::chrono::steady_clock::now();
    Scenario sc = read_scenario(trial_text(pb, p, type, seed), pb.file);
    TestRun r;
    r.dir = dir;
    auto mean_radius = [](const auto& world) {
        real s = 0;
        for (real x : world.particles.radius) s += x;
        return world.particles.size() > 0 ? s / real(world.particles.size()) : 0.0;
    };
    if (pb.dimension == 2)
        r.mean_radius = mean_radius(*std::get<std::unique_ptr<World<2>>>(sc.world));
    else
        r.mean_radius = mean_radius(*std::get<std::unique_ptr<World<3>>>(sc.world));
    RunOptions ro;
    ro.out_dir = dir;
    ro.quiet = true;
    const nlohmann::json s = run_scenario(sc, ro);
    r.results = s["results"];
    r.results["specimen"] = s.contains("specimen") ? s["specimen"] : nlohmann::json();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!pb.options.keep_trial_files) {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
    return r;
}

struct Evaluation {
    MacroProperties m;  ///< the mean over the seeds evaluated
    real mean_radius = 0;
    double seconds = 0;
    nlohmann::json tests = nlohmann::json::array();
    std::vector<long> seeds;
    std::vector<MacroProperties> per_seed;
};

Evaluation evaluate(const Problem& pb, const MicroParameters& p, long seed, const std::string& tag) {
    Evaluation e;
    const std::string tensile = pb.options.tensile_test == TensileTestKind::Brazilian ? "brazilian" : "tension";
    const std::string base = (fs::path(pb.options.out_dir) / "trials" / tag).string();
    const TestRun c = run_test(pb, p, "compression", seed, base + "-compression");
    const TestRun t = run_test(pb, p, tensile, seed, base + "-" + tensile);
    auto get = [](const nlohmann::json& j, const char* key) { return j.contains(key) && j[key].is_number() ? j[key].get<real>() : 0.0; };
    e.m.youngs_modulus = get(c.results, "youngs_modulus");
    e.m.poisson_ratio = get(c.results, "poisson_ratio");
    e.m.compressive_strength = get(c.results, "peak_stress");
    e.m.strain_at_peak = get(c.results, "strain_at_peak");
    e.m.tensile_strength = get(t.results, "tensile_strength");
    e.mean_radius = c.mean_radius;
    e.seconds = c.seconds + t.seconds;
    for (const TestRun* r : {&c, &t}) {
        nlohmann::json j = {{"test", r->results.value("test", "")},
                            {"wall_seconds", r->seconds},
                            {"folder", r->dir},
                            {"reached_stop_rule", r->results.value("reached_stop_rule", false)},
                            {"bonds_initial", r->results.value("bonds_initial", 0L)},
                            {"bonds_broken", r->results.value("bonds_broken", 0L)},
                            {"particles", r->results.value("particles", 0L)}};
        if (r->results.contains("specimen") && r->results["specimen"].is_object()) {
            const auto& sp = r->results["specimen"];
            if (sp.contains("solid_fraction")) j["solid_fraction"] = sp["solid_fraction"];
            if (sp.contains("coordination_number")) j["coordination_number"] = sp["coordination_number"];
        }
        e.tests.push_back(j);
    }
    if (!(e.m.youngs_modulus > 0) || !(e.m.compressive_strength > 0) || !(e.m.tensile_strength > 0))
        throw RunError(fmt::format("calibration trial {}: a test gave no usable result (E = {:g} Pa, sigma_c = {:g} Pa, sigma_t = {:g} Pa); see {}",
                                   tag, e.m.youngs_modulus, e.m.compressive_strength, e.m.tensile_strength, base));
    return e;
}

/// evaluate() on `count` seeds from `first`, with the mean of the macro properties.
Evaluation evaluate_seeds(const Problem& pb, const MicroParameters& p, long first, int count, const std::string& tag) {
    Evaluation all;
    for (int s = 0; s < count; ++s) {
        const Evaluation e = evaluate(pb, p, first + s, count == 1 ? tag : fmt::format("{}-seed{}", tag, first + s));
        if (s == 0) all.mean_radius = e.mean_radius;
        all.seconds += e.seconds;
        for (const auto& t : e.tests) all.tests.push_back(t);
        all.seeds.push_back(first + s);
        all.per_seed.push_back(e.m);
        for (auto f : {&MacroProperties::youngs_modulus, &MacroProperties::poisson_ratio, &MacroProperties::compressive_strength,
                       &MacroProperties::strain_at_peak, &MacroProperties::tensile_strength})
            all.m.*f += e.m.*f / real(count);
    }
    return all;
}

nlohmann::json params_json(const MicroParameters& p, int dimension) {
    if (p.parallel_bond)
        return {{"model", "parallel_bond"},
                {"normal_stiffness", p.normal_stiffness},
                {"shear_stiffness", p.shear_stiffness()},
                {"stiffness_ratio", p.stiffness_ratio},
                {"bond_normal_stiffness", p.bond_normal_stiffness()},
                {"bond_shear_stiffness", p.bond_shear_stiffness()},
                {"bond_tensile_strength", p.tensile_strength},
                {"bond_cohesion", p.shear_strength()},
                {"strength_ratio", p.strength_ratio},
                {"friction_coefficient", p.friction},
                {"units", dimension == 2 ? "k in Pa (N/m per m), kb in Pa/m, sigma_c and c in Pa"
                                         : "k in N/m, kb in Pa/m, sigma_c and c in Pa"}};
    return {{"normal_stiffness", p.normal_stiffness},
            {"shear_stiffness", p.shear_stiffness()},
            {"stiffness_ratio", p.stiffness_ratio},
            {"bond_tensile_strength", p.tensile_strength},
            {"bond_shear_strength", p.shear_strength()},
            {"strength_ratio", p.strength_ratio},
            {"friction_coefficient", p.friction},
            {"units", dimension == 2 ? "k in Pa (N/m per m), R in N/m" : "k in N/m, R in N"}};
}

nlohmann::json macro_json(const MacroProperties& m) {
    return {{"youngs_modulus", m.youngs_modulus},
            {"poisson_ratio", m.poisson_ratio},
            {"compressive_strength", m.compressive_strength},
            {"strain_at_peak", m.strain_at_peak},
            {"tensile_strength", m.tensile_strength},
            {"strength_ratio", m.tensile_strength > 0 ? m.compressive_strength / m.tensile_strength : 0.0}};
}

/// One iteration's point in the space of the ratios, with the measured dimensionless groups.
struct Point {
    real u = 0, w = 0;  ///< log(R_t/R_n), log(k_t/k_n)
    real g = 0;         ///< log(E r^(D-2) / k_n)
    real h = 0;         ///< log(sqrt(sigma_c sigma_t) r^(D-1) / R_n)
    real q = 0;         ///< log(sigma_c / sigma_t)
    real n = 0;         ///< nu
    MicroParameters p;
    MacroProperties m;
    int trial = 0;
};

/// The mean, sample standard deviation and standard error over `r.per_seed`, and per target whether the
/// standard error is below the tolerance (relative to the target; nu: nu_tol, absolute when nu is a target).
void seed_statistics(CalibrationResult& r, const CalibrationTargets& T, real tol, real nu_tol) {
    const std::size_t n = r.per_seed.size();
    for (auto f : {&MacroProperties::youngs_modulus, &MacroProperties::poisson_ratio, &MacroProperties::compressive_strength,
                   &MacroProperties::strain_at_peak, &MacroProperties::tensile_strength}) {
        real mean = 0;
        for (const auto& m : r.per_seed) mean += m.*f / real(n);
        real v = 0;
        for (const auto& m : r.per_seed) v += (m.*f - mean) * (m.*f - mean);
        r.mean.*f = mean;
        r.spread.*f = n > 1 ? std::sqrt(v / real(n - 1)) : 0.0;
        r.standard_error.*f = r.spread.*f / std::sqrt(real(n));
    }
    r.scatter.clear();
    auto add = [&](const char* name, real MacroProperties::*f, real allowed) {
        // One seed has no spread to go by: it is not taken as within the tolerance.
        const bool within = n > 1 && r.standard_error.*f < allowed;
        const int needed = int(std::ceil(std::pow(r.spread.*f / allowed, 2)));
        r.scatter.push_back({name, within, std::max(needed, 2)});
    };
    add("youngs_modulus", &MacroProperties::youngs_modulus, tol * T.youngs_modulus);
    add("compressive_strength", &MacroProperties::compressive_strength, tol * T.compressive_strength);
    add("tensile_strength", &MacroProperties::tensile_strength, tol * T.tensile_strength);
    if (T.poisson_ratio) add("poisson_ratio", &MacroProperties::poisson_ratio, nu_tol);
}

}  // namespace

const char* status_name(CalibrationStatus s) {
    switch (s) {
        case CalibrationStatus::Converged: return "converged";
        case CalibrationStatus::CannotReach: return "cannot_reach";
        default: return "not_converged";
    }
}

std::string default_calibration_scenario(int dimension) {
    if (dimension == 3) return kThreeDimensionalStart;
    const BuiltinScenario* b = find_builtin_scenario("paper-compression");
    return b ? b->text : std::string();
}

MicroParameters starting_parameters(const CalibrationOptions& options) { return make_problem(options).start; }

std::string micro_parameters_line(const MicroParameters& p, int dimension) {
    const char* ku = dimension == 2 ? "Pa" : "N/m";
    if (p.parallel_bond)
        return fmt::format("parallel bond: k_n = {:.5g} {}, k_t = {:.5g} {} (k_t/k_n = {:.4g}), kb_n = {:.5g} Pa/m, kb_s = {:.5g} Pa/m, "
                           "sigma_c = {:.5g} Pa, c = {:.5g} Pa (c/sigma_c = {:.4g}), mu = {:.4g}",
                           p.normal_stiffness, ku, p.shear_stiffness(), ku, p.stiffness_ratio, p.bond_normal_stiffness(),
                           p.bond_shear_stiffness(), p.tensile_strength, p.shear_strength(), p.strength_ratio, p.friction);
    const char* ru = dimension == 2 ? "N/m" : "N";
    return fmt::format("k_n = {:.5g} {}, k_t = {:.5g} {} (k_t/k_n = {:.4g}), R_n = {:.5g} {}, R_t = {:.5g} {} (R_t/R_n = {:.4g}), mu = {:.4g}",
                       p.normal_stiffness, ku, p.shear_stiffness(), ku, p.stiffness_ratio, p.tensile_strength, ru, p.shear_strength(), ru,
                       p.strength_ratio, p.friction);
}

MacroProperties simulate_macro_properties(const CalibrationOptions& options, const MicroParameters& parameters, long seed) {
    const Problem pb = make_problem(options);
    return evaluate(pb, parameters, seed, fmt::format("simulate-seed{}", seed)).m;
}

/// "Standard error below the 5% tolerance: E yes, sigma_c yes, sigma_t no (about 16 seeds would do)."
std::string seed_scatter_line(const CalibrationResult& r, real tol) {
    std::string s = fmt::format("Standard error below the {:g}% tolerance:", 100 * tol);
    for (std::size_t k = 0; k < r.scatter.size(); ++k) {
        const auto& x = r.scatter[k];
        const std::string name = x.target == "youngs_modulus" ? "E" : x.target == "compressive_strength" ? "sigma_c"
                                 : x.target == "tensile_strength" ? "sigma_t" : "nu";
        s += fmt::format("{} {} {}", k ? "," : "", name, x.within_tolerance ? "yes" : fmt::format("no (about {} seeds would do)", x.seeds_needed));
    }
    return s + ".";
}

nlohmann::json CalibrationResult::to_json(const CalibrationTargets& targets) const {
    nlohmann::json j;
    j["status"] = status_name(status);
    j["message"] = message;
    j["targets"] = {{"youngs_modulus", targets.youngs_modulus},
                    {"compressive_strength", targets.compressive_strength},
                    {"tensile_strength", targets.tensile_strength},
                    {"strength_ratio", targets.compressive_strength / targets.tensile_strength}};
    if (targets.poisson_ratio) j["targets"]["poisson_ratio"] = *targets.poisson_ratio;
    j["iterations"] = iterations;
    j["simulated_tests"] = simulated_tests;
    j["wall_seconds"] = seconds;
    j["seeds"] = seeds;
    j["on_calibration_specimen"] = macro_json(on_calibration_specimen);
    nlohmann::json ps = nlohmann::json::array();
    for (const auto& m : per_seed) ps.push_back(macro_json(m));
    j["per_seed"] = ps;
    j["mean"] = macro_json(mean);
    j["spread"] = macro_json(spread);
    j["spread_note"] = "sample standard deviation over the seeds (0 with one seed)";
    j["standard_error"] = macro_json(standard_error);
    j["standard_error_note"] = "standard error of the mean over the seeds: spread / sqrt(seeds)";
    nlohmann::json sc = nlohmann::json::object();
    for (const auto& x : scatter) sc[x.target] = {{"standard_error_below_tolerance", x.within_tolerance}, {"seeds_needed", x.seeds_needed}};
    j["seed_scatter"] = sc;
    nlohmann::json tr = nlohmann::json::array();
    for (const auto& t : trials) {
        nlohmann::json x = {{"index", t.index}, {"iteration", t.iteration}, {"purpose", t.purpose}, {"seed", t.seed},
                            {"results", macro_json(t.results)}, {"seconds", t.seconds}};
        x.update(t.detail);
        tr.push_back(x);
    }
    j["trials"] = tr;
    return j;
}

std::string calibrated_rock_toml(const CalibrationOptions& options, const CalibrationTargets& targets, const CalibrationResult& r) {
    const Problem pb = make_problem(options);
    const int d = pb.dimension;
    const char* ku = d == 2 ? "Pa (N/m per m of thickness)" : "N/m";
    const char* ru = d == 2 ? "N/m (per m of thickness)" : "N";
    std::string s;
    s += "# rockdem calibrated rock (rockdem calibrate). Use it in a scenario with\n";
    s += "#   include = [\"calibrated_rock.toml\"]\n";
    s += fmt::format("# and no [[materials]] \"{}\" or [\"{}\", \"{}\"] interaction of its own.\n", pb.rock, pb.rock, pb.rock);
    s += fmt::format("# {}D. Targets: E = {:.4g} GPa, sigma_c = {:.4g} MPa, sigma_t = {:.4g} MPa ({}){}.\n", d,
                     targets.youngs_modulus / 1e9, targets.compressive_strength / 1e6, targets.tensile_strength / 1e6,
                     options.tensile_test == TensileTestKind::Brazilian ? "Brazilian test" : "direct tension",
                     targets.poisson_ratio ? fmt::format(", nu = {:.3g}", *targets.poisson_ratio) : std::string());
    s += fmt::format("# Status: {}. {}\n", status_name(r.status), r.message);
    auto figure = [](real mean, real se, real sd, const char* unit, real scale) {
        return fmt::format("{:.4g} +- {:.2g}{} (sd {:.2g})", mean / scale, se / scale, unit, sd / scale);
    };
    s += fmt::format("# Over {} specimen seeds (mean +- standard error, sd: standard deviation): E = {}, nu = {},\n", r.per_seed.size(),
                     figure(r.mean.youngs_modulus, r.standard_error.youngs_modulus, r.spread.youngs_modulus, " GPa", 1e9),
                     figure(r.mean.poisson_ratio, r.standard_error.poisson_ratio, r.spread.poisson_ratio, "", 1));
    s += fmt::format("#   sigma_c = {}, sigma_t = {}.\n",
                     figure(r.mean.compressive_strength, r.standard_error.compressive_strength, r.spread.compressive_strength, " MPa", 1e6),
                     figure(r.mean.tensile_strength, r.standard_error.tensile_strength, r.spread.tensile_strength, " MPa", 1e6));
    s += fmt::format("# {}\n", seed_scatter_line(r, options.tolerance));
    s += "# These hold for the specimen the calibration ran on (particle sizes, packing, bonding gap): keep them.\n\n";
    // The rock material as given in the starting scenario.
    for (auto& m : *pb.root["materials"].as_array()) {
        const toml::table* t = m.as_table();
        if (!t || (*t)["name"].value<std::string>() != pb.rock) continue;
        toml::table out;
        toml::array a;
        a.push_back(*t);
        out.insert("materials", a);
        std::stringstream ss;
        ss << out;
        s += ss.str() + "\n\n";
    }
    const MicroParameters& p = r.parameters;
    s += "[[interactions]]\n";
    s += fmt::format("materials = [\"{}\", \"{}\"]\n", pb.rock, pb.rock);
    if (p.parallel_bond) s += "model = \"parallel_bond\"           # contact/parallel_bond.hpp (Potyondy & Cundall 2004)\n";
    s += fmt::format("normal_stiffness = {:.6g}       # k_n [{}]\n", p.normal_stiffness, ku);
    s += fmt::format("shear_stiffness = {:.6g}        # k_t [{}], k_t/k_n = {:.4g}\n", p.shear_stiffness(), ku, p.stiffness_ratio);
    s += fmt::format("friction_coefficient = {:.6g}\n", p.friction);
    if (p.parallel_bond) {
        s += fmt::format("bond_normal_stiffness = {:.6g}  # kb_n [Pa/m]\n", p.bond_normal_stiffness());
        s += fmt::format("bond_shear_stiffness = {:.6g}   # kb_s [Pa/m], kb_s/kb_n = {:.4g}\n", p.bond_shear_stiffness(),
                         p.bond_shear_stiffness() / p.bond_normal_stiffness());
        s += fmt::format("bond_tensile_strength = {:.6g}  # sigma_c [Pa]\n", p.tensile_strength);
        s += fmt::format("bond_cohesion = {:.6g}          # c [Pa], c/sigma_c = {:.4g}\n", p.shear_strength(), p.strength_ratio);
        // The parallel bond's parameters that the calibration keeps, as the starting scenario gives them.
        const toml::table& start = *(*pb.root["interactions"].as_array())[pb.interaction].as_table();
        for (const char* key : {"radius_multiplier", "moment_contribution", "bond_friction_angle"})
            if (const toml::node* n = start.get(key); n && n->value<double>())
                s += fmt::format("{} = {:.6g}\n", key, *n->value<double>());
    } else {
        s += fmt::format("bond_tensile_strength = {:.6g}  # R_n [{}]\n", p.tensile_strength, ru);
        s += fmt::format("bond_shear_strength = {:.6g}    # R_t [{}], R_t/R_n = {:.4g}\n", p.shear_strength(), ru, p.strength_ratio);
    }
    // Other interactions of the rock with itself only; the rest belongs to the scenario.
    return s;
}

CalibrationResult calibrate(const CalibrationTargets& T, const CalibrationOptions& options) {
    if (!(T.youngs_modulus > 0) || !(T.compressive_strength > 0) || !(T.tensile_strength > 0))
        throw InputError("", "targets", "E, sigma_c and sigma_t must all be given and > 0 (SI units: Pa)");
    if (T.poisson_ratio && !(*T.poisson_ratio > -1 && *T.poisson_ratio < 1))
        throw InputError("", "--poisson-ratio", fmt::format("{:g} is outside (-1, 1)", *T.poisson_ratio));
    if (options.seeds < 0) throw InputError("", "--seeds", "needs at least 1 seed (0: auto)");
    if (options.max_iterations < 1) throw InputError("", "--max-iterations", "needs at least 1 iteration");
    if (!(options.tolerance > 0 && options.tolerance < 1)) throw InputError("", "--tolerance", "must be in (0, 1)");
    prepare_output_folder(options.out_dir);
    const Problem pb = make_problem(options);
    const auto t0 = std::chrono::steady_clock::now();
    const int D = pb.dimension;
    auto say = [&](const std::string& line) {
        if (options.log) options.log(line);
    };

    CalibrationResult res;
    res.dimension = D;
    const bool with_nu = T.poisson_ratio.has_value();
    const real tol = options.tolerance;
    const real nu_tol = with_nu ? std::max(tol * std::abs(*T.poisson_ratio), 0.01) : 0.0;
    const real q_star = std::log(T.compressive_strength / T.tensile_strength);
    const real level_star = 0.5 * (std::log(T.compressive_strength) + std::log(T.tensile_strength));
    const real log_tol = std::log1p(tol);

    auto errors = [&](const MacroProperties& m) {
        nlohmann::json e = {{"youngs_modulus", m.youngs_modulus / T.youngs_modulus - 1},
                            {"compressive_strength", m.compressive_strength / T.compressive_strength - 1},
                            {"tensile_strength", m.tensile_strength / T.tensile_strength - 1}};
        if (with_nu) e["poisson_ratio_absolute"] = m.poisson_ratio - *T.poisson_ratio;
        return e;
    };
    auto within = [&](const MacroProperties& m) {
        bool ok = std::abs(m.youngs_modulus / T.youngs_modulus - 1) <= tol &&
                  std::abs(m.compressive_strength / T.compressive_strength - 1) <= tol &&
                  std::abs(m.tensile_strength / T.tensile_strength - 1) <= tol;
        if (with_nu) ok = ok && std::abs(m.poisson_ratio - *T.poisson_ratio) <= nu_tol;
        return ok;
    };
    auto score = [&](const MacroProperties& m) {  // the worst error, in units of its tolerance
        real s = std::max({std::abs(m.youngs_modulus / T.youngs_modulus - 1), std::abs(m.compressive_strength / T.compressive_strength - 1),
                           std::abs(m.tensile_strength / T.tensile_strength - 1)}) / tol;
        if (with_nu) s = std::max(s, std::abs(m.poisson_ratio - *T.poisson_ratio) / nu_tol);
        return s;
    };

    real rbar = 0;
    auto stiffness_scale = [&] { return D == 2 ? 1.0 : rbar; };           // E r^(D-2)
    // sigma r^(D-1) / R_n; the parallel bond's sigma_c is a stress: sigma / sigma_c.
    auto strength_scale = [&] { return pb.start.parallel_bond ? 1.0 : D == 2 ? rbar : rbar * rbar; };
    const char* strength_name = pb.start.parallel_bond ? "sigma_c_bond" : "R_n";
    const std::string ratio_name = pb.start.parallel_bond ? "c/sigma_c_bond" : "R_t/R_n";
    const std::string strength_group = pb.start.parallel_bond ? std::string("/sigma_c_bond") : D == 2 ? std::string(" r/R_n") : std::string(" r^2/R_n");
    struct Run {
        MicroParameters p;
        long seed;
        MacroProperties m;
    };
    std::vector<Run> runs;  // every (parameters, seed) simulated so far
    const int fit_seeds = std::clamp(options.calibration_seeds, 1, 100);
    auto record = [&](const MicroParameters& p, const Evaluation& e, int iteration, const std::string& purpose, long seed) {
        CalibrationTrial t;
        t.index = int(res.trials.size());
        t.iteration = iteration;
        t.purpose = purpose;
        t.seed = seed;
        t.parameters = p;
        t.results = e.m;
        t.seconds = e.seconds;
        t.detail["parameters"] = params_json(p, D);
        t.detail["groups"] = {
            {D == 2 ? "E/k_n" : "E r/k_n", e.m.youngs_modulus * stiffness_scale() / p.normal_stiffness},
            {"sigma_c" + strength_group, e.m.compressive_strength * strength_scale() / p.tensile_strength},
            {"sigma_t" + strength_group, e.m.tensile_strength * strength_scale() / p.tensile_strength},
            {"sigma_c/sigma_t", e.m.compressive_strength / e.m.tensile_strength},
            {ratio_name, p.strength_ratio},
            {"k_t/k_n", p.stiffness_ratio},
            {"mean_radius", rbar}};
        t.detail["errors"] = errors(e.m);
        t.detail["within_tolerance"] = within(e.m);
        t.detail["tests"] = e.tests;
        if (e.seeds.size() > 1) {
            t.detail["seeds"] = e.seeds;
            nlohmann::json ps = nlohmann::json::array();
            for (const auto& m : e.per_seed) ps.push_back(macro_json(m));
            t.detail["per_seed"] = ps;
            t.detail["results_note"] = "results: the mean over the seeds";
        }
        for (std::size_t k = 0; k < e.seeds.size(); ++k) runs.push_back({p, e.seeds[k], e.per_seed[k]});
        res.trials.push_back(t);
        res.simulated_tests += int(e.tests.size());
        say(fmt::format("{:>3} {:<12} seed {}{}: k_n {:.4g}, k_t/k_n {:.3g}, {} {:.4g}, {} {:.3g} -> E {:.4g} GPa, nu {:.3f}, "
                        "sigma_c {:.4g} MPa, sigma_t {:.4g} MPa, ratio {:.3g} ({:.1f} s)",
                        t.index, purpose + (iteration >= 0 ? fmt::format(" {}", iteration) : std::string()), seed,
                        e.seeds.size() > 1 ? fmt::format("-{} (mean)", e.seeds.back()) : std::string(), p.normal_stiffness,
                        p.stiffness_ratio, strength_name, p.tensile_strength, ratio_name, p.strength_ratio, e.m.youngs_modulus / 1e9, e.m.poisson_ratio,
                        e.m.compressive_strength / 1e6, e.m.tensile_strength / 1e6, e.m.compressive_strength / e.m.tensile_strength,
                        e.seconds));
    };
    auto point_of = [&](const MicroParameters& p, const MacroProperties& m) {
        Point x;
        x.u = std::log(p.strength_ratio);
        x.w = std::log(p.stiffness_ratio);
        x.g = std::log(m.youngs_modulus * stiffness_scale() / p.normal_stiffness);
        x.h = 0.5 * (std::log(m.compressive_strength) + std::log(m.tensile_strength)) + std::log(strength_scale() / p.tensile_strength);
        x.q = std::log(m.compressive_strength / m.tensile_strength);
        x.n = m.poisson_ratio;
        x.p = p;
        x.m = m;
        x.trial = int(res.trials.size()) - 1;
        return x;
    };
    // The ratios are moved by safeguarded secants, each on its own response: u = log(R_t/R_n) on
    // log(sigma_c/sigma_t), and w = log(k_t/k_n) on nu. Inside the tightest bracket of the trials so far the
    // step is regula falsi, kept at least a tenth of the bracket away from its ends so that the bracket
    // shrinks; before the target is bracketed it is a secant through the last two trials (at first a physical
    // guess: d log Q / d log(R_t/R_n) ~ 0.3, as shear breaks give way to tensile ones, and
    // d nu / d log(k_t/k_n) ~ -1/4, the affine value of VALIDATION A7 at k_t = k_n), capped at x4 (x2) a
    // step. The simulated response is only piecewise smooth (bond breaks are discrete events), which is why
    // a bracket is kept rather than trusting a pure secant or a Jacobian update.
    struct Step {
        real value = 0;
        const Point* a = nullptr;  ///< the two trials the step was taken from (a bracket, or the last two)
        const Point* b = nullptr;
        bool bracketed = false;
    };
    std::vector<Point> pts;
    auto step_toward = [&](real Point::*xf, real Point::*yf, real y_star, real rising, real prior_slope, real max_step, real lo, real hi) {
        Step st;
        const Point& last = pts.back();
        real width = std::numeric_limits<real>::infinity();
        for (std::size_t i = 0; i < pts.size(); ++i)
            for (std::size_t j = i + 1; j < pts.size(); ++j) {
                const real wij = std::abs(pts[i].*xf - pts[j].*xf);
                if ((pts[i].*yf - y_star) * (pts[j].*yf - y_star) < 0 && wij > 1e-12 && wij < width)
                    width = wij, st.a = &pts[i], st.b = &pts[j];
            }
        if (st.a) {
            const real t = std::clamp((y_star - st.a->*yf) / (st.b->*yf - st.a->*yf), 0.1, 0.9);
            st.value = st.a->*xf + t * (st.b->*xf - st.a->*xf);
            st.bracketed = true;
            return st;
        }
        real slope = prior_slope, expand = 0;
        if (pts.size() >= 2) {
            const Point& prev = pts[pts.size() - 2];
            const real dx = last.*xf - prev.*xf;
            if (std::abs(dx) > 1e-9) {
                const real sl = (last.*yf - prev.*yf) / dx;
                st.a = &prev, st.b = &last;
                if (sl * rising >= kFlatSlope)
                    slope = sl;
                else if (dx * (y_star - last.*yf) * rising > 0)
                    expand = 2 * std::abs(dx);  // flat so far: search on in the same direction with twice the step
            }
        }
        real d = (y_star - last.*yf) / slope;
        if (expand > 0) d = std::copysign(std::max(std::abs(d), expand), d);
        d = std::clamp(d, -max_step, max_step);
        st.value = std::clamp(last.*xf + d, lo, hi);
        return st;
    };
    // The parameters at ratios (u, w): k_n and R_n from the exact scaling, with the groups G and S predicted
    // at u by interpolation between the trials of a bracket in u (else those of `x`), and G moved by the
    // affine d log G / d log(k_t/k_n) = 1/4 when w changes.
    auto scaled = [&](const Point& x, real u, real w, const Step* su) {
        MicroParameters p = x.p;
        p.strength_ratio = std::exp(u);
        p.stiffness_ratio = std::exp(w);
        real g = x.g, h = x.h;
        if (su && su->bracketed && std::abs(su->b->u - su->a->u) > 1e-12) {
            const real t = (u - su->a->u) / (su->b->u - su->a->u);
            g = su->a->g + t * (su->b->g - su->a->g);
            h = su->a->h + t * (su->b->h - su->a->h);
        }
        g += 0.25 * (w - x.w);
        p.normal_stiffness = T.youngs_modulus * stiffness_scale() / std::exp(g);
        p.tensile_strength = std::exp(level_star + std::log(strength_scale()) - h);
        return p;
    };

    MicroParameters p = pb.start;
    const long seed0 = pb.base_seed;
    bool done = false;
    std::string why, jump;
    say(fmt::format("calibrating the {}D rock '{}' to E = {:.4g} GPa, sigma_c = {:.4g} MPa, sigma_t = {:.4g} MPa ({}){}, tolerance {:.0f}%",
                    D, pb.rock, T.youngs_modulus / 1e9, T.compressive_strength / 1e6, T.tensile_strength / 1e6,
                    options.tensile_test == TensileTestKind::Brazilian ? "Brazilian" : "direct tension",
                    with_nu ? fmt::format(", nu = {:.3g}", *T.poisson_ratio) : std::string(), 100 * tol));
    for (int it = 0; it < options.max_iterations && !done; ++it) {
        const Evaluation e = evaluate_seeds(pb, p, seed0, fit_seeds, fmt::format("{:03d}-iteration{}", res.trials.size(), it));
        if (rbar == 0) rbar = e.mean_radius;
        record(p, e, it, "iteration", seed0);
        res.iterations = it + 1;
        const Point x = point_of(p, e.m);
        pts.push_back(x);
        if (within(e.m)) {
            res.status = CalibrationStatus::Converged;
            res.parameters = p;
            res.on_calibration_specimen = e.m;
            res.message = fmt::format("every target within {:.0f}% after {} iteration(s)", 100 * tol, it + 1);
            done = true;
            break;
        }
        // Has the ratio (or nu) stopped responding? The last step moved the ratio parameter toward the target
        // by at least x2 (x1.5), yet the miss did not shrink by a tenth and did not change sign.
        const real dq = q_star - x.q;
        const real dn = with_nu ? *T.poisson_ratio - x.n : 0.0;
        bool ratio_stuck = false, nu_stuck = false;
        if (pts.size() >= 2) {
            const Point& a = pts[pts.size() - 2];
            const real du = x.u - a.u, dqa = q_star - a.q;
            if (std::abs(du) >= std::log(2.0) - 1e-9 && du * dqa > 0 && dq * dqa > 0 && std::abs(dq) > 0.9 * std::abs(dqa) && std::abs(dq) > log_tol)
                ratio_stuck = true;
            const real dw = x.w - a.w, dna = with_nu ? *T.poisson_ratio - a.n : 0.0;
            // nu falls as k_t/k_n rises: a step toward the target has dw * dna < 0
            if (with_nu && std::abs(dw) >= std::log(1.5) - 1e-9 && dw * dna < 0 && dn * dna > 0 && std::abs(dn) > 0.9 * std::abs(dna) && std::abs(dn) > nu_tol)
                nu_stuck = true;
        }
        // The next ratios. A ratio already within half its tolerance is left alone (then only the scaling acts).
        Step su, sw;
        su.value = x.u, sw.value = x.w;
        if (std::abs(dq) > 0.5 * log_tol)
            su = step_toward(&Point::u, &Point::q, q_star, +1.0, 0.3, kMaxStepU, std::log(kStrengthRatioMin), std::log(kStrengthRatioMax));
        if (with_nu && std::abs(dn) > 0.5 * nu_tol)
            sw = step_toward(&Point::w, &Point::n, *T.poisson_ratio, -1.0, -0.25, kMaxStepW, std::log(kStiffnessRatioMin), std::log(kStiffnessRatioMax));
        const real du = su.value - x.u, dw = sw.value - x.w;
        // A bracket narrower than 0.2% of R_t/R_n that still holds the target: the ratio jumps across it (one
        // bond-breaking event more or less in this specimen), so no R_t/R_n gives it within the tolerance.
        if (su.bracketed && std::abs(su.b->u - su.a->u) < 2e-3 && std::abs(dq) > log_tol) {
            jump = fmt::format("sigma_c/sigma_t jumps from {:.4g} to {:.4g} between R_t/R_n = {:.5g} and {:.5g} (a bond-breaking event more or "
                               "less on this specimen), across the target {:.4g}; a larger specimen responds more smoothly. ",
                               std::exp(std::min(su.a->q, su.b->q)), std::exp(std::max(su.a->q, su.b->q)), std::exp(su.a->u),
                               std::exp(su.b->u), std::exp(q_star));
            break;
        }
        if (std::abs(dq) > log_tol && std::abs(du) < 1e-9 && !ratio_stuck && pts.size() >= 1 &&
            (x.u <= std::log(kStrengthRatioMin) + 1e-9 || x.u >= std::log(kStrengthRatioMax) - 1e-9))
            ratio_stuck = true;  // at a bound of R_t/R_n and the ratio still short
        if (with_nu && std::abs(dn) > nu_tol && std::abs(dw) < 1e-9 && !nu_stuck &&
            (x.w <= std::log(kStiffnessRatioMin) + 1e-9 || x.w >= std::log(kStiffnessRatioMax) - 1e-9))
            nu_stuck = true;
        if (ratio_stuck || nu_stuck) {
            // The best compromise: the trial whose ratio (and nu) came nearest, with E and the strength level
            // matched by the scaling (exact at fixed ratios).
            const Point* best = &pts.front();
            auto miss = [&](const Point& y) {
                return std::abs(q_star - y.q) / log_tol + (with_nu ? std::abs(*T.poisson_ratio - y.n) / nu_tol : 0.0);
            };
            for (const Point& y : pts)
                if (miss(y) < miss(*best)) best = &y;
            real q_lo = pts.front().q, q_hi = q_lo, n_lo = pts.front().n, n_hi = n_lo;
            real u_at_hi = pts.front().u, u_at_lo = u_at_hi, u_min = u_at_hi, u_max = u_at_hi;
            for (const Point& y : pts) {
                if (y.q > q_hi) q_hi = y.q, u_at_hi = y.u;
                if (y.q < q_lo) q_lo = y.q, u_at_lo = y.u;
                n_lo = std::min(n_lo, y.n), n_hi = std::max(n_hi, y.n);
                u_min = std::min(u_min, y.u), u_max = std::max(u_max, y.u);
            }
            if (ratio_stuck) {
                const bool above = dq > 0;
                why = fmt::format(
                    "cannot reach sigma_c/sigma_t = {:.3g}: {} {} no longer changes it (it gave {:.3g} to {:.3g} for {} "
                    "from {:.3g} to {:.3g}; {} at {} = {:.3g}). ",
                    std::exp(q_star), above ? "raising" : "lowering", ratio_name, std::exp(q_lo), std::exp(q_hi), ratio_name,
                    std::exp(u_min), std::exp(u_max),
                    above ? fmt::format("the largest is {:.3g}", std::exp(q_hi)) : fmt::format("the smallest is {:.3g}", std::exp(q_lo)),
                    ratio_name, std::exp(above ? u_at_hi : u_at_lo));
                if (!above)
                    why += "Below this the bonds fail in shear in both tests alike. ";
                else if (pb.start.parallel_bond)
                    why += "Once no bond fails in shear the failure is tension-controlled and the ratio saturates: the parallel bond "
                           "alone gave Potyondy & Cundall (2004) about 4; a higher ratio needs more (an interaction range that bonds "
                           "near neighbours, flat joints, clumps), or another radius multiplier or moment contribution. ";
                else
                    why += "Once no bond fails in shear the failure is tension-controlled and the ratio saturates: plain bonded "
                           "discs and spheres give sigma_c/sigma_t of only about 3-5 (Potyondy & Cundall 2004); a higher ratio "
                           "needs another contact model (the parallel bond, clumps, flat joints) or a denser, better-bonded packing. ";
            }
            if (nu_stuck) {
                real w_lo = pts.front().w, w_hi = w_lo;
                for (const Point& y : pts) w_lo = std::min(w_lo, y.w), w_hi = std::max(w_hi, y.w);
                why += fmt::format("cannot reach nu = {:.3g}: k_t/k_n from {:.3g} to {:.3g} gave nu from {:.3g} to {:.3g} (nu of bonded "
                                   "particles is set by k_t/k_n and stays below about 1/3 in 2D and 1/4 in 3D in the affine limit). ",
                                   *T.poisson_ratio, std::exp(w_lo), std::exp(w_hi), n_lo, n_hi);
            }
            res.status = CalibrationStatus::CannotReach;
            const MicroParameters pc = scaled(*best, best->u, best->w, nullptr);
            const bool exact_already =
                std::abs(best->m.youngs_modulus / T.youngs_modulus - 1) <= tol / 2 &&
                std::abs(0.5 * (std::log(best->m.compressive_strength) + std::log(best->m.tensile_strength)) - level_star) <= log_tol / 2;
            if (exact_already) {
                res.parameters = best->p;
                res.on_calibration_specimen = best->m;
            } else {
                const Evaluation ec = evaluate_seeds(pb, pc, seed0, fit_seeds, fmt::format("{:03d}-compromise", res.trials.size()));
                record(pc, ec, it, "compromise", seed0);
                res.parameters = pc;
                res.on_calibration_specimen = ec.m;
            }
            res.message = why + "Written: the best compromise, the trial nearest to the unreachable target with E and sqrt(sigma_c sigma_t) matched by the scaling.";
            done = true;
            break;
        }
        p = scaled(x, su.value, sw.value, &su);
    }
    if (!done) {
        const Point* best = &pts.front();
        for (const Point& y : pts)
            if (score(y.m) < score(best->m)) best = &y;
        res.status = CalibrationStatus::NotConverged;
        res.parameters = best->p;
        res.on_calibration_specimen = best->m;
        res.message = jump + fmt::format("Not within {:.0f}% after {} iteration(s){}; the best trial (index {}) is written, its worst "
                                         "error is {:.1f}%.",
                                         100 * tol, res.iterations, jump.empty() ? " (the iteration cap)" : "", best->trial,
                                         100 * tol * score(best->m));
    }
    say(fmt::format("{}: {}", status_name(res.status), res.message));

    // The calibrated parameters over the specimen seeds: a fixed number, or (auto) until the standard error
    // of every target's mean is below its tolerance.
    const bool auto_seeds = options.seeds == 0;
    const int max_seeds = auto_seeds ? std::max(kAutoSeedsMax, fit_seeds) : options.seeds;
    for (int s = 0; s < max_seeds; ++s) {
        const long seed = seed0 + s;
        MacroProperties m;
        bool reused = false;
        for (const auto& t : runs)
            if (t.seed == seed && t.p.normal_stiffness == res.parameters.normal_stiffness && t.p.tensile_strength == res.parameters.tensile_strength &&
                t.p.strength_ratio == res.parameters.strength_ratio && t.p.stiffness_ratio == res.parameters.stiffness_ratio)
                m = t.m, reused = true;
        if (!reused) {
            const Evaluation e = evaluate(pb, res.parameters, seed, fmt::format("{:03d}-verification-seed{}", res.trials.size(), seed));
            record(res.parameters, e, -1, "verification", seed);
            m = e.m;
        }
        res.per_seed.push_back(m);
        res.seeds.push_back(seed);
        seed_statistics(res, T, tol, nu_tol);
        if (auto_seeds && s + 1 >= std::max(kAutoSeedsMin, fit_seeds) &&
            std::all_of(res.scatter.begin(), res.scatter.end(), [](const auto& x) { return x.within_tolerance; }))
            break;
    }
    for (const auto& x : res.scatter)
        if (!x.within_tolerance)
            say(fmt::format("the standard error of {} over {} seeds is above the tolerance: about {} seeds would bring it below",
                            x.target, res.seeds.size(), x.seeds_needed));
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    write_output((fs::path(options.out_dir) / "calibrated_rock.toml").string(), calibrated_rock_toml(options, T, res));
    nlohmann::json j = res.to_json(T);
    j["dimension"] = D;
    j["rock_material"] = pb.rock;
    j["tensile_test"] = options.tensile_test == TensileTestKind::Brazilian ? "brazilian" : "direct tension";
    j["tolerance"] = tol;
    j["calibration_seeds"] = fit_seeds;
    j["on_calibration_specimen_note"] = fit_seeds > 1 ? "the mean over the calibration seeds" : "the first seed's specimen";
    j["starting_parameters"] = params_json(pb.start, D);
    j["parameters"] = params_json(res.parameters, D);
    j["starting_scenario"] = options.scenario_file.empty() ? std::string(D == 2 ? "built-in paper-compression" : "built-in 3D box") : options.scenario_file;
    j["method"] =
        "Safeguarded secant (regula falsi within a bracket, expanding search where flat) on log(sigma_c/sigma_t) in "
        "log(R_t/R_n), and on nu in log(k_t/k_n) when nu is a target; k_n and R_n set each iteration by the scaling "
        "E ~ k_n, sigma ~ R_n at fixed ratios (the first iteration is the scaling step). Each iteration runs one compression "
        "and one tension (or Brazilian) test on the first seed's specimen; the result is then run on every seed.";
    write_output((fs::path(options.out_dir) / "calibration.json").string(), j.dump(2) + '\n');
    return res;
}

}  // namespace rockdem
