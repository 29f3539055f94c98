#include "analysis/stress_strain.hpp"

namespace rockdem {

real least_squares_slope(const std::vector<real>& x, const std::vector<real>& y) {
    const std::size_t n = x.size();
    if (n < 2) return 0;
    real mx = 0, my = 0;
    for (std::size_t k = 0; k < n; ++k) mx += x[k] / real(n), my += y[k] / real(n);
    real sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < n; ++k) sxx += (x[k] - mx) * (x[k] - mx), sxy += (x[k] - mx) * (y[k] - my);
    return sxx > 0 ? sxy / sxx : 0.0;
}

CurveReading read_curve(const std::vector<CurvePoint>& curve, real low, real high) {
    CurveReading r;
    r.window_low = low, r.window_high = high;
    for (std::size_t k = 0; k < curve.size(); ++k)
        if (curve[k].stress > r.peak_stress) r.peak_stress = curve[k].stress, r.strain_at_peak = curve[k].axial_strain, r.peak_index = k;
    std::vector<real> strain, stress, lateral;
    for (std::size_t k = 0; k <= r.peak_index && k < curve.size(); ++k) {
        const real s = curve[k].stress;
        if (s >= low * r.peak_stress && s <= high * r.peak_stress) {
            strain.push_back(curve[k].axial_strain);
            stress.push_back(s);
            lateral.push_back(curve[k].lateral_strain);
        }
    }
    r.window_points = strain.size();
    r.youngs_modulus = least_squares_slope(strain, stress);
    r.poisson_ratio = least_squares_slope(strain, lateral);
    return r;
}

}  // namespace rockdem
