#include "scenario/strength_envelope.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "analysis/analytical.hpp"
#include "core/error.hpp"
#include "io/output.hpp"
#include "io/picture.hpp"
#include "scenario/scenario_file.hpp"
#include "scenario/sweep.hpp"

namespace rockdem {

std::vector<real> parse_confinements(const std::string& text) {
    std::vector<real> values;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = std::min(text.find(',', start), text.size());
        const std::string item = text.substr(start, end - start);
        real v = 0;
        const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
        if (item.empty() || ec != std::errc() || ptr != item.data() + item.size() || !std::isfinite(v))
            throw InputError("--confinements", text, fmt::format("'{}' is not a number (expected sigma_3 in Pa, e.g. 0,5e6,10e6)", item));
        if (!(v >= 0)) throw InputError("--confinements", text, fmt::format("{:g} Pa is outside [0, inf) Pa", v));
        values.push_back(v);
        start = end + 1;
    }
    std::vector<real> distinct = values;
    std::sort(distinct.begin(), distinct.end());
    if (std::unique(distinct.begin(), distinct.end()) - distinct.begin() < 2)
        throw InputError("--confinements", text, "the fits need at least two different confining pressures");
    return values;
}

nlohmann::json write_envelope(const std::vector<EnvelopePoint>& points, int dimension, const std::string& out_dir) {
    std::vector<real> sigma3, sigma1;
    real ucs = 0;  // the unconfined peak, where there is one
    for (const EnvelopePoint& p : points) {
        sigma3.push_back(p.sigma3), sigma1.push_back(p.sigma1);
        if (p.sigma3 == 0) ucs = std::max(ucs, p.sigma1);
    }
    const MohrCoulombFit mc = fit_mohr_coulomb(sigma3, sigma1);
    const HoekBrownFit hb = fit_hoek_brown(sigma3, sigma1, ucs);

    nlohmann::json j;
    j["points"] = nlohmann::json::array();
    std::string csv = "confining_pressure [Pa],peak_stress [Pa],peak_deviatoric_stress [Pa],mohr_coulomb_peak_stress [Pa],"
                      "hoek_brown_peak_stress [Pa],run\n";
    for (const EnvelopePoint& p : points) {
        j["points"].push_back({{"confining_pressure", p.sigma3}, {"peak_stress", p.sigma1},
                               {"peak_deviatoric_stress", p.sigma1 - p.sigma3}, {"run", p.run}});
        csv += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", p.sigma3, p.sigma1, p.sigma1 - p.sigma3, mc.sigma1(p.sigma3),
                           hb.sigma1(p.sigma3), p.run);
    }
    j["mohr_coulomb"] = {{"friction_angle_deg", radians_to_degrees(mc.friction_angle)},
                         {"cohesion", mc.cohesion},
                         {"intercept", mc.intercept},
                         {"slope", mc.slope},
                         {"equation", "sigma_1 = intercept + slope sigma_3, slope = (1 + sin phi)/(1 - sin phi), "
                                      "cohesion = intercept (1 - sin phi)/(2 cos phi); least squares over the points"}};
    j["hoek_brown"] = {{"m_i", hb.m_i},
                       {"ucs", hb.ucs},
                       {"ucs_source", hb.ucs_given ? "the peak at confining_pressure 0" : "Hoek's regression (no point at 0)"},
                       {"equation", "sigma_1 = sigma_3 + ucs sqrt(m_i sigma_3 / ucs + 1); least squares of (sigma_1 - sigma_3)^2 "
                                    "against sigma_3"}};
    j["units"] = dimension == 2 ? "Pa; 2D: stresses of forces per metre of thickness over lengths" : "Pa";
    write_output(out_dir + "/envelope.csv", csv);
    write_output(out_dir + "/envelope.json", j.dump(2) + '\n');

    // envelope.png: the peaks and the two fits, sigma_1 against sigma_3, in MPa.
    const real top = *std::max_element(sigma3.begin(), sigma3.end());
    CurveSeries simulated{"simulated peaks", {}, {}};
    for (std::size_t k = 0; k < points.size(); ++k) simulated.x.push_back(sigma3[k] / 1e6), simulated.y.push_back(sigma1[k] / 1e6);
    CurveSeries coulomb{fmt::format("Mohr-Coulomb: phi = {:.1f} deg, c = {:.3g} MPa", radians_to_degrees(mc.friction_angle),
                                    mc.cohesion / 1e6), {}, {}};
    CurveSeries hoek{fmt::format("Hoek-Brown: m_i = {:.3g}, sigma_c = {:.3g} MPa", hb.m_i, hb.ucs / 1e6), {}, {}};
    constexpr int kSamples = 50;
    for (int k = 0; k <= kSamples; ++k) {
        const real s3 = top * k / kSamples;
        coulomb.x.push_back(s3 / 1e6), coulomb.y.push_back(mc.sigma1(s3) / 1e6);
        hoek.x.push_back(s3 / 1e6), hoek.y.push_back(hb.sigma1(s3) / 1e6);
    }
    write_curve_plot(out_dir + "/envelope.png", {simulated, coulomb, hoek}, "confining pressure sigma_3 [MPa]",
                     "peak axial stress sigma_1 [MPa]", "Strength envelope: peak sigma_1 against sigma_3");
    return j;
}

nlohmann::json run_strength_envelope(const std::string& scenario_text, const std::string& file_name,
                                     const std::vector<real>& confinements, const std::vector<std::string>& overrides,
                                     const std::string& out_dir, bool quiet) {
    const Scenario probe = read_scenario(scenario_text, file_name, overrides);
    if (probe.type != "biaxial" && probe.type != "triaxial")
        throw InputError(file_name, "scenario.type",
                         fmt::format("\"{}\": the strength envelope needs a confined test, \"biaxial\" (2D) or \"triaxial\" (3D) "
                                     "(e.g. --set scenario.type='\"{}\"')",
                                     probe.type, probe.dimension == 2 ? "biaxial" : "triaxial"));
    SweepAxis axis{"scenario.confining_pressure", {}};
    for (real v : confinements) axis.values.push_back(fmt::format("{:.17g}", v));
    const nlohmann::json table = run_sweep(scenario_text, file_name, {axis}, overrides, out_dir, quiet);
    std::vector<EnvelopePoint> points;
    for (std::size_t k = 0; k < table.size(); ++k)
        points.push_back({confinements[k], table[k]["peak_stress"].get<real>(), table[k]["run"].get<std::string>()});
    return write_envelope(points, probe.dimension, out_dir);
}

}  // namespace rockdem
