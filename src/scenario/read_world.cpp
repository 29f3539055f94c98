// The world of a scenario file: [simulation] (the run control and the world's settings), [[materials]],
// [[interactions]] (the contact law's parameters for each pair of materials), the particles ([specimen] in
// read_specimen.cpp, or [[particles]] one by one), [[walls]], [output] and [bonding] (read_specimen.cpp).
#include <algorithm>
#include <map>
#include <utility>

#include "scenario/scenario_sections.hpp"

namespace rockdem::scenario_reading {

namespace {

/// [simulation]
template <int D>
void read_simulation(TableReader& root, World<D>& w, Scenario& sc) {
    const toml::node* sn = root.node("simulation");
    TableReader s(*sn->as_table(), "simulation", root.file());
    s.integer("dimension", 2, 3);
    if constexpr (D == 2) w.settings.thickness = s.number("thickness", kThickness, 1.0);
    const bool has_duration = s.has("duration"), has_steps = s.has("steps");
    if (has_duration && has_steps) s.fail("steps", "give only one of simulation.duration [s] and simulation.steps");
    if (sc.type == "free" && !has_duration && !has_steps)
        s.fail_missing("duration", "missing: give simulation.duration [s] or simulation.steps (a test with a stop rule may omit both)");
    if (has_duration) sc.control.duration = s.number("duration", positive("s"));
    if (has_steps) sc.control.steps = s.integer("steps", 0, 4'000'000'000L);
    sc.control.max_steps = s.number("max_steps", Range{1, 1e15, false, false, "steps"}, 1e9);
    sc.control.output_interval = s.integer("output_interval", 1, 1'000'000'000L, 100);
    sc.control.threads = int(s.integer("threads", 0, 1024, 0));
    sc.control.checkpoint_interval = s.integer("checkpoint_interval", 0, 4'000'000'000L, 0);
    sc.control.domain_limit = s.number("domain_limit", non_negative("m"), 0.0);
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
    w.settings.renumber_interval = s.integer("renumber_interval", 0, 4'000'000'000L, 1000);
    s.finish();
}

/// [[materials]]
template <int D>
void read_materials(TableReader& root, World<D>& w) {
    const std::string& file = root.file();
    for (const toml::table* t : tables(root, "materials", true)) {
        TableReader m(*t, "materials", file);
        m.echo_as(fmt::format("materials[{}]", w.materials.size()));
        Material mat;
        mat.name = m.string("name");
        if (w.find_material(mat.name) >= 0) m.fail("name", "material '" + mat.name + "' is defined twice");
        mat.density = m.number("density", kDensity);
        mat.translational_damping = m.number("translational_damping", Range{0, 1, false, true, ""}, 0.0);
        mat.rotational_damping = m.number("rotational_damping", Range{0, 1, false, true, ""}, mat.translational_damping);
        m.finish();
        w.add_material(mat);
    }
}

/// One [[interactions]] table's parameters for model M, as M declares them (contact/contact_model.hpp): each key in
/// its range, with its default. A key of another model is refused by name.
template <int D, typename M>
typename M::Parameters read_model_parameters(TableReader& c) {
    for (std::size_t other = 0; other < ContactModels::count; ++other)
        with_contact_model(other, [&](auto model) {
            using N = decltype(model);
            for (const auto& q : N::parameters) {
                bool mine = false;
                for (const auto& own : M::parameters) mine = mine || std::string(own.key) == q.key;
                if (mine || !c.has(q.key)) continue;
                std::string keys;
                for (const auto& own : M::parameters) keys += (keys.empty() ? "" : ", ") + std::string(own.key);
                c.fail(q.key, fmt::format("is a parameter of model \"{}\", not of this interaction's model \"{}\" (whose "
                                          "parameters are {})",
                                          N::name, M::name, keys));
            }
        });
    typename M::Parameters p{};
    std::map<std::string, real> given;  // each key's value in the file's unit, for the defaults "same as"
    for (const auto& q : M::parameters) {
        const Range range{q.min, q.max, q.min_open, q.max_open, q.unit(D)};
        std::optional<real> fallback;
        if (q.fallback_rule == ParameterDefault::Value) fallback = q.fallback;
        if (q.fallback_rule == ParameterDefault::SameAs) fallback = given.at(q.same_as);
        const real v = given[q.key] = c.number(q.key, range, fallback);
        p.*q.member = q.to_member == 1 ? v : v * q.to_member;
    }
    return p;
}

/// [[interactions]]: per pair of materials, its contact model (`model`, the registry's names, contact/contact_models.hpp)
/// and that model's parameters.
template <int D>
void read_interactions(TableReader& root, World<D>& w) {
    const std::string& file = root.file();
    std::vector<std::string> models;
    ContactModels::for_each([&](auto model, std::size_t) { models.push_back(decltype(model)::name); });
    int interaction_index = 0;
    std::map<std::pair<Index, Index>, std::pair<int, std::string>> interaction_of_pair;  // -> (index, file:line)
    for (const toml::table* t : tables(root, "interactions", true)) {
        TableReader c(*t, "interactions", file);
        c.echo_as(fmt::format("interactions[{}]", interaction_index++));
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
        const auto [first, is_new] = interaction_of_pair.try_emplace(std::minmax(ab[0], ab[1]), interaction_index - 1, where(*mn));
        if (!is_new)
            c.fail("materials", fmt::format("interactions[{}] gives the pair [\"{}\", \"{}\"] again: interactions[{}] ({}) "
                                            "already does (in either order); give one interaction per pair of materials",
                                            interaction_index - 1, w.materials[std::size_t(ab[0])].name,
                                            w.materials[std::size_t(ab[1])].name, first->second.first, first->second.second));
        const int model = find_contact_model(c.choice("model", models, Brittle::name));
        with_contact_model(std::size_t(model), [&](auto m) {
            using M = decltype(m);
            const typename M::Parameters p = read_model_parameters<D, M>(c);
            c.finish();
            w.interactions.template set_model<M>(ab[0], ab[1], p);
        });
    }
}

/// [[particles]], listed one by one (`required` when there is no [specimen]), after the specimen's; no two
/// particles at the same place. `specimen_file`: the specimen was read from a CSV file, row `file_rows[k]`
/// for particle k.
template <int D>
void read_listed_particles(TableReader& root, World<D>& w, Scenario& sc, bool specimen_file,
                           const std::vector<long>& file_rows, bool required) {
    const std::string& file = root.file();
    const std::vector<const toml::table*> particle_tables = tables(root, "particles", required);
    for (const toml::table* t : particle_tables) {
        TableReader pr(*t, fmt::format("particles[{}]", w.particles.size()), file);
        ParticleSpec<D> spec;
        spec.position = pr.vector<D>("position");
        spec.velocity = pr.vector<D>("velocity", Vec<D>{});
        spec.angular_velocity = pr.spin<D>("angular_velocity");
        spec.radius = pr.number("radius", kRadius);
        spec.material = material_by_name(pr, w, "material");
        const std::string c = pr.choice("constraint", {"free", "fixed", "velocity", "pinned"}, "free");
        spec.constraint = c == "free"    ? Constraint::Free
                          : c == "fixed" ? Constraint::Fixed
                          : c == "pinned" ? Constraint::Pinned
                                          : Constraint::PrescribedVelocity;
        spec.rotation_locked = pr.boolean("rotation_locked", false);
        pr.finish();
        w.add_particle(spec);
    }
    if (w.particles.size() == 0)
        root.fail("particles", "the scenario has no particles: give at least one [[particles]] table or a [specimen]");
    const std::size_t listed_from = std::size_t(w.particles.size()) - particle_tables.size();
    if (!particle_tables.empty())
        if (const auto same = coincident_pair(w.particles.position)) {
            auto name = [&](std::size_t k) {
                if (k >= listed_from)
                    return fmt::format("particles[{}] (line {})", k - listed_from, line_of(*particle_tables[k - listed_from]));
                if (specimen_file) return fmt::format("row {} of '{}'", file_rows[k], sc.specimen["source"].get<std::string>());
                return fmt::format("specimen particle {}", k);
            };
            throw InputError(file, "particles", fmt::format("{} and {} are at the same position ({}): every particle needs a "
                                                            "centre of its own", name(same->first), name(same->second),
                                                            position_text(w.particles.position[same->first])),
                             same->second >= listed_from ? line_of(*particle_tables[same->second - listed_from]) : 0);
        }
}

/// [[walls]]
template <int D>
void read_walls(TableReader& root, World<D>& w) {
    const std::string& file = root.file();
    for (const toml::table* t : tables(root, "walls", false)) {
        TableReader wr(*t, fmt::format("walls[{}]", w.walls.size()), file);
        const std::string name = wr.string("name", fmt::format("wall{}", w.walls.size()));
        const std::string type = D == 2 ? wr.choice("type", {"plane", "polyline", "polygon"}, "plane")
                                        : wr.choice("type", {"plane", "triangles"}, "plane");
        const Index material = material_by_name(wr, w, "material");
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
}

/// [output]
void read_output(TableReader& root, Scenario& sc) {
    const toml::node* on = root.node("output");
    if (!on) return;
    if (!on->is_table()) root.fail("output", "must be a table [output]");
    TableReader o(*on->as_table(), "output", root.file());
    sc.control.vtk_interval = o.integer("vtk_interval", 0, 1'000'000'000L, 0);
    if (const toml::node* tn = o.node("snapshot_times")) {
        if (!tn->is_array()) o.fail("snapshot_times", "must be an array of times in s, e.g. [0.002, 0.0065]");
        for (auto& e : *tn->as_array()) {
            const std::optional<double> t = e.value<double>();
            if (!t || e.is_boolean() || !(*t >= 0) || !std::isfinite(*t)) o.fail("snapshot_times", "entries must be times >= 0 s");
            sc.control.snapshot_times.push_back(*t);
        }
        std::sort(sc.control.snapshot_times.begin(), sc.control.snapshot_times.end());
    }
    sc.control.snapshot_colouring = o.choice("snapshot_colouring", {"bonds", "fragments", "speed"}, "bonds");
    o.finish();
}

}  // namespace

template <int D>
Index material_by_name(TableReader& r, const World<D>& w, const std::string& key) {
    const std::string name = r.string(key);
    const Index m = w.find_material(name);
    if (m < 0) {
        std::string list;
        for (auto& mm : w.materials) list += (list.empty() ? "" : ", ") + ("'" + mm.name + "'");
        r.fail(key, "unknown material '" + name + "' (defined: " + list + ")");
    }
    return m;
}

template <int D>
std::unique_ptr<World<D>> build_world(TableReader& root, Scenario& sc) {
    auto world = std::make_unique<World<D>>();
    World<D>& w = *world;
    read_simulation(root, w, sc);
    read_materials(root, w);
    read_interactions(root, w);
    // [specimen], then [[particles]] (listed by hand; required when there is no specimen)
    const bool has_specimen = root.has("specimen");
    std::vector<long> file_rows;
    const bool specimen_file = has_specimen && read_specimen<D>(root, w, sc, file_rows);
    read_listed_particles(root, w, sc, specimen_file, file_rows, !has_specimen);
    read_walls(root, w);
    read_output(root, sc);
    read_bonding(root, w, sc);
    // A file's order is whatever wrote it: number the particles along the space-filling curve for locality (a
    // generated specimen already is). Last, once everything that names particles by their input number has
    // been read ([bonding] pairs, the bond strengths' draw); from here on particles.id keeps those numbers.
    if (specimen_file && w.settings.renumber_interval > 0 && w.renumber_along_curve())
        sc.specimen["renumbered"] = "along the Z-order curve for locality; the outputs keep the file's row numbers";
    return world;
}

template Index material_by_name<2>(TableReader&, const World<2>&, const std::string&);
template Index material_by_name<3>(TableReader&, const World<3>&, const std::string&);
template std::unique_ptr<World<2>> build_world<2>(TableReader&, Scenario&);
template std::unique_ptr<World<3>> build_world<3>(TableReader&, Scenario&);

}  // namespace rockdem::scenario_reading
