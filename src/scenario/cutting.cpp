#include "scenario/cutting.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>

#include <fmt/format.h>

#include "analysis/analytical.hpp"
#include "analysis/fragments.hpp"
#include "core/error.hpp"
#include "scenario/pictures.hpp"

namespace rockdem {

namespace {

constexpr int kVertical = 1;  // index into the 2D tool profile (x along the cut, vertical)

/// The tool's profile in the cutting plane: tip, up the rake face, across the top, down the back, along the
/// clearance face back to the tip. Counter-clockwise; the tip rounded by `tip_radius` if given.
std::vector<Vec2> tool_profile(const CuttingSpec& s, const Vec2& tip, real height) {
    const real a = s.rake_angle, g = s.clearance_angle;
    const Vec2 rake_dir{{-std::sin(a), std::cos(a)}};        // from the tip up the rake face
    const Vec2 clearance_dir{{-std::cos(g), std::sin(g)}};   // from the tip back along the clearance face
    const real rake_length = height / std::cos(a);
    const real back = height * std::tan(std::max(a, 0.0)) + std::max(2 * s.depth, 0.01);
    const Vec2 top_front = tip + rake_length * rake_dir;
    const Vec2 bottom_back = tip + (back / std::cos(g)) * clearance_dir;
    const Vec2 top_back{{bottom_back[0], top_front[1]}};
    std::vector<Vec2> pts;
    if (s.tip_radius > 0) {
        // Arc tangent to both faces: centre on the bisector, tangent points at rho / tan(theta) from the tip.
        const real cos_angle = dot(rake_dir, clearance_dir);
        const real theta = 0.5 * std::acos(std::clamp(cos_angle, -1.0, 1.0));
        Vec2 bis = rake_dir + clearance_dir;
        bis = bis / norm(bis);
        const Vec2 centre = tip + (s.tip_radius / std::sin(theta)) * bis;
        const Vec2 t_clear = tip + (s.tip_radius / std::tan(theta)) * clearance_dir;
        const Vec2 t_rake = tip + (s.tip_radius / std::tan(theta)) * rake_dir;
        real a0 = std::atan2(t_clear[1] - centre[1], t_clear[0] - centre[0]);
        real a1 = std::atan2(t_rake[1] - centre[1], t_rake[0] - centre[0]);
        if (a1 < a0) a1 += 2 * std::numbers::pi;  // counter-clockwise from the clearance face to the rake face
        const int segments = 8;
        for (int k = 0; k <= segments; ++k) {
            const real ang = a0 + (a1 - a0) * k / segments;
            pts.push_back(centre + s.tip_radius * Vec2{{std::cos(ang), std::sin(ang)}});
        }
    } else {
        pts.push_back(tip);
    }
    pts.push_back(top_front);
    pts.push_back(top_back);
    pts.push_back(bottom_back);
    return pts;
}

template <int D>
Vec<D> lift(const Vec2& p, real across) {
    if constexpr (D == 2) {
        (void)across;
        return p;
    } else {
        return Vec3{{p[0], across, p[1]}};
    }
}

template <int D>
real particle_measure(real r) {
    return D == 2 ? std::numbers::pi * r * r : 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

}  // namespace

template <int D>
void CuttingTest<D>::setup(World<D>& world) {
    auto& p = world.particles;
    const int up = D - 1;  // vertical axis
    if (p.size() < 2) throw InputError("", "specimen", "the cutting test needs a rock specimen");
    real lo_x = std::numeric_limits<real>::max(), hi_x = -lo_x, lo_z = lo_x, hi_z = -lo_x, lo_y = lo_x, hi_y = -lo_x, r_max = 0;
    for (Index i = 0; i < p.size(); ++i) {
        lo_x = std::min(lo_x, p.position[i][0] - p.radius[i]);
        hi_x = std::max(hi_x, p.position[i][0] + p.radius[i]);
        lo_z = std::min(lo_z, p.position[i][up] - p.radius[i]);
        hi_z = std::max(hi_z, p.position[i][up] + p.radius[i]);
        if constexpr (D == 3) lo_y = std::min(lo_y, p.position[i][1] - p.radius[i]), hi_y = std::max(hi_y, p.position[i][1] + p.radius[i]);
        r_max = std::max(r_max, p.radius[i]);
    }
    front_ = lo_x, top_ = hi_z, far_ = hi_x;
    const real height_of_rock = hi_z - lo_z;
    const real support = spec_.support_thickness > 0 ? spec_.support_thickness : 2 * r_max;
    if (!(spec_.rake_angle > -0.5 * std::numbers::pi && spec_.rake_angle < 0.5 * std::numbers::pi))
        throw InputError("", "scenario.rake_angle_deg", "must lie in (-90, 90) degrees");
    if (!(spec_.clearance_angle >= 0 && spec_.clearance_angle < 0.5 * std::numbers::pi))
        throw InputError("", "scenario.clearance_angle_deg", "must lie in [0, 90) degrees");
    if (!(spec_.depth > 0) || spec_.depth >= height_of_rock - support)
        throw InputError("", "scenario.depth",
                         fmt::format("depth of cut {:g} m must be > 0 and leave the {:g} m bottom support intact in a {:g} m high "
                                     "specimen",
                                     spec_.depth, support, height_of_rock));
    const real gap = spec_.start_gap > 0 ? spec_.start_gap : r_max;
    travel_to_contact_ = gap;
    const real available = (far_ - support) - front_ - 2 * spec_.depth;
    const real cut = spec_.cut_length > 0 ? spec_.cut_length : available;
    if (!(cut > 0) || cut > far_ - support - front_)
        throw InputError("", "scenario.cut_length",
                         fmt::format("a cut of {:g} m leaves the specimen or runs into its far support (room: {:g} m)", cut,
                                     far_ - support - front_));
    travel_end_ = gap + cut;

    // Supports: the bottom and far-side layers are held fixed.
    support_.assign(std::size_t(p.size()), 0);
    for (Index i = 0; i < p.size(); ++i)
        if (p.position[i][up] < lo_z + support || p.position[i][0] > hi_x - support) {
            support_[i] = 1;
            p.constraint[i] = Constraint::Fixed;
            p.velocity[i] = Vec<D>{};
            p.angular_velocity[i] = Spin<D>{};
        }
    detached_at_.assign(std::size_t(p.size()), -1.0);
    bonds_initial_ = world.intact_bond_count();

    // The tool: a rigid polygon (2D) or the same profile extruded across the specimen (3D).
    Material tool;
    tool.name = "tool";
    Index tool_material = world.find_material("tool");
    if (tool_material < 0) tool_material = world.add_material(tool);
    ContactParams c;
    c.normal_stiffness = spec_.tool_normal_stiffness;
    c.shear_stiffness = spec_.tool_shear_stiffness;
    c.friction_coefficient = spec_.tool_friction;
    world.set_interaction(spec_.rock_material, tool_material, c);

    const real height = spec_.tool_height > 0 ? spec_.tool_height : 2 * spec_.depth + 0.01;
    const Vec2 tip{{front_ - gap, top_ - spec_.depth}};
    const std::vector<Vec2> profile = tool_profile(spec_, tip, height);
    for (const Vec2& q : profile) {
        if constexpr (D == 2) outline_.push_back(q);
        else outline_.push_back(lift<D>(q, 0.5 * (lo_y + hi_y)));
    }
    // The tool must start clear of the rock: no particle may overlap the (convex, counter-clockwise) profile.
    for (Index i = 0; i < p.size(); ++i) {
        const Vec2 x{{p.position[i][0], p.position[i][up]}};
        bool inside = true;
        real distance = std::numeric_limits<real>::max();
        for (std::size_t k = 0; k < profile.size(); ++k) {
            const Vec2 a = profile[k], b = profile[(k + 1) % profile.size()];
            inside = inside && cross(b - a, x - a) > 0;
            distance = std::min(distance, norm(closest_point_on_segment<2>(x, a, b).point - x));
        }
        if (inside || distance < p.radius[i])
            throw InputError("", "scenario.start_gap",
                             fmt::format("the tool starts inside the rock (it overlaps particle {}); give a larger start_gap", i));
    }
    if constexpr (D == 2) {
        tool_ = world.add_polyline("tool", profile, true, tool_material);
    } else {
        std::vector<WallPrimitive<3>> tris;
        const real y0 = lo_y - r_max, y1 = hi_y + r_max;
        width_ = y1 - y0;
        for (std::size_t k = 0; k < profile.size(); ++k) {
            const Vec2 a = profile[k], b = profile[(k + 1) % profile.size()];
            WallPrimitive<3> t1, t2;
            t1.kind = t2.kind = PrimitiveKind::Triangle;
            t1.vertex = {lift<3>(a, y0), lift<3>(b, y0), lift<3>(b, y1)};
            t2.vertex = {lift<3>(a, y0), lift<3>(b, y1), lift<3>(a, y1)};
            tris.push_back(t1), tris.push_back(t2);
        }
        Wall<3> w;
        w.name = "tool";
        w.material = tool_material;
        w.centre = lift<3>(tip, 0.5 * (y0 + y1));
        tool_ = world.add_wall(w, tris);
        width_ = hi_y - lo_y;  // the rock's width carries the cut
    }
    world.walls[tool_].centre = lift<D>(tip, D == 3 ? 0.5 * (lo_y + hi_y) : 0.0);
    Vec<D> v{};
    v[0] = spec_.speed;
    world.walls[tool_].velocity = v;
}

template <int D>
real CuttingTest<D>::time_limit(const World<D>&) const {
    return travel_end_ / spec_.speed;
}

template <int D>
void CuttingTest<D>::before_step(World<D>&) {}

template <int D>
void CuttingTest<D>::after_step(const World<D>& world) {
    const auto& tool = world.walls[tool_];
    cutting_ = -tool.force[0];
    normal_ = tool.force[D - 1];
    travel_now_ = tool.displacement[0];
    work_ = tool.work;
    time_.push_back(world.time());
    travel_.push_back(travel_now_);
    cutting_force_.push_back(cutting_);
    normal_force_.push_back(normal_);
    peak_since_chip_ = std::max(peak_since_chip_, cutting_);
    if (world.step_count() % spec_.fragment_interval == 0) find_chips(world);
    if (travel_now_ >= travel_end_) finished_ = true;
}

template <int D>
void CuttingTest<D>::find_chips(const World<D>& world) {
    const auto& p = world.particles;
    const Fragments f = find_fragments<D>(p.size(), world.contacts);
    // Fragments that hold a support particle are the rock; the rest have come loose.
    std::vector<std::uint8_t> supported(std::size_t(f.count()), 0);
    for (Index i = 0; i < p.size(); ++i)
        if (support_[i]) supported[f.fragment_of[i]] = 1;
    std::vector<long> new_count(std::size_t(f.count()), 0);
    std::vector<real> new_area(std::size_t(f.count()), 0);
    for (Index i = 0; i < p.size(); ++i) {
        const Index fr = f.fragment_of[i];
        if (supported[fr] || detached_at_[i] >= 0) continue;
        detached_at_[i] = world.time();
        ++new_count[fr];
        new_area[fr] += particle_measure<D>(p.radius[i]);
    }
    for (Index fr = 0; fr < f.count(); ++fr)
        if (new_count[fr] >= spec_.min_chip_particles) {
            ChipEvent e;
            e.time = world.time();
            e.tool_travel = travel_now_;
            e.particles = new_count[fr];
            e.area = new_area[fr];
            e.cutting_force_peak = peak_since_chip_;
            chips_.push_back(e);
            peak_since_chip_ = 0;
        }
}

template <int D>
std::vector<std::string> CuttingTest<D>::history_columns() const {
    const char* unit = D == 2 ? "N/m" : "N";
    return {fmt::format("tool_travel [m]"), fmt::format("cutting_force [{}]", unit), fmt::format("normal_force [{}]", unit),
            fmt::format("tool_work [{}]", D == 2 ? "J/m" : "J"), "chips"};
}

template <int D>
std::vector<real> CuttingTest<D>::history_values() const {
    return {travel_now_, cutting_, normal_, work_, real(chips_.size())};
}

template <int D>
real CuttingTest<D>::evans_force() const {
    return evans_cutting_force(spec_.rock_tensile_strength, spec_.depth, width_, spec_.rake_angle);
}

template <int D>
real CuttingTest<D>::nishimatsu_force(real phi) const {
    const real tau = shear_strength_from(spec_.rock_compressive_strength, spec_.rock_tensile_strength);
    return nishimatsu_cutting_force(tau, spec_.depth, width_, spec_.rake_angle, phi, std::atan(spec_.tool_friction),
                                    spec_.stress_distribution_factor);
}

template <int D>
nlohmann::json CuttingTest<D>::results(const World<D>& world) const {
    nlohmann::json j;
    std::size_t peak = 0, peak_n = 0;
    real mean_c = 0, mean_n = 0;
    long in_rock = 0;
    for (std::size_t k = 0; k < cutting_force_.size(); ++k) {
        if (cutting_force_[k] > cutting_force_[peak]) peak = k;
        if (normal_force_[k] > normal_force_[peak_n]) peak_n = k;
        if (travel_[k] >= travel_to_contact_) mean_c += cutting_force_[k], mean_n += normal_force_[k], ++in_rock;
    }
    if (in_rock) mean_c /= real(in_rock), mean_n /= real(in_rock);
    const real cut = std::max(0.0, travel_now_ - travel_to_contact_);
    const real removed = spec_.depth * cut * width_;  // 2D: m^2 per metre of width
    j["particles"] = world.particles.size();
    j["bonds_initial"] = bonds_initial_;
    j["bonds_broken"] = world.broken_bond_count();
    j["peak_cutting_force"] = cutting_force_.empty() ? 0.0 : cutting_force_[peak];
    j["time_of_peak"] = time_.empty() ? 0.0 : time_[peak];
    j["tool_travel_at_peak"] = travel_.empty() ? 0.0 : travel_[peak];
    j["mean_cutting_force"] = mean_c;
    j["peak_normal_force"] = normal_force_.empty() ? 0.0 : normal_force_[peak_n];
    j["time_of_peak_normal_force"] = time_.empty() ? 0.0 : time_[peak_n];
    j["mean_normal_force"] = mean_n;
    j["mean_window"] = "every step from the first possible contact (tool travel >= start gap) to the end";
    j["tool_work"] = work_;
    j["cut_length"] = cut;
    j["specific_energy"] = removed > 0 ? work_ / removed : 0.0;
    j["specific_energy_note"] = "tool work / (depth x cut length x width) [J/m^3]";
    j["rake_angle_deg"] = radians_to_degrees(spec_.rake_angle);
    j["clearance_angle_deg"] = radians_to_degrees(spec_.clearance_angle);
    j["depth"] = spec_.depth;
    j["speed"] = spec_.speed;
    j["width"] = width_;
    j["force_unit"] = D == 2 ? "N per metre of tool width" : "N";
    nlohmann::json chips = nlohmann::json::array();
    for (const auto& c : chips_)
        chips.push_back({{"time", c.time}, {"tool_travel", c.tool_travel}, {"particles", c.particles}, {"area", c.area},
                         {"peak_cutting_force_before", c.cutting_force_peak}});
    j["chips"] = chips;
    // Fragment size distribution at the end (particles per fragment).
    const Fragments f = find_fragments<D>(world.particles.size(), world.contacts);
    std::map<long, long> histogram;
    for (Index s : f.size) ++histogram[s];
    nlohmann::json dist = nlohmann::json::array();
    for (auto [size, count] : histogram) dist.push_back({{"particles", size}, {"fragments", count}});
    j["fragment_size_distribution"] = dist;
    j["fragments"] = f.count();
    // The analytical models from the rock's strengths.
    j["rock_tensile_strength"] = spec_.rock_tensile_strength;
    j["rock_compressive_strength"] = spec_.rock_compressive_strength;
    j["evans_force"] = evans_force();
    const real phi_formula = internal_friction_angle_paper(spec_.rock_compressive_strength, spec_.rock_tensile_strength);
    const real phi_mc = internal_friction_angle_mohr_coulomb(spec_.rock_compressive_strength, spec_.rock_tensile_strength);
    try {
        j["nishimatsu_force"] = nishimatsu_force(phi_formula);
        j["nishimatsu_friction_angle_deg"] = radians_to_degrees(phi_formula);
        j["nishimatsu_note"] =
            "phi from the paper's formula arctan((sc^2 - st^2)/(4 sc st)) as written; the paper prints 16 deg, which the "
            "formula does not give. nishimatsu_force_phi16 is the paper's 0.69 MN; nishimatsu_force_mohr_coulomb uses "
            "asin((sc - st)/(sc + st))";
        j["nishimatsu_force_phi16"] = nishimatsu_force(degrees_to_radians(16.0));
        j["nishimatsu_force_mohr_coulomb"] = nishimatsu_force(phi_mc);
        j["nishimatsu_friction_angle_mohr_coulomb_deg"] = radians_to_degrees(phi_mc);
    } catch (const InputError& e) {
        j["nishimatsu_note"] = std::string("not computed: ") + e.what();
    }
    return j;
}

template <int D>
std::string CuttingTest<D>::result_table(const World<D>& world) const {
    const nlohmann::json r = results(world);
    const char* unit = D == 2 ? "MN/m" : "MN";
    std::string s = fmt::format("cutting: rake {:.4g} deg, depth {:.4g} mm, speed {:.4g} m/s, {} particles, {} chips, {} bonds broken\n",
                                radians_to_degrees(spec_.rake_angle), spec_.depth * 1e3, spec_.speed, world.particles.size(),
                                chips_.size(), world.broken_bond_count());
    s += fmt::format("  simulated peak cutting force  {:8.4g} {} at t = {:.4g} s ({:.4g} mm of travel)\n",
                     r["peak_cutting_force"].get<double>() / 1e6, unit, r["time_of_peak"].get<double>(),
                     r["tool_travel_at_peak"].get<double>() * 1e3);
    s += fmt::format("  simulated mean cutting force  {:8.4g} {}\n", r["mean_cutting_force"].get<double>() / 1e6, unit);
    s += fmt::format("  simulated peak / mean normal  {:8.4g} / {:.4g} {}\n", r["peak_normal_force"].get<double>() / 1e6,
                     r["mean_normal_force"].get<double>() / 1e6, unit);
    s += fmt::format("  Evans (1), sigma_t = {:.4g} MPa  {:8.4g} {}\n", spec_.rock_tensile_strength / 1e6,
                     r["evans_force"].get<double>() / 1e6, unit);
    if (r.contains("nishimatsu_force")) {
        s += fmt::format("  Nishimatsu (2), phi = {:.4g} deg (paper's formula)  {:8.4g} {}\n",
                         r["nishimatsu_friction_angle_deg"].get<double>(), r["nishimatsu_force"].get<double>() / 1e6, unit);
        s += fmt::format("  Nishimatsu (2), phi = 16 deg (as the paper printed)  {:8.4g} {}\n",
                         r["nishimatsu_force_phi16"].get<double>() / 1e6, unit);
        s += fmt::format("  Nishimatsu (2), Mohr-Coulomb phi = {:.4g} deg  {:8.4g} {}\n",
                         r["nishimatsu_friction_angle_mohr_coulomb_deg"].get<double>(),
                         r["nishimatsu_force_mohr_coulomb"].get<double>() / 1e6, unit);
    }
    s += fmt::format("  specific energy               {:8.4g} MJ/m^3\n", r["specific_energy"].get<double>() / 1e6);
    return s;
}

template <int D>
void CuttingTest<D>::write_files(const World<D>& world, const std::string& dir) const {
    real nishimatsu = 0, nishimatsu16 = 0;
    try {
        nishimatsu = nishimatsu_force(internal_friction_angle_paper(spec_.rock_compressive_strength, spec_.rock_tensile_strength));
        nishimatsu16 = nishimatsu_force(degrees_to_radians(16.0));
    } catch (const InputError&) {
    }
    write_cutting_pictures<D>(dir, world, time_, cutting_force_, normal_force_, evans_force(), nishimatsu, nishimatsu16);
    std::ofstream out(dir + "/chips.csv");
    out << "time [s],tool_travel [m],particles,area [" << (D == 2 ? "m^2" : "m^3") << "],peak_cutting_force_before ["
        << (D == 2 ? "N/m" : "N") << "]\n";
    for (const auto& c : chips_)
        out << fmt::format("{:.9g},{:.9g},{},{:.9g},{:.9g}\n", c.time, c.tool_travel, c.particles, c.area, c.cutting_force_peak);
}

template <int D>
void CuttingTest<D>::save(CheckpointWriter& out) const {
    out.tag("CUTT");
    out.value(tool_);
    out.array(outline_), out.array(support_), out.array(detached_at_), out.array(chips_);
    out.value(front_), out.value(top_), out.value(far_), out.value(width_);
    out.value(travel_to_contact_), out.value(travel_end_), out.value<std::int64_t>(bonds_initial_);
    out.array(time_), out.array(travel_), out.array(cutting_force_), out.array(normal_force_);
    out.value(peak_since_chip_), out.value(cutting_), out.value(normal_), out.value(travel_now_), out.value(work_);
    out.flag(finished_);
}

template <int D>
void CuttingTest<D>::load(CheckpointReader& in, const World<D>& world) {
    in.tag("CUTT");
    const auto tool = in.value<Index>();
    if (tool != tool_ || tool < 0 || tool >= Index(world.walls.size())) in.fail("cutting test: the tool does not match the scenario");
    const std::uint64_t n = std::uint64_t(world.particles.size());
    auto outline = in.array<Vec<D>>("tool outline");
    auto support = in.array<std::uint8_t>("supports", n);
    auto detached = in.array<real>("detachment times", n);
    auto chips = in.array<ChipEvent>("chips");
    real front, top, far, width, to_contact, end;
    in.value(front), in.value(top), in.value(far), in.value(width), in.value(to_contact), in.value(end);
    const long bonds_initial = long(in.value<std::int64_t>());
    auto time = in.array<real>("force history");
    const std::uint64_t steps = time.size();
    auto travel = in.array<real>("force history", steps), cutting = in.array<real>("force history", steps);
    auto normal = in.array<real>("force history", steps);
    real peak, cutting_now, normal_now, travel_now, work;
    in.value(peak), in.value(cutting_now), in.value(normal_now), in.value(travel_now), in.value(work);
    const bool finished = in.flag();
    outline_ = std::move(outline), support_ = std::move(support), detached_at_ = std::move(detached), chips_ = std::move(chips);
    front_ = front, top_ = top, far_ = far, width_ = width, travel_to_contact_ = to_contact, travel_end_ = end;
    bonds_initial_ = bonds_initial;
    time_ = std::move(time), travel_ = std::move(travel), cutting_force_ = std::move(cutting), normal_force_ = std::move(normal);
    peak_since_chip_ = peak, cutting_ = cutting_now, normal_ = normal_now, travel_now_ = travel_now, work_ = work;
    finished_ = finished;
}

template class CuttingTest<2>;
template class CuttingTest<3>;

}  // namespace rockdem
