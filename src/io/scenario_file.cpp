#include "io/scenario_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/error.hpp"

namespace rockdem {

namespace {

constexpr real kInf = std::numeric_limits<real>::infinity();

/// Allowed interval of a number, with its unit for the message.
struct Range {
    real min = -kInf, max = kInf;
    bool min_open = false, max_open = false;
    const char* unit = "";
    bool contains(real v) const {
        return std::isfinite(v) && (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max);
    }
    std::string text() const {
        auto num = [](real v) { return std::isinf(v) ? std::string(v > 0 ? "inf" : "-inf") : fmt::format("{:g}", v); };
        return fmt::format("{}{}, {}{}{}{}", min_open ? "(" : "[", num(min), num(max), max_open ? ")" : "]",
                           *unit ? " " : "", unit);
    }
};
constexpr Range positive(const char* unit) { return {0, kInf, true, false, unit}; }
constexpr Range non_negative(const char* unit) { return {0, kInf, false, false, unit}; }

std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}

int line_of(const toml::node& n) { return int(n.source().begin.line); }

/// Reads one TOML table, remembering which keys were used, so that the rest can be reported as unknown.
class TableReader {
public:
    TableReader(const toml::table& t, std::string path, const std::string& file) : t_(t), path_(std::move(path)), file_(file) {}

    std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
    [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
        const toml::node* n = t_.get(key);
        throw InputError(file_, key_path(key), reason, n ? line_of(*n) : line_of(t_));
    }
    bool has(const std::string& key) {
        known_.insert(key);
        return t_.contains(key);
    }
    const toml::node* node(const std::string& key) {
        known_.insert(key);
        return t_.get(key);
    }

    real number(const std::string& key, Range range, std::optional<real> fallback = std::nullopt) {
        const toml::node* n = node(key);
        if (!n) {
            if (fallback) return *fallback;
            fail(key, "missing (a number in " + range.text() + ")");
        }
        std::optional<double> v = n->value<double>();
        if (!v || n->is_boolean()) fail(key, fmt::format("must be a number in {}", range.text()));
        if (!range.contains(*v)) fail(key, fmt::format("{:g} is outside {}", *v, range.text()));
        return *v;
    }
    long integer(const std::string& key, long lo, long hi, std::optional<long> fallback = std::nullopt) {
        const toml::node* n = node(key);
        if (!n) {
            if (fallback) return *fallback;
            fail(key, fmt::format("missing (an integer in [{}, {}])", lo, hi));
        }
        if (!n->is_integer()) fail(key, fmt::format("must be an integer in [{}, {}]", lo, hi));
        const long v = long(*n->value<int64_t>());
        if (v < lo || v > hi) fail(key, fmt::format("{} is outside [{}, {}]", v, lo, hi));
        return v;
    }
    bool boolean(const std::string& key, bool fallback) {
        const toml::node* n = node(key);
        if (!n) return fallback;
        if (!n->is_boolean()) fail(key, "must be true or false");
        return *n->value<bool>();
    }
    std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt) {
        const toml::node* n = node(key);
        if (!n) {
            if (fallback) return *fallback;
            fail(key, "missing (a string)");
        }
        if (!n->is_string()) fail(key, "must be a string");
        return std::string(*n->value<std::string>());
    }
    std::string choice(const std::string& key, const std::vector<std::string>& allowed, const std::string& fallback) {
        const std::string v = string(key, fallback);
        if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
            std::string list;
            for (auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
            fail(key, fmt::format("\"{}\" is not one of {}", v, list));
        }
        return v;
    }
    template <int D>
    Vec<D> vector(const std::string& key, std::optional<Vec<D>> fallback = std::nullopt) {
        const toml::node* n = node(key);
        if (!n) {
            if (fallback) return *fallback;
            fail(key, fmt::format("missing (an array of {} numbers in m or m/s)", D));
        }
        return to_vector<D>(*n, key);
    }
    template <int D>
    Vec<D> to_vector(const toml::node& n, const std::string& key) const {
        const toml::array* a = n.as_array();
        if (!a || a->size() != std::size_t(D)) fail(key, fmt::format("must be an array of {} numbers ({}D)", D, D));
        Vec<D> v;
        for (int k = 0; k < D; ++k) {
            std::optional<double> x = (*a)[std::size_t(k)].value<double>();
            if (!x || (*a)[std::size_t(k)].is_boolean() || !std::isfinite(*x)) fail(key, "components must be finite numbers");
            v[k] = *x;
        }
        return v;
    }
    template <int D>
    Spin<D> spin(const std::string& key) {
        if constexpr (D == 2) {
            return number(key, Range{-kInf, kInf, false, false, "rad/s"}, 0.0);
        } else {
            return vector<3>(key, Vec3{});
        }
    }
    /// Report keys that were never asked for.
    void finish() const {
        for (auto&& [k, v] : t_) {
            const std::string key(k.str());
            if (known_.count(key)) continue;
            std::string best;
            std::size_t best_d = 100;
            for (auto& c : known_) {
                const std::size_t d = edit_distance(key, c);
                if (d < best_d) best_d = d, best = c;
            }
            std::string reason = "unknown key";
            if (!best.empty() && best_d <= std::max<std::size_t>(2, key.size() / 3)) reason += "; did you mean '" + best + "'?";
            std::string all;
            for (auto& c : known_) all += (all.empty() ? "" : ", ") + c;
            reason += " (allowed here: " + all + ")";
            throw InputError(file_, key_path(key), reason, line_of(v));
        }
    }
    const toml::table& table() const { return t_; }
    const std::string& file() const { return file_; }

private:
    const toml::table& t_;
    std::string path_;
    const std::string& file_;
    std::set<std::string> known_;
};

