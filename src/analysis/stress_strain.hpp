// Reading a laboratory stress-strain curve: the peak, and Young's modulus as the slope of the pre-peak
// curve over a stated window of the peak stress (ISRM's tangent modulus at 50% of peak, E_t50, is the
// least-squares slope between 40% and 60% of the peak), with Poisson's ratio on the same window.
#pragma once

#include <vector>

#include "core/vec.hpp"

namespace rockdem {

struct CurvePoint {
    real axial_strain = 0;    ///< compression (or extension in tension) positive
    real lateral_strain = 0;  ///< expansion positive
    real stress = 0;          ///< compression (or tension in tension tests) positive [Pa]
};

struct CurveReading {
    real peak_stress = 0;
    real strain_at_peak = 0;
    std::size_t peak_index = 0;
    real youngs_modulus = 0;  ///< slope of stress against axial strain on the window [Pa]
    real poisson_ratio = 0;   ///< -d(lateral contraction)/d(axial) = d(lateral expansion)/d(axial strain) on the window
    real window_low = 0.4, window_high = 0.6;  ///< as fractions of the peak stress
    std::size_t window_points = 0;
};

/// Least-squares slope of y against x. Returns 0 with fewer than 2 distinct x.
real least_squares_slope(const std::vector<real>& x, const std::vector<real>& y);

/// Peak, and E and nu fitted on the pre-peak points whose stress lies in [low, high] x peak.
CurveReading read_curve(const std::vector<CurvePoint>& curve, real low = 0.4, real high = 0.6);

}  // namespace rockdem
