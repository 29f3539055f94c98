#include "scenario/pictures.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "io/picture.hpp"

namespace rockdem {

namespace {
/// Every k-th point, so that a plot of 10^5 steps stays light.
std::vector<double> thin(const std::vector<double>& v, std::size_t max_points) {
    if (v.size() <= max_points) return v;
    const std::size_t stride = (v.size() + max_points - 1) / max_points;
    std::vector<double> out;
    for (std::size_t k = 0; k < v.size(); k += stride) out.push_back(v[k]);
    return out;
}
}  // namespace

template <int D>
void write_lab_test_pictures(const std::string& dir, const World<D>& world, const std::string& test_name,
                             const std::vector<double>& strain, const std::vector<double>& stress, double youngs_modulus,
                             const std::string& stress_label) {
    write_particle_snapshot<D>(dir + "/failure_mode.png", world, Colouring::IntactBondFraction,
                               fmt::format("{} test: failure mode (particles with broken bonds in colour)", test_name));
    CurveSeries curve{"simulated", thin(strain, 4000), thin(stress, 4000)};
    for (double& s : curve.y) s /= 1e6;
    std::vector<CurveSeries> series{curve};
    if (youngs_modulus > 0 && !strain.empty()) {
        double peak = 0;
        for (double s : stress) peak = std::max(peak, s);
        CurveSeries line{fmt::format("E = {:.3g} GPa (E_t50)", youngs_modulus / 1e9), {0.0, peak / youngs_modulus}, {0.0, peak / 1e6}};
        series.push_back(line);
    }
    write_curve_plot(dir + "/stress_strain.png", series, "axial strain [-]", stress_label,
                     fmt::format("{} test: stress-strain curve", test_name));
}

template <int D>
void write_cutting_pictures(const std::string& dir, const World<D>& world, const std::vector<double>& time,
                            const std::vector<double>& cutting_force, const std::vector<double>& normal_force,
                            double evans_force, double nishimatsu_force, double nishimatsu_force_phi16) {
    // 2D forces in MN/m; 3D forces (a tool some mm wide) in kN.
    const char* unit = D == 2 ? "MN/m" : "kN";
    const double to_unit = D == 2 ? 1e-6 : 1e-3;
    CurveSeries fc{"cutting force", thin(time, 6000), thin(cutting_force, 6000)};
    CurveSeries fn{"normal force", thin(time, 6000), thin(normal_force, 6000)};
    for (double& t : fc.x) t *= 1e3;
    for (double& t : fn.x) t *= 1e3;
    for (double& f : fc.y) f *= to_unit;
    for (double& f : fn.y) f *= to_unit;
    std::vector<ReferenceLine> refs{{fmt::format("Evans (1): {:.3g} {}", evans_force * to_unit, unit), evans_force * to_unit}};
    if (nishimatsu_force > 0)
        refs.push_back({fmt::format("Nishimatsu (2), phi from formula: {:.3g} {}", nishimatsu_force * to_unit, unit),
                        nishimatsu_force * to_unit});
    if (nishimatsu_force_phi16 > 0)
        refs.push_back({fmt::format("Nishimatsu (2), phi = 16 deg: {:.3g} {}", nishimatsu_force_phi16 * to_unit, unit),
                        nishimatsu_force_phi16 * to_unit});
    write_curve_plot(dir + "/force_history.png", {fc, fn}, "time [ms]", fmt::format("force [{}]", unit),
                     "rock cutting: force on the tool", refs);
    write_particle_snapshot<D>(dir + "/failure_mode.png", world, Colouring::Fragment,
                               "rock cutting: failure mode (fragments in colour)");
    if constexpr (D == 3) {
        // Seen from the side (-y, x to the right, z up): all spheres, coloured by their broken bonds, the tool
        // mesh drawn over them; and a section through the middle third of the width, which shows the damage
        // inside the specimen rather than on its side face.
        write_particle_snapshot<D>(dir + "/side_view.png", world, Colouring::IntactBondFraction,
                                   "rock cutting, side view: broken bonds");
        const auto& p = world.particles;
        if (p.size() > 0) {
            real lo = p.position[0][1], hi = lo;
            for (Index i = 0; i < p.size(); ++i) lo = std::min(lo, p.position[i][1]), hi = std::max(hi, p.position[i][1]);
            SnapshotOptions section;
            section.slice_min = lo + (hi - lo) / 3, section.slice_max = hi - (hi - lo) / 3;
            write_particle_snapshot<D>(dir + "/section.png", world, Colouring::IntactBondFraction,
                                       fmt::format("section y {:.3g}-{:.3g} mm: broken bonds",
                                                   section.slice_min * 1e3, section.slice_max * 1e3),
                                       section);
        }
    }
}

template <int D>
void write_wear_picture(const std::string& dir, const World<D>& world, const ToolWear<D>& wear) {
    const Wall<D>& tool = world.walls[std::size_t(wear.wall())];
    std::vector<double> depth_um;
    for (std::size_t e = 0; e < wear.elements(); ++e) depth_um.push_back(wear.depth(e) * 1e6);
    const std::string what = fmt::format("k/H = {:.3g} 1/Pa, worn volume {:.4g} mm\u00b3{}", wear.coefficient(),
                                         wear.total_volume() * 1e9, D == 2 ? " per m of width" : "");
    if constexpr (D == 2) {
        std::vector<std::array<Vec2, 2>> segments;
        double size = 0;
        for (Index q = tool.first_primitive; q < tool.first_primitive + tool.primitive_count; ++q) {
            const auto& pr = world.primitives[std::size_t(q)];
            segments.push_back({pr.vertex[0], pr.vertex[1]});
            size = std::max(size, norm(pr.vertex[1] - pr.vertex[0]));
        }
        // The worn profile drawn with its depths magnified so that the deepest is 3% of the longest segment.
        std::vector<double> depth;
        for (std::size_t e = 0; e < wear.elements(); ++e) depth.push_back(wear.depth(e));
        const double deepest = wear.max_depth();
        const double magnification = deepest > 0 ? 0.03 * size / deepest : 1.0;
        write_profile_colour_map(dir + "/wear_profile.png", segments, depth_um, depth, magnification,
                                 fmt::format("tool wear: {}; worn profile (line) x {:.3g}", what, magnification),
                                 "\u00b5m wear depth");
    } else {
        std::vector<std::array<Vec3, 3>> triangles;
        for (Index q = tool.first_primitive; q < tool.first_primitive + tool.primitive_count; ++q)
            triangles.push_back(world.primitives[std::size_t(q)].vertex);
        const std::vector<MeshView> views{{"from the front (+x): the rake face", Vec3{{0, 1, 0}}, Vec3{{0, 0, 1}}},
                                          {"from below (-z): the tip and clearance face", Vec3{{0, 1, 0}}, Vec3{{1, 0, 0}}}};
        write_mesh_colour_map(dir + "/wear_map.png", triangles, depth_um, views, fmt::format("tool wear: {}", what),
                              "\u00b5m wear depth");
    }
}

template void write_wear_picture<2>(const std::string&, const World<2>&, const ToolWear<2>&);
template void write_wear_picture<3>(const std::string&, const World<3>&, const ToolWear<3>&);
template void write_lab_test_pictures<2>(const std::string&, const World<2>&, const std::string&, const std::vector<double>&,
                                         const std::vector<double>&, double, const std::string&);
template void write_lab_test_pictures<3>(const std::string&, const World<3>&, const std::string&, const std::vector<double>&,
                                         const std::vector<double>&, double, const std::string&);
template void write_cutting_pictures<2>(const std::string&, const World<2>&, const std::vector<double>&, const std::vector<double>&,
                                        const std::vector<double>&, double, double, double);
template void write_cutting_pictures<3>(const std::string&, const World<3>&, const std::vector<double>&, const std::vector<double>&,
                                        const std::vector<double>&, double, double, double);

}  // namespace rockdem
