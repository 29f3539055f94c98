// The strength envelope command (`rockdem strength-envelope`): a biaxial (2D) or triaxial (3D) scenario run at
// several confining pressures (a sweep of scenario.confining_pressure, scenario/sweep.hpp), its peaks sigma_1
// fitted by Mohr-Coulomb (phi, c) and Hoek-Brown (m_i) (analysis/strength_envelope.hpp).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/strength_envelope.hpp"

namespace rockdem {

/// "0,5e6,10e6" into confining pressures [Pa]: numbers >= 0, at least two different ones (InputError naming
/// --confinements otherwise).
std::vector<real> parse_confinements(const std::string& text);

/// One point of the envelope: a run's confining pressure sigma_3 and its peak axial stress sigma_1 [Pa].
struct EnvelopePoint {
    real sigma3 = 0, sigma1 = 0;
    std::string run;  ///< the run's folder
};

/// The fits of the points (Hoek-Brown's sigma_c: the peak at sigma_3 = 0 where there is one, else fitted), and
/// envelope.csv, envelope.json and envelope.png (sigma_1 against sigma_3 with both fits) in out_dir. Returns
/// envelope.json's content.
nlohmann::json write_envelope(const std::vector<EnvelopePoint>& points, int dimension, const std::string& out_dir);

/// Runs the scenario (scenario.type "biaxial" or "triaxial", InputError otherwise) at each confining pressure
/// into out_dir/run_NNN/ (with sweep.csv, sweep.json), then write_envelope. `overrides` apply to every run.
nlohmann::json run_strength_envelope(const std::string& scenario_text, const std::string& file_name,
                                     const std::vector<real>& confinements, const std::vector<std::string>& overrides,
                                     const std::string& out_dir, bool quiet);

}  // namespace rockdem
