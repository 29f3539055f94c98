// Automatic calibration of the micro-parameters (issue 4, paper section 6, which did it by trial and error):
// find k_n, k_t/k_n, R_n and R_t/R_n of the rock-rock bond so that the simulated laboratory tests give the
// target E, sigma_c, sigma_t (and nu, when asked), running the tests itself.
//
// The inverse analysis works in the dimensionless groups of VALIDATION section 0 (2D; in 3D E ~ k/r and
// sigma ~ R/r^2). The linear elastic-brittle contact law makes the response exactly homogeneous:
//   E / k_n            = G(k_t/k_n, R_t/R_n)        (at fixed k_t/k_n, E is proportional to k_n)
//   sigma r / R_n      = S(k_t/k_n, R_t/R_n)        (strengths are proportional to R_n, independent of k_n)
//   sigma_c / sigma_t  = Q(k_t/k_n, R_t/R_n)        (set by R_t/R_n: shear against tensile bond failure)
//   nu                 = N(k_t/k_n, R_t/R_n)        (set mainly by k_t/k_n)
// So each iteration (one compression and one tension test on the calibration specimen):
//   1. measures the groups at the current ratios;
//   2. moves u = log(R_t/R_n) to bring log(sigma_c/sigma_t) to its target (and w = log(k_t/k_n) for nu, when
//      nu is a target) by a safeguarded secant: regula falsi inside the tightest bracket of the trials so
//      far, else a secant through the last two trials (a physical guess at first), an expanding search
//      where the response is flat, capped at x4 (x2) a step and kept within bounds. A bracket is kept
//      because the simulated response is only piecewise smooth: bond breaks are discrete events;
//   3. sets k_n and R_n by the scaling: k_n = E* / G, R_n = sqrt(sigma_c* sigma_t*) r / sqrt(S_c S_t), with
//      G and S taken at the new ratios (interpolated within the bracket). The first iteration is therefore
//      the plain scaling step.
// The homogeneity is exact only at small strains: the break strain R_n/(k_n r) also matters a little, which
// the iteration absorbs.
// It stops when every target is within the tolerance on the calibration specimen, or says that it cannot:
// a ratio sigma_c/sigma_t that no R_t/R_n gives (plain bonded discs and spheres saturate at about 3-5, once
// the failure is tension-controlled; PC2004), or a nu outside what k_t/k_n gives. Then it still writes the
// best compromise (the reachable ratio nearest to the target, with E and the strength level matched).
// The iterations are capped; the calibrated parameters are then run on `seeds` specimens (seed, seed+1,
// ...), by default as many as it takes for the standard error of every target's mean to fall below the
// tolerance, and the macro properties are reported as mean, spread and standard error.
//
// The parallel bond (contact/parallel_bond.hpp; the starting scenario's rock-rock pair has model =
// "parallel_bond") is calibrated the same way, its response being homogeneous in the same sense: scaling all
// four stiffnesses (k_n, k_t of the linear springs, kb_n, kb_s of the patch) together scales E, and scaling
// sigma_c and c together scales the strengths. So the iteration's "k_n" moves the four stiffnesses at their
// starting proportions (kb_n / k_n kept: E sets kb_n), its "R_n" is the bond's sigma_c and its "R_t/R_n" is
// c / sigma_c (set by sigma_c/sigma_t, as R_t/R_n is for the paper's bond); with a target nu, k_t/k_n and
// kb_s/kb_n move together. The radius multiplier, the moment contribution and the bond friction angle keep
// their starting values, and the strength group is sigma / sigma_c (both stresses) in 2D and 3D.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/vec.hpp"

