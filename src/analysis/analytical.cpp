#include "analysis/analytical.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace rockdem {

real degrees_to_radians(real degrees) { return degrees * std::numbers::pi / 180.0; }
real radians_to_degrees(real radians) { return radians * 180.0 / std::numbers::pi; }

real evans_cutting_force(real tensile_strength, real depth, real width, real rake_angle) {
    const real s = std::sin(0.5 * (0.5 * std::numbers::pi - rake_angle));
    return 2.0 * tensile_strength * depth * width * s / (1.0 - s);  // Eq. (1)
}

real nishimatsu_cutting_force(real shear_strength, real depth, real width, real rake_angle, real internal_friction_angle,
                              real rock_tool_friction_angle, real stress_distribution_factor) {
    const real denominator = (stress_distribution_factor + 1.0) *
                             (1.0 - std::sin(rock_tool_friction_angle + internal_friction_angle - rake_angle));
    if (!(denominator > 0))
        throw InputError("", "nishimatsu", "1 - sin(phi_rt + phi - alpha) must be > 0 (phi_rt + phi - alpha < 90 deg)");
    return 2.0 * shear_strength * depth * width * std::cos(internal_friction_angle) / denominator;  // Eq. (2)
}

real shear_strength_from(real compressive_strength, real tensile_strength) {
    if (!(compressive_strength > 3.0 * tensile_strength) || !(tensile_strength > 0))
        throw InputError("", "shear_strength",
                         fmt::format("the paper's tau_u approximation needs sigma_c > 3 sigma_t > 0 (got sigma_c = {:g} Pa, "
                                     "sigma_t = {:g} Pa)",
                                     compressive_strength, tensile_strength));
    return tensile_strength * compressive_strength /
           (2.0 * std::sqrt(tensile_strength * (compressive_strength - 3.0 * tensile_strength)));
}

real internal_friction_angle_paper(real compressive_strength, real tensile_strength) {
    return std::atan((compressive_strength * compressive_strength - tensile_strength * tensile_strength) /
                     (4.0 * compressive_strength * tensile_strength));
}

real internal_friction_angle_mohr_coulomb(real compressive_strength, real tensile_strength) {
    return std::asin((compressive_strength - tensile_strength) / (compressive_strength + tensile_strength));
}

}  // namespace rockdem
