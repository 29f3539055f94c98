// The strength envelope of a rock: the peak axial stress sigma_1 of confined compression tests against their
// confining pressure sigma_3 (compression positive, Pa), fitted by the two criteria rock mechanics uses.
//   Mohr-Coulomb:  sigma_1 = sigma_c,fit + q sigma_3,  q = (1 + sin phi) / (1 - sin phi),
//                  c = sigma_c,fit (1 - sin phi) / (2 cos phi)   (from sigma_c,fit = 2 c cos phi / (1 - sin phi));
//   Hoek-Brown (intact rock): sigma_1 = sigma_3 + sigma_c sqrt(m_i sigma_3 / sigma_c + 1),
//                  i.e. (sigma_1 - sigma_3)^2 = sigma_c^2 + m_i sigma_c sigma_3, linear in sigma_3 (Hoek & Brown 1997).
#pragma once

#include <vector>

#include "core/vec.hpp"

namespace rockdem {

struct MohrCoulombFit {
    real intercept = 0;       ///< sigma_c,fit: the line's sigma_1 at sigma_3 = 0 [Pa]
    real slope = 0;           ///< q = d sigma_1 / d sigma_3
    real friction_angle = 0;  ///< phi = asin((q - 1) / (q + 1)) [rad] (NaN for q <= 0)
    real cohesion = 0;        ///< c [Pa]
    real sigma1(real sigma3) const { return intercept + slope * sigma3; }
};

/// Least squares of sigma_1 = intercept + q sigma_3 over the points; needs two distinct sigma_3 (InputError).
MohrCoulombFit fit_mohr_coulomb(const std::vector<real>& sigma3, const std::vector<real>& sigma1);

struct HoekBrownFit {
    real ucs = 0;        ///< sigma_c [Pa]
    real m_i = 0;
    bool ucs_given = false;  ///< sigma_c given (the unconfined test's peak), not fitted
    real sigma1(real sigma3) const;
};

/// m_i (and sigma_c when `ucs` <= 0) by least squares of y = (sigma_1 - sigma_3)^2 against sigma_3: with sigma_c
/// given, y - sigma_c^2 = m_i sigma_c sigma_3 through the origin (needs a point with sigma_3 > 0); without, Hoek's
/// regression y = sigma_c^2 + m_i sigma_c sigma_3 (needs two distinct sigma_3 and a positive intercept). InputError
/// when the points do not allow the fit.
HoekBrownFit fit_hoek_brown(const std::vector<real>& sigma3, const std::vector<real>& sigma1, real ucs);

}  // namespace rockdem
