// The pictures each test writes into its output folder (like the paper's figures 5-8): the failure mode
// (particles coloured by broken bonds or by fragment, cracks marked, tools drawn) and the curves
// (stress-strain for the laboratory tests; cutting and normal force with the analytical forces).
#pragma once

#include <string>
#include <vector>

#include "engine/tool_wear.hpp"
#include "engine/world.hpp"

namespace rockdem {

/// failure_mode.png and stress_strain.png of a laboratory test (its stress axis labelled `stress_label`).
template <int D>
void write_lab_test_pictures(const std::string& dir, const World<D>& world, const std::string& test_name,
                             const std::vector<double>& strain, const std::vector<double>& stress, double youngs_modulus,
                             const std::string& stress_label = "stress [MPa]");

/// force_history.png (cutting and normal force against time, with Evans and Nishimatsu as dashed lines)
/// and failure_mode.png (particles by fragment, the tool drawn).
template <int D>
void write_cutting_pictures(const std::string& dir, const World<D>& world, const std::vector<double>& time,
                            const std::vector<double>& cutting_force, const std::vector<double>& normal_force,
                            double evans_force, double nishimatsu_force, double nishimatsu_force_phi16);

/// The tool's wear: 2D wear_profile.png (the profile, each segment coloured by its wear depth, and the worn
/// profile with the depths magnified to be seen); 3D wear_map.png (the tool mesh coloured by the wear depth of
/// each triangle, seen from the front, +x, and from below).
template <int D>
void write_wear_picture(const std::string& dir, const World<D>& world, const ToolWear<D>& wear);

}  // namespace rockdem
