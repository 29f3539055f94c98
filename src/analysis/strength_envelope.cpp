#include "analysis/strength_envelope.hpp"

#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.hpp"

namespace rockdem {

namespace {

/// Least squares of y = a + b x: {a, b}; needs two distinct x.
std::array<real, 2> fit_line(const std::vector<real>& x, const std::vector<real>& y, const char* what) {
    const std::size_t n = x.size();
    real mx = 0, my = 0;
    for (std::size_t k = 0; k < n; ++k) mx += x[k] / real(n), my += y[k] / real(n);
    real sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < n; ++k) sxx += (x[k] - mx) * (x[k] - mx), sxy += (x[k] - mx) * (y[k] - my);
    if (n != y.size() || !(sxx > 0))
        throw InputError("", what, fmt::format("the fit needs points at two different confining pressures at least ({} given)", n));
    const real b = sxy / sxx;
    return {my - b * mx, b};
}

}  // namespace

MohrCoulombFit fit_mohr_coulomb(const std::vector<real>& sigma3, const std::vector<real>& sigma1) {
    const auto [a, q] = fit_line(sigma3, sigma1, "mohr_coulomb");
    MohrCoulombFit f;
    f.intercept = a, f.slope = q;
    f.friction_angle = q > 0 ? std::asin((q - 1) / (q + 1)) : std::numeric_limits<real>::quiet_NaN();
    f.cohesion = a * (1 - std::sin(f.friction_angle)) / (2 * std::cos(f.friction_angle));
    return f;
}

real HoekBrownFit::sigma1(real sigma3) const {
    return sigma3 + ucs * std::sqrt(m_i * sigma3 / ucs + 1);
}

HoekBrownFit fit_hoek_brown(const std::vector<real>& sigma3, const std::vector<real>& sigma1, real ucs) {
    std::vector<real> y(sigma3.size());
    for (std::size_t k = 0; k < y.size(); ++k) y[k] = (sigma1[k] - sigma3[k]) * (sigma1[k] - sigma3[k]);
    HoekBrownFit f;
    if (ucs > 0) {
        f.ucs = ucs, f.ucs_given = true;
        real sxy = 0, sxx = 0;
        for (std::size_t k = 0; k < y.size(); ++k) sxy += sigma3[k] * (y[k] - ucs * ucs), sxx += sigma3[k] * sigma3[k];
        if (!(sxx > 0)) throw InputError("", "hoek_brown", "m_i needs a point at a confining pressure above 0");
        f.m_i = sxy / (sxx * ucs);
        return f;
    }
    const auto [intercept, slope] = fit_line(sigma3, y, "hoek_brown");
    if (!(intercept > 0))
        throw InputError("", "hoek_brown", fmt::format("Hoek's regression gives sigma_c^2 = {:g} Pa^2, not above 0: the points fit no Hoek-Brown envelope", intercept));
    f.ucs = std::sqrt(intercept);
    f.m_i = slope / f.ucs;
    return f;
}

}  // namespace rockdem