/// The array of tables `key` (e.g. [[particles]]), or empty.
std::vector<const toml::table*> tables(TableReader& r, const std::string& key, bool required) {
    std::vector<const toml::table*> out;
    const toml::node* n = r.node(key);
    if (!n) {
        if (required) r.fail(key, "missing: at least one [[" + key + "]] table is needed");
        return out;
    }
    const toml::array* a = n->as_array();
    if (!a) r.fail(key, "must be an array of tables, written [[" + key + "]]");
    for (auto& e : *a) {
        if (!e.is_table()) r.fail(key, "must be an array of tables, written [[" + key + "]]");
        out.push_back(e.as_table());
    }
    return out;
}

void apply_override(toml::table& root, const std::string& assignment) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        throw InputError("--set", assignment, "expected section.key=value (value in TOML syntax)");
    const std::string path = assignment.substr(0, eq);
    std::string value = assignment.substr(eq + 1);
    toml::table parsed;
    try {
        parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
        try {  // a bare word is taken as a string: --set simulation.time_step=auto
            parsed = toml::parse("v = \"" + value + "\"");
        } catch (const toml::parse_error& e) {
            throw InputError("--set", path, "cannot read the value '" + value + "': " + std::string(e.description()));
        }
    }
    toml::table* t = &root;
    std::size_t start = 0;
    for (;;) {
        const auto dot_pos = path.find('.', start);
        const std::string part = path.substr(start, dot_pos == std::string::npos ? std::string::npos : dot_pos - start);
        if (part.empty()) throw InputError("--set", path, "empty key part");
        if (dot_pos == std::string::npos) {
            t->insert_or_assign(part, *parsed.get("v"));
            return;
        }
        toml::node* next = t->get(part);
        if (!next) {
            t->insert(part, toml::table{});
            next = t->get(part);
        }
        if (!next->is_table()) throw InputError("--set", path, "'" + part + "' is not a table");
        t = next->as_table();
        start = dot_pos + 1;
    }
}

const std::vector<std::string> kTopLevel = {"simulation", "materials", "interactions", "particles", "walls", "bonding"};

