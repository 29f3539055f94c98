// The analytical cutting models, Eqs. (1)-(2), against the paper's worked numbers (section 7) and the
// corrected Nishimatsu figures of VALIDATION.md section 0.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/analytical.hpp"
#include "core/error.hpp"

using namespace rockdem;

namespace {
constexpr real kSigmaT = 12.7e6, kSigmaC = 60e6, kDepth = 0.03, kWidth = 1.0;
const real kRake = degrees_to_radians(30.0);
}  // namespace

TEST(Analytical, EvansGivesThePapersForce) {
    // Paper, section 7: 2 * 12.7e6 * 0.03 * 1 * sin 30 / (1 - sin 30) = 0.762e6 N per metre.
    EXPECT_NEAR(evans_cutting_force(kSigmaT, kDepth, kWidth, kRake), 0.762e6, 1.0);
}

TEST(Analytical, EvansTrendWithRakeAngle) {
    // VALIDATION T2: Evans F_c [MN/m] at -10, 0, 10, 20, 40 degrees.
    const real expected[] = {2.50, 1.84, 1.37, 1.03, 0.558};
    const real rakes[] = {-10, 0, 10, 20, 40};
    for (int k = 0; k < 5; ++k)
        EXPECT_NEAR(evans_cutting_force(kSigmaT, kDepth, kWidth, degrees_to_radians(rakes[k])) / 1e6, expected[k], 0.006)
            << "rake " << rakes[k];
}

TEST(Analytical, ShearStrengthApproximation) {
    // tau_u = 12.7 * 60 / (2 sqrt(12.7 (60 - 38.1))) MPa = 22.85 MPa.
    EXPECT_NEAR(shear_strength_from(kSigmaC, kSigmaT), 22.8455e6, 1e3);
    EXPECT_THROW(shear_strength_from(30e6, 12.7e6), InputError);  // sigma_c < 3 sigma_t: undefined
}

TEST(Analytical, NishimatsuWithThePapersTypedInPhi) {
    // The paper's 0.69 MN follows only with phi = 16 deg entered: 0.695 MN with phi_rt = 17 deg,
    // 0.691 MN with phi_rt = atan(0.3) = 16.70 deg.
    const real tau = shear_strength_from(kSigmaC, kSigmaT);
    EXPECT_NEAR(nishimatsu_cutting_force(tau, kDepth, kWidth, kRake, degrees_to_radians(16), degrees_to_radians(17), 1.0),
                0.6952e6, 0.0005e6);
    EXPECT_NEAR(nishimatsu_cutting_force(tau, kDepth, kWidth, kRake, degrees_to_radians(16), std::atan(0.3), 1.0), 0.6914e6,
                0.0005e6);
}

TEST(Analytical, NishimatsuWithThePapersPhiFormula) {
    // arctan((60^2 - 12.7^2)/(4 * 60 * 12.7)) = 48.45 deg, not the paper's 16 deg; then F = 1.08 MN (phi_rt 17).
    const real phi = internal_friction_angle_paper(kSigmaC, kSigmaT);
    EXPECT_NEAR(radians_to_degrees(phi), 48.45, 0.01);
    const real tau = shear_strength_from(kSigmaC, kSigmaT);
    EXPECT_NEAR(nishimatsu_cutting_force(tau, kDepth, kWidth, kRake, phi, degrees_to_radians(17), 1.0) / 1e6, 1.082, 0.002);
    // The Mohr-Coulomb angle asin((sc - st)/(sc + st)) = 40.6 deg gives 0.969 MN.
    const real phi_mc = internal_friction_angle_mohr_coulomb(kSigmaC, kSigmaT);
    EXPECT_NEAR(radians_to_degrees(phi_mc), 40.59, 0.01);
    EXPECT_NEAR(nishimatsu_cutting_force(tau, kDepth, kWidth, kRake, phi_mc, degrees_to_radians(17), 1.0) / 1e6, 0.969, 0.002);
}
