// The strength envelope's fits recover the parameters of synthetic points exactly: Mohr-Coulomb's phi and c from
// sigma_1 = 2 c cos(phi)/(1 - sin phi) + (1 + sin phi)/(1 - sin phi) sigma_3, Hoek-Brown's m_i (and sigma_c)
// from sigma_1 = sigma_3 + sigma_c sqrt(m_i sigma_3 / sigma_c + 1).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/strength_envelope.hpp"
#include "core/error.hpp"

namespace rockdem {
namespace {

const std::vector<real> kSigma3 = {0, 5e6, 10e6, 20e6};

TEST(StrengthEnvelope, MohrCoulombRecoversPhiAndCohesion) {
    const real phi = 35 * std::numbers::pi / 180, c = 12e6;
    const real q = (1 + std::sin(phi)) / (1 - std::sin(phi)), ucs = 2 * c * std::cos(phi) / (1 - std::sin(phi));
    std::vector<real> sigma1;
    for (real s3 : kSigma3) sigma1.push_back(ucs + q * s3);
    const MohrCoulombFit f = fit_mohr_coulomb(kSigma3, sigma1);
    EXPECT_NEAR(f.friction_angle, phi, 1e-12);
    EXPECT_NEAR(f.cohesion, c, 1e-6);  // Pa
    EXPECT_NEAR(f.intercept, ucs, 1e-6);
    EXPECT_NEAR(f.slope, q, 1e-12);
    EXPECT_NEAR(f.sigma1(7e6), ucs + q * 7e6, 1e-5);
}

TEST(StrengthEnvelope, HoekBrownRecoversMiWithTheUcsGivenAndFitted) {
    const real ucs = 100e6, m_i = 25;
    std::vector<real> sigma1;
    for (real s3 : kSigma3) sigma1.push_back(s3 + ucs * std::sqrt(m_i * s3 / ucs + 1));
    const HoekBrownFit given = fit_hoek_brown(kSigma3, sigma1, ucs);
    EXPECT_TRUE(given.ucs_given);
    EXPECT_NEAR(given.m_i, m_i, 1e-9);
    EXPECT_NEAR(given.sigma1(20e6), sigma1[3], 1e-5);
    // Without sigma_c (and without the point at 0): Hoek's regression finds both.
    const std::vector<real> s3(kSigma3.begin() + 1, kSigma3.end()), s1(sigma1.begin() + 1, sigma1.end());
    const HoekBrownFit fitted = fit_hoek_brown(s3, s1, 0);
    EXPECT_FALSE(fitted.ucs_given);
    EXPECT_NEAR(fitted.ucs, ucs, 1e-4);
    EXPECT_NEAR(fitted.m_i, m_i, 1e-9);
}

TEST(StrengthEnvelope, FitsNeedTwoConfinements) {
    EXPECT_THROW(fit_mohr_coulomb({5e6, 5e6}, {80e6, 81e6}), InputError);
    EXPECT_THROW(fit_hoek_brown({0}, {60e6}, 60e6), InputError);
    EXPECT_THROW(fit_hoek_brown({5e6}, {80e6}, 0), InputError);
}

}  // namespace
}  // namespace rockdem