template <int D>
std::unique_ptr<World<D>> build_world(TableReader& root, Scenario& sc) {
    auto world = std::make_unique<World<D>>();
    World<D>& w = *world;
    const std::string& file = root.file();

    // [simulation]
    {
        const toml::node* sn = root.node("simulation");
        TableReader s(*sn->as_table(), "simulation", file);
        s.integer("dimension", 2, 3);
        if constexpr (D == 2) w.settings.thickness = s.number("thickness", positive("m"), 1.0);
        const bool has_duration = s.has("duration"), has_steps = s.has("steps");
        if (has_duration == has_steps) s.fail("duration", "give exactly one of simulation.duration [s] and simulation.steps");
        if (has_duration) sc.control.duration = s.number("duration", positive("s"));
        if (has_steps) sc.control.steps = s.integer("steps", 0, 4'000'000'000L);
        sc.control.output_interval = s.integer("output_interval", 1, 1'000'000'000L, 100);
        w.settings.gravity = s.vector<D>("gravity", Vec<D>{});
        const toml::node* dt = s.node("time_step");
        if (!dt || (dt->is_string() && *dt->value<std::string>() == "auto")) {
            w.settings.auto_time_step = true;
        } else {
            w.settings.auto_time_step = false;
            w.settings.time_step = s.number("time_step", positive("s (or \"auto\")"));
        }
        w.settings.time_step_safety = s.number("time_step_safety", Range{0, 1, true, false, ""}, 0.8);
        w.settings.allow_unstable_time_step = s.boolean("allow_unstable_time_step", false);
        const std::string damping = s.choice("damping", {"non_viscous", "per_component"}, "non_viscous");
        w.settings.damping_form = damping == "non_viscous" ? DampingForm::NonViscous : DampingForm::PerComponent;
        w.settings.neighbour_skin = s.number("neighbour_skin", non_negative("m"), 0.0);
        s.finish();
    }

    // [[materials]]
    for (const toml::table* t : tables(root, "materials", true)) {
        TableReader m(*t, "materials", file);
        Material mat;
        mat.name = m.string("name");
        if (w.find_material(mat.name) >= 0) m.fail("name", "material '" + mat.name + "' is defined twice");
        mat.density = m.number("density", positive("kg/m^3"));
        mat.translational_damping = m.number("translational_damping", Range{0, 1, false, true, ""}, 0.0);
        mat.rotational_damping = m.number("rotational_damping", Range{0, 1, false, true, ""}, mat.translational_damping);
        m.finish();
        w.add_material(mat);
    }
    auto material_by_name = [&](TableReader& r, const std::string& key) {
        const std::string name = r.string(key);
        const Index m = w.find_material(name);
        if (m < 0) {
            std::string list;
            for (auto& mm : w.materials) list += (list.empty() ? "" : ", ") + ("'" + mm.name + "'");
            r.fail(key, "unknown material '" + name + "' (defined: " + list + ")");
        }
        return m;
    };

    // [[interactions]]
    const char* stiffness_unit = D == 2 ? "Pa (N/m per m of thickness)" : "N/m";
    const char* strength_unit = D == 2 ? "N/m (per m of thickness)" : "N";
    for (const toml::table* t : tables(root, "interactions", true)) {
        TableReader c(*t, "interactions", file);
        const toml::node* mn = c.node("materials");
        if (!mn || !mn->is_array() || mn->as_array()->size() != 2 || !(*mn->as_array())[0].is_string() ||
            !(*mn->as_array())[1].is_string())
            c.fail("materials", "must be an array of two material names, e.g. [\"rock\", \"rock\"]");
        Index ab[2];
        for (int k = 0; k < 2; ++k) {
            const std::string name(*(*mn->as_array())[std::size_t(k)].value<std::string>());
            ab[k] = w.find_material(name);
            if (ab[k] < 0) c.fail("materials", "unknown material '" + name + "'");
        }
        ContactParams p;
        p.normal_stiffness = c.number("normal_stiffness", positive(stiffness_unit));
        p.shear_stiffness = c.number("shear_stiffness", non_negative(stiffness_unit), p.normal_stiffness);
        p.friction_coefficient = c.number("friction_coefficient", non_negative(""), 0.0);
        p.bond_tensile_strength = c.number("bond_tensile_strength", non_negative(strength_unit), 0.0);
        p.bond_shear_strength = c.number("bond_shear_strength", non_negative(strength_unit), 0.0);
        c.finish();
        w.set_interaction(ab[0], ab[1], p);
    }

    // [[particles]]
    for (const toml::table* t : tables(root, "particles", true)) {
        TableReader pr(*t, fmt::format("particles[{}]", w.particles.size()), file);
        ParticleSpec<D> spec;
        spec.position = pr.vector<D>("position");
        spec.velocity = pr.vector<D>("velocity", Vec<D>{});
        spec.angular_velocity = pr.spin<D>("angular_velocity");
        spec.radius = pr.number("radius", positive("m"));
        spec.material = material_by_name(pr, "material");
        const std::string c = pr.choice("constraint", {"free", "fixed", "velocity"}, "free");
        spec.constraint = c == "free" ? Constraint::Free : c == "fixed" ? Constraint::Fixed : Constraint::PrescribedVelocity;
        spec.rotation_locked = pr.boolean("rotation_locked", false);
        pr.finish();
        w.add_particle(spec);
    }

    // [[walls]]
    for (const toml::table* t : tables(root, "walls", false)) {
        TableReader wr(*t, fmt::format("walls[{}]", w.walls.size()), file);
        const std::string name = wr.string("name", fmt::format("wall{}", w.walls.size()));
        const std::string type = D == 2 ? wr.choice("type", {"plane", "polyline", "polygon"}, "plane")
                                        : wr.choice("type", {"plane", "triangles"}, "plane");
        const Index material = material_by_name(wr, "material");
        Index id = 0;
        if (type == "plane") {
            const Vec<D> point = wr.vector<D>("point");
            const Vec<D> normal = wr.vector<D>("normal");
            if (!(norm(normal) > 0)) wr.fail("normal", "must not be the zero vector");
            id = w.add_plane(name, point, normal, material);
        } else {
            const char* key = type == "triangles" ? "triangles" : "points";
            const toml::node* pn = wr.node(key);
            if (!pn || !pn->is_array()) wr.fail(key, "missing (an array of points)");
            std::vector<Vec<D>> pts;
            if (type == "triangles") {
                std::vector<WallPrimitive<D>> prims;
                for (auto& tri : *pn->as_array()) {
                    const toml::array* ta = tri.as_array();
                    if (!ta || ta->size() != 3) wr.fail(key, "each triangle is an array of 3 points [[x,y,z],[x,y,z],[x,y,z]]");
                    WallPrimitive<D> p;
                    p.kind = PrimitiveKind::Triangle;
                    for (int k = 0; k < 3; ++k) p.vertex[k] = wr.to_vector<D>((*ta)[std::size_t(k)], key);
                    for (int k = 0; k < 3; ++k) pts.push_back(p.vertex[k]);
                    if constexpr (D == 3)
                        if (!(norm(cross(p.vertex[1] - p.vertex[0], p.vertex[2] - p.vertex[0])) > 0))
                            wr.fail(key, "a triangle has zero area");
                    prims.push_back(p);
                }
                if (prims.empty()) wr.fail(key, "needs at least one triangle");
                Wall<D> wall;
                wall.name = name;
                wall.material = material;
                for (auto& q : pts) wall.centre += q / real(pts.size());
                id = w.add_wall(wall, prims);
            } else {
                for (auto& q : *pn->as_array()) pts.push_back(wr.to_vector<D>(q, key));
                const bool closed = type == "polygon";
                if (pts.size() < (closed ? 3u : 2u)) wr.fail(key, closed ? "a polygon needs at least 3 points" : "a polyline needs at least 2 points");
                for (std::size_t k = 0; k + (closed ? 0 : 1) < pts.size(); ++k)
                    if (!(norm(pts[(k + 1) % pts.size()] - pts[k]) > 0)) wr.fail(key, fmt::format("points {} and {} coincide", k, (k + 1) % pts.size()));
                id = w.add_polyline(name, pts, closed, material);
            }
        }
        auto& wall = w.walls[std::size_t(id)];
        wall.velocity = wr.vector<D>("velocity", Vec<D>{});
        wall.angular_velocity = wr.spin<D>("angular_velocity");
        if (wr.has("centre")) wall.centre = wr.vector<D>("centre");
        if (type == "plane" && norm(wall.angular_velocity) != 0)
            wr.fail("angular_velocity", "an infinite plane cannot rotate; use a polygon or triangles");
        wr.finish();
        for (std::size_t o = 0; o + 1 < w.walls.size(); ++o) {  // two walls in the same place are a mistake
            const auto& a = w.walls[o];
            if (a.primitive_count != wall.primitive_count) continue;
            bool same = true;
            for (Index q = 0; q < a.primitive_count && same; ++q) {
                const auto& pa = w.primitives[std::size_t(a.first_primitive + q)];
                const auto& pb = w.primitives[std::size_t(wall.first_primitive + q)];
                same = pa.kind == pb.kind && pa.vertex == pb.vertex && pa.normal == pb.normal;
            }
            if (same) wr.fail("name", "wall '" + wall.name + "' overlaps wall '" + a.name + "' exactly (same geometry)");
        }
    }

    // [bonding]
    if (const toml::node* bn = root.node("bonding")) {
        if (!bn->is_table()) root.fail("bonding", "must be a table [bonding]");
        TableReader b(*bn->as_table(), "bonding", file);
        if (b.has("gap_tolerance")) sc.bonds_installed += w.bond_touching_pairs(b.number("gap_tolerance", non_negative("m")));
        if (const toml::node* pn = b.node("pairs")) {
            const toml::array* a = pn->as_array();
            if (!a) b.fail("pairs", "must be an array of particle index pairs [[i, j], ...]");
            for (auto& e : *a) {
                const toml::array* q = e.as_array();
                if (!q || q->size() != 2 || !(*q)[0].is_integer() || !(*q)[1].is_integer())
                    b.fail("pairs", "each entry is a pair of particle indices [i, j]");
                const long i = long(*(*q)[0].value<int64_t>()), j = long(*(*q)[1].value<int64_t>());
                if (i < 0 || j < 0 || i >= w.particles.size() || j >= w.particles.size() || i == j)
                    b.fail("pairs", fmt::format("[{}, {}]: indices must be distinct and in [0, {}]", i, j, w.particles.size() - 1));
                w.add_bond(Index(i), Index(j));
                ++sc.bonds_installed;
            }
        }
        b.finish();
    }
    return world;
}

}  // namespace

Scenario read_scenario(const std::string& text, const std::string& file_name, const std::vector<std::string>& overrides) {
    toml::table root_table;
    try {
        root_table = toml::parse(text, file_name);
    } catch (const toml::parse_error& e) {
        throw InputError(file_name, "", "TOML syntax error: " + std::string(e.description()), int(e.source().begin.line));
    }
    for (const auto& o : overrides) apply_override(root_table, o);

    Scenario sc;
    sc.file = file_name;
    sc.name = std::filesystem::path(file_name).stem().string();
    TableReader root(root_table, "", file_name);
    const toml::node* sim = root.node("simulation");
    if (!sim || !sim->is_table()) root.fail("simulation", "missing: a [simulation] table is needed");
    const toml::node* dim = sim->as_table()->get("dimension");
    if (!dim || !dim->is_integer() || (*dim->value<int64_t>() != 2 && *dim->value<int64_t>() != 3))
        throw InputError(file_name, "simulation.dimension", "missing or not 2 or 3 (2: discs per metre, 3: spheres)",
                         dim ? line_of(*dim) : line_of(*sim));
    sc.dimension = int(*dim->value<int64_t>());
    try {
        if (sc.dimension == 2) {
            auto w = build_world<2>(root, sc);
            root.finish();
            w->prepare();
            sc.world = std::move(w);
        } else {
            auto w = build_world<3>(root, sc);
            root.finish();
            w->prepare();
            sc.world = std::move(w);
        }
    } catch (const InputError& e) {
        if (!e.file().empty()) throw;
        throw InputError(file_name, e.key(), e.reason());
    }
    return sc;
}

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides) {
    std::ifstream in(path);
    if (!in) throw InputError(path, "", "cannot open the scenario file");
    std::stringstream ss;
    ss << in.rdbuf();
    return read_scenario(ss.str(), path, overrides);
}

}  // namespace rockdem
