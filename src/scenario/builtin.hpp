// Built-in scenarios: the paper's set-ups as complete scenario files, listed by `rockdem list`, written out
// by `rockdem show NAME`, and run by `rockdem run NAME` (`rockdem run` alone runs paper-cutting).
#pragma once

#include <string>
#include <vector>

namespace rockdem {

struct BuiltinScenario {
    std::string name;
    std::string description;
    std::string text;  ///< the scenario file (TOML)
};

const std::vector<BuiltinScenario>& builtin_scenarios();
/// The paper's rock (section 6) as [[materials]] "rock" and its [[interactions]] block: k_n = k_t = 20 GPa,
/// mu = 0.839, R_n = 0.1 MN/m, R_t = 1 MN/m, alpha = 0.2; shared by the built-ins and the tests.
const char* paper_rock_toml();
/// The paper's sandstone calibrated for spheres of radii 1-1.5 mm (docs/calibration.md) as [[materials]]
/// "rock" and its [[interactions]]: k_n = k_t = 5.061e7 N/m, mu = 0.839, R_n = 125.7 N, R_t = 40 R_n.
const char* rock_3d_toml();

/// nullptr if there is no built-in of that name.
const BuiltinScenario* find_builtin_scenario(const std::string& name);

}  // namespace rockdem
