// Small scenario texts that several tests run.
#pragma once

#include <string>

namespace rockdem::test {

// A small bonded block of 190 discs cut by a fast tool: contacts with the tool, bond breaks and neighbour
// rebuilds within a few hundred steps.
inline const std::string kSmallCut2D = R"([simulation]
dimension = 2
steps = 700
output_interval = 40

[scenario]
type = "cutting"
depth = 0.005
speed = 20.0
start_gap = 1e-5
fragment_interval = 50

[specimen]
material = "rock"
size = [0.02, 0.02]
radius_min = 0.0006
radius_max = 0.0009
count = 190
seed = 3

[[materials]]
name = "rock"
density = 2650.0
translational_damping = 0.1

[[interactions]]
materials = ["rock", "rock"]
normal_stiffness = 2e10
shear_stiffness = 2e10
friction_coefficient = 0.5
bond_tensile_strength = 1e5
bond_shear_strength = 1e6
)";

}  // namespace rockdem::test
