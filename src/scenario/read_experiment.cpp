// The experiment of a scenario file, [scenario]: its `type` picks a reader from a table of the experiment
// types (one line each), which reads the type's keys into the experiment that will drive the world.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <system_error>

#include "analysis/analytical.hpp"
#include "scenario/cutting.hpp"
#include "scenario/lab_test.hpp"
#include "scenario/scenario_sections.hpp"

namespace rockdem::scenario_reading {

namespace {

/// The keys of the laboratory tests (scenario/lab_test.hpp) shared by all of them.
template <int D>
LabTestSpec read_lab_test_spec(TableReader& s, Index rock_material, LabTestKind kind) {
    LabTestSpec spec;
    spec.kind = kind;
    spec.rock_material = rock_material;
    spec.loading_speed = s.number("loading_speed", positive("m/s"), spec.loading_speed);
    spec.ramp_time = s.number("ramp_time", non_negative("s"), 0.0);
    spec.stop_fraction = s.number("stop_fraction", Range{0, 1, true, true, ""}, spec.stop_fraction);
    spec.max_strain = s.number("max_strain", Range{0, 1, true, false, ""}, spec.max_strain);
    if (kind != LabTestKind::DirectTension) {
        spec.platen_friction = s.number("platen_friction", kFriction, 0.0);
        spec.platen_stiffness = s.number("platen_stiffness", shear_stiffness(D == 2 ? "Pa" : "N/m"), 0.0);
    } else {
        spec.grip_thickness = s.number("grip_thickness", non_negative("m"), 0.0);
    }
    spec.side_band = s.number("side_band", non_negative("m"), 0.0);
    if constexpr (D == 3) spec.cross_section = s.number("cross_section", non_negative("m^2"), 0.0);
    return spec;
}

/// The laboratory tests (scenario/lab_test.hpp): unconfined compression, direct tension, Brazilian.
template <int D, LabTestKind kind>
std::unique_ptr<Experiment<D>> read_lab_test(TableReader& s, Index rock_material) {
    return std::make_unique<LabTest<D>>(read_lab_test_spec<D>(s, rock_material, kind));
}

/// The confined compression test of dimension `dimension` (biaxial: 2, triaxial: 3) and its confining
/// pressure sigma_3, held by servo-controlled lateral walls.
template <int D, int dimension>
std::unique_ptr<Experiment<D>> read_confined_test(TableReader& s, Index rock_material) {
    if (D != dimension)
        s.fail("type", D == 2 ? "\"triaxial\" is the 3D confined test: use \"biaxial\" in 2D (or simulation.dimension = 3)"
                              : "\"biaxial\" is the 2D confined test: use \"triaxial\" in 3D (or simulation.dimension = 2)");
    if (s.has("cross_section"))
        s.fail("cross_section", "the triaxial test's stresses use the present areas between its walls (allowed here: none)");
    LabTestSpec spec = read_lab_test_spec<D>(s, rock_material, LabTestKind::ConfinedCompression);
    spec.confining_pressure = s.number("confining_pressure", non_negative("Pa"), 0.0);
    return std::make_unique<LabTest<D>>(spec);
}

/// [scenario] tool wear (engine/tool_wear.hpp): Archard's k/H [1/Pa], as `wear_coefficient` or as its two factors
/// `dimensionless_wear_coefficient` (k) and `hardness` (H [Pa]); 0, the default: no wear.
real read_wear_coefficient(TableReader& s) {
    const bool ratio = s.has("wear_coefficient"), k = s.has("dimensionless_wear_coefficient"), h = s.has("hardness");
    if (ratio && (k || h))
        s.fail(k ? "dimensionless_wear_coefficient" : "hardness",
               "give either wear_coefficient (k/H in 1/Pa) or dimensionless_wear_coefficient and hardness (k, H in Pa), not both");
    if (k != h)
        s.fail_missing(k ? "hardness" : "dimensionless_wear_coefficient",
                       "missing: dimensionless_wear_coefficient (k in [0, 1]) and hardness (H in (0, inf] Pa) go together");
    constexpr real kMaxRatio = 1;  // 1/Pa: far beyond any accelerated wear, far below an overflow of k/H F s
    if (!k) return s.number("wear_coefficient", Range{0, kMaxRatio, false, false, "1/Pa"}, 0.0);
    const real ratio_of_factors =
        s.number("dimensionless_wear_coefficient", Range{0, 1, false, false, ""}) / s.number("hardness", positive("Pa"));
    if (!(ratio_of_factors <= kMaxRatio))
        s.fail("hardness", fmt::format("k/H = {:g} 1/Pa is outside [0, {:g}] 1/Pa", ratio_of_factors, kMaxRatio));
    return ratio_of_factors;
}

/// The cutting test (scenario/cutting.hpp) and its tool: a wedge, a conical pick or an STL mesh.
template <int D>
std::unique_ptr<Experiment<D>> read_cutting_test(TableReader& s, Index rock_material) {
    CuttingSpec c;
    c.rock_material = rock_material;
    const char* k_unit = D == 2 ? "Pa (N/m per m)" : "N/m";
    c.rake_angle = degrees_to_radians(s.number("rake_angle_deg", Range{-90, 90, true, true, "deg"}, 30.0));
    c.clearance_angle = degrees_to_radians(s.number("clearance_angle_deg", Range{0, 90, false, true, "deg"}, 10.0));
    c.tip_radius = s.number("tip_radius", non_negative("m"), 0.0);
    c.depth = s.number("depth", positive("m"), c.depth);
    c.speed = s.number("speed", positive("m/s"), c.speed);
    c.tool_height = s.number("tool_height", non_negative("m"), 0.0);
    c.start_gap = s.number("start_gap", non_negative("m"), 0.0);
    c.cut_length = s.number("cut_length", non_negative("m"), 0.0);
    c.support_thickness = s.number("support_thickness", non_negative("m"), 0.0);
    c.tool_normal_stiffness = s.number("tool_normal_stiffness", normal_stiffness(k_unit), c.tool_normal_stiffness);
    c.tool_shear_stiffness = s.number("tool_shear_stiffness", shear_stiffness(k_unit), c.tool_normal_stiffness);
    c.tool_friction = s.number("tool_friction", kFriction, c.tool_friction);
    c.rock_tensile_strength = s.number("rock_tensile_strength", positive("Pa"), c.rock_tensile_strength);
    c.rock_compressive_strength = s.number("rock_compressive_strength", positive("Pa"), c.rock_compressive_strength);
    c.stress_distribution_factor = s.number("stress_distribution_factor", non_negative(""), 1.0);
    c.min_chip_particles = s.integer("min_chip_particles", 1, 1'000'000'000, c.min_chip_particles);
    c.fragment_interval = s.integer("fragment_interval", 1, 1'000'000'000, c.fragment_interval);
    c.wear_flat = s.number("wear_flat", non_negative("m"), 0.0);
    c.wear_coefficient = read_wear_coefficient(s);
    c.wear_feedback_interval = s.integer("wear_feedback_interval", 0, 1'000'000'000, 0);
    if (c.wear_feedback_interval > 0 && !(c.wear_coefficient > 0))
        s.fail("wear_feedback_interval", "blunts the tool by its wear: it needs wear_coefficient > 0 (allowed without wear: 0)");
    c.confining_pressure = s.number("confining_pressure", non_negative("Pa"), 0.0);
    // The tool: the 2D profile (extruded over tool_width in 3D), a conical pick or an STL mesh (3D).
    const std::string tool = s.choice("tool", {"wedge", "pick", "stl"}, "wedge");
    if (D == 2 && tool != "wedge")
        s.fail("tool", "\"" + tool + "\" is a 3D mesh tool: use simulation.dimension = 3 (2D has the \"wedge\" profile only)");
    c.tool = tool == "wedge" ? ToolKind::Wedge : tool == "pick" ? ToolKind::Pick : ToolKind::Stl;
    auto only_for = [&](const std::string& key, const std::string& kind) {
        if (tool != kind && s.has(key)) s.fail(key, "is only for tool = \"" + kind + "\" (here tool = \"" + tool + "\")");
    };
    for (const char* key : {"pick_tip_angle_deg", "pick_tip_radius", "attack_angle_deg", "pick_length"}) only_for(key, "pick");
    for (const char* key : {"tool_file", "tool_scale", "tool_orientation_deg"}) only_for(key, "stl");
    for (const char* key : {"tip_radius", "wear_flat", "clearance_angle_deg"})
        if (tool != "wedge" && s.has(key))
            s.fail(key, "shapes the wedge profile only (here tool = \"" + tool + "\"; rake_angle_deg enters only Evans and Nishimatsu)");
    if constexpr (D == 3) {
        if (tool == "wedge") c.tool_width = s.number("tool_width", non_negative("m"), 0.0);
        else only_for("tool_width", "wedge");
        c.side_walls = s.choice("side_walls", {"frictionless", "none"}, "none") == "frictionless";
    } else {
        if (s.has("tool_width")) s.fail("tool_width", "is for 3D: a 2D tool is 1 m wide (forces per metre)");
        if (s.has("side_walls")) s.fail("side_walls", "is for 3D: 2D is per metre of width and has no sides");
    }
    if (tool == "pick") {
        c.pick_tip_angle = degrees_to_radians(s.number("pick_tip_angle_deg", Range{0, 180, true, true, "deg"}, 80.0));
        c.pick_tip_radius = s.number("pick_tip_radius", non_negative("m"), 0.0);
        const real attack = s.number("attack_angle_deg", Range{0, 90, true, true, "deg"}, 50.0);
        if (!(attack > 0.5 * radians_to_degrees(c.pick_tip_angle)))
            s.fail("attack_angle_deg",
                   fmt::format("{:g} deg must exceed half the tip angle ({:g} deg): otherwise the cone's underside dips "
                               "below its tip and drags along the cut floor",
                               attack, 0.5 * radians_to_degrees(c.pick_tip_angle)));
        c.attack_angle = degrees_to_radians(attack);
        // The pick's front generator leans back from the vertical by 90 deg - attack - half tip angle: the
        // rake angle of Evans (1) and Nishimatsu (2) unless one is given.
        if (!s.has("rake_angle_deg")) c.rake_angle = 0.5 * std::numbers::pi - c.attack_angle - 0.5 * c.pick_tip_angle;
        c.pick_length = s.number("pick_length", non_negative("m"), 0.0);
    } else if (tool == "stl") {
        const std::string path = beside_scenario(s.file(), s.string("tool_file"));
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec)) s.fail("tool_file", "'" + path + "' is a folder, not an STL file");
        if (!std::filesystem::is_regular_file(path, ec)) s.fail("tool_file", "cannot open the STL file '" + path + "'");
        const real scale = s.number("tool_scale", Range{1e-9, 1e9, false, false, "m per file unit"}, 1.0);
        const Vec3 deg = s.vector<3>("tool_orientation_deg", Vec3{});
        for (int k = 0; k < 3; ++k)
            if (!(std::abs(deg[k]) <= 360))
                s.fail("tool_orientation_deg", fmt::format("angle {:g} is outside [-360, 360] deg", deg[k]));
        c.tool_orientation = Vec3{{degrees_to_radians(deg[0]), degrees_to_radians(deg[1]), degrees_to_radians(deg[2])}};
        try {
            c.tool_mesh = read_stl(path, scale);
        } catch (const InputError& err) {
            s.fail("tool_file", "'" + path + "': " + err.reason());
        }
    }
    return std::make_unique<CuttingTest<D>>(c);
}

/// An experiment type: its scenario.type and the reader of its [scenario] keys (none for `free`).
template <int D>
struct ExperimentType {
    std::string name;
    std::unique_ptr<Experiment<D>> (*read)(TableReader& s, Index rock_material);
};

/// Every experiment type, in the order of the error message that lists them.
template <int D>
const std::vector<ExperimentType<D>>& experiment_types() {
    static const std::vector<ExperimentType<D>> types = {
        {"free", nullptr},  // no experiment: the world runs as it is given
        {"compression", read_lab_test<D, LabTestKind::UnconfinedCompression>},
        {"tension", read_lab_test<D, LabTestKind::DirectTension>},
        {"brazilian", read_lab_test<D, LabTestKind::Brazilian>},
        {"biaxial", read_confined_test<D, 2>},
        {"triaxial", read_confined_test<D, 3>},
        {"cutting", read_cutting_test<D>},
    };
    return types;
}

}  // namespace

const std::vector<std::string>& experiment_type_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v;
        for (const ExperimentType<2>& t : experiment_types<2>()) v.push_back(t.name);
        return v;
    }();
    return names;
}

template <int D>
std::unique_ptr<Experiment<D>> read_experiment(TableReader& root, const std::string& type, Index rock_material) {
    const toml::node* n = root.node("scenario");
    static const toml::table empty;
    TableReader s(n && n->is_table() ? *n->as_table() : empty, "scenario", root.file());
    s.string("type", "free");
    std::unique_ptr<Experiment<D>> e;
    if (type != "cutting")
        for (const char* key : {"wear_coefficient", "dimensionless_wear_coefficient", "hardness"})
            if (s.has(key))
                s.fail(key, fmt::format("wears the cutting tool's mesh (type = \"cutting\"); a {} scenario's walls are planes "
                                        "without a mesh (allowed here: none)",
                                        type));
    for (const ExperimentType<D>& t : experiment_types<D>())
        if (t.name == type && t.read) e = t.read(s, rock_material);
    s.finish();
    return e;
}

template std::unique_ptr<Experiment<2>> read_experiment<2>(TableReader&, const std::string&, Index);
template std::unique_ptr<Experiment<3>> read_experiment<3>(TableReader&, const std::string&, Index);

}  // namespace rockdem::scenario_reading