namespace rockdem {

struct CalibrationTargets {
    real youngs_modulus = 0;            ///< E [Pa]
    real compressive_strength = 0;      ///< sigma_c [Pa]
    real tensile_strength = 0;          ///< sigma_t [Pa]
    std::optional<real> poisson_ratio;  ///< nu; when absent, k_t/k_n keeps its starting value
};

/// Which test gives sigma_t: direct tension (as the paper's check, default) or Brazilian (2D only).
enum class TensileTestKind { Direct, Brazilian };

/// The rock-rock interaction being calibrated: the paper's bond, or the parallel bond (`parallel_bond`). 2D: k in
/// Pa (N/m per m), R in N/m; 3D: k in N/m, R in N. The parallel bond's sigma_c and c are stresses [Pa], its kb_n
/// and kb_s stiffnesses per unit area [Pa/m].
struct MicroParameters {
    bool parallel_bond = false;  ///< the starting scenario's rock-rock pair has model = "parallel_bond"
    real normal_stiffness = 0;   ///< k_n (the parallel bond: of its linear contact springs)
    real stiffness_ratio = 1;    ///< k_t / k_n (the parallel bond: kb_s / kb_n moves with it, bond_shear_factor)
    real tensile_strength = 0;   ///< R_n (the parallel bond: sigma_c [Pa])
    real strength_ratio = 10;    ///< R_t / R_n (the parallel bond: c / sigma_c)
    real friction = 0;           ///< mu (kept at its starting value)
    real bond_stiffness_ratio = 0;  ///< the parallel bond: kb_n / k_n [1/m] (3D: 1/m^2), kept at its starting value
    real bond_shear_factor = 1;     ///< the parallel bond: (kb_s / kb_n) / (k_t / k_n), kept at its starting value
    real shear_stiffness() const { return stiffness_ratio * normal_stiffness; }
    real shear_strength() const { return strength_ratio * tensile_strength; }  ///< R_t (the parallel bond: c)
    real bond_normal_stiffness() const { return bond_stiffness_ratio * normal_stiffness; }  ///< kb_n [Pa/m]
    real bond_shear_stiffness() const { return bond_shear_factor * stiffness_ratio * bond_normal_stiffness(); }  ///< kb_s
};

/// The parameters in one line, with their names and units ("k_n = ..., R_n = ..." or the parallel bond's).
std::string micro_parameters_line(const MicroParameters& p, int dimension);

/// What one compression and one tension (or Brazilian) test give.
struct MacroProperties {
    real youngs_modulus = 0;        ///< E_t50 of the compression test [Pa]
    real poisson_ratio = 0;
    real compressive_strength = 0;  ///< [Pa]
    real strain_at_peak = 0;        ///< compression
    real tensile_strength = 0;      ///< [Pa]
};

/// The bounds of the verification seeds that `seeds = 0` (auto) runs.
constexpr int kAutoSeedsMin = 5, kAutoSeedsMax = 40;

struct CalibrationOptions {
    /// The starting scenario (TOML): [specimen], [[materials]] and [[interactions]] (with the rock-rock pair of
    /// the specimen's material, bond strengths > 0); [simulation] and [scenario] are optional (loading_speed,
    /// ramp_time, max_strain, side_band are taken from [scenario]); `include` is honoured.
    std::string scenario_text;
    std::string scenario_file;   ///< its path, for includes and relative file names ("" for built-in text)
    int dimension = 0;           ///< 2 or 3; 0: the scenario's. A value that contradicts the scenario is an error.
    /// Specimens the result is verified on (seed, seed+1, ...). 0 (default, `--seeds auto`): as many as it
    /// takes for the standard error of the mean of every target to be below the tolerance (of the target),
    /// from kAutoSeedsMin up to kAutoSeedsMax.
    int seeds = 0;
    /// Specimens each iteration is run on (the first ones of the verification seeds); the iteration fits the
    /// mean of their macro properties. 1 (default): calibrate on the first specimen alone, which is cheap but
    /// carries that specimen's own deviation (a few % in 2D at 2100 discs, up to 10% in a small 3D box).
    int calibration_seeds = 1;
    TensileTestKind tensile_test = TensileTestKind::Direct;
    real tolerance = 0.05;       ///< relative, on every target (nu: max(tolerance |nu*|, 0.01) absolute)
    int max_iterations = 10;     ///< iterations (each one compression + one tension test) before giving up
    int threads = 1;             ///< OpenMP threads of each simulated test
    std::string out_dir = "runs/calibration";
    bool keep_trial_files = true;  ///< keep each test's output folder under out_dir/trials
    std::function<void(const std::string&)> log;  ///< one line per trial (may be empty)
};

enum class CalibrationStatus { Converged, CannotReach, NotConverged };

struct CalibrationTrial {
    int index = 0;
    int iteration = 0;       ///< -1 for the verification runs
    std::string purpose;     ///< "iteration", "compromise", "verification"
    long seed = 0;
    MicroParameters parameters;
    MacroProperties results;
    nlohmann::json detail;   ///< groups, errors, per-test wall time and folders
    double seconds = 0;
};

struct CalibrationResult {
    CalibrationStatus status = CalibrationStatus::NotConverged;
    int dimension = 2;                 ///< of the starting scenario
    std::string message;               ///< what happened, and why when it could not reach the targets
    MicroParameters parameters;        ///< calibrated (or the best compromise)
    MacroProperties on_calibration_specimen;
    std::vector<MacroProperties> per_seed;  ///< the verification, seed by seed (the first: the calibration specimen)
    std::vector<long> seeds;
    MacroProperties mean, spread;      ///< over the seeds; spread = sample standard deviation
    MacroProperties standard_error;    ///< of the mean over the seeds: spread / sqrt(seeds)
    /// Per target ("youngs_modulus", "compressive_strength", "tensile_strength", "poisson_ratio" when it is
    /// one): whether the standard error of the mean is below the tolerance, and the seeds it would take.
    struct SeedScatter {
        std::string target;
        bool within_tolerance = false;
        int seeds_needed = 0;  ///< (spread / tolerance)^2, rounded up
    };
    std::vector<SeedScatter> scatter;
    int iterations = 0;
    int simulated_tests = 0;
    double seconds = 0;
    std::vector<CalibrationTrial> trials;
    nlohmann::json to_json(const CalibrationTargets& targets) const;
};

/// Runs the calibration and writes out_dir/calibrated_rock.toml, out_dir/calibration.json and
/// out_dir/trials/. Throws InputError for unusable input (no specimen, no rock-rock bond, a 3D Brazilian,
/// targets that are not positive).
CalibrationResult calibrate(const CalibrationTargets& targets, const CalibrationOptions& options);

/// One compression and one tension (or Brazilian) test of `parameters` on the starting scenario's specimen
/// with the given seed (the test kind of options). Used by calibrate(), and by tests to make targets.
MacroProperties simulate_macro_properties(const CalibrationOptions& options, const MicroParameters& parameters,
                                          long seed);

/// The starting parameters read from the starting scenario.
MicroParameters starting_parameters(const CalibrationOptions& options);

/// A starting scenario when none is given: 2D, the built-in paper-compression (the paper's specimen and
/// micro-parameters); 3D, a 30 mm box of about 1900 spheres of radii 1-1.5 mm (solid fraction 0.6).
std::string default_calibration_scenario(int dimension);

/// The [[materials]] and [[interactions]] blocks of the calibrated rock, to `include` in a scenario.
std::string calibrated_rock_toml(const CalibrationOptions& options, const CalibrationTargets& targets,
                                 const CalibrationResult& result);

const char* status_name(CalibrationStatus s);

/// One line: for each target, whether the standard error over the seeds is below the tolerance, and else
/// about how many seeds would bring it below.
std::string seed_scatter_line(const CalibrationResult& result, real tolerance);

}  // namespace rockdem
