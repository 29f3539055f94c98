#include "io/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unordered_map>

#include <fmt/format.h>

#include "core/permutation.hpp"
#include "engine/world.hpp"

namespace rockdem {

namespace {

constexpr std::uint32_t kEndianMarker = 0x01020304;
// magic 12 + version 4 + endian 4 + dimension 4 + particles 8 + fingerprint 8 + payload size 8 + checksum 8
constexpr std::size_t kHeaderBytes = 12 + 4 + 4 + 4 + 8 + 8 + 8 + 8;

/// FNV-1a, 64 bits.
struct Fnv {
    std::uint64_t h = 14695981039346656037ull;
    void bytes(const void* p, std::size_t n) {
        const auto* c = static_cast<const unsigned char*>(p);
        for (std::size_t k = 0; k < n; ++k) h = (h ^ c[k]) * 1099511628211ull;
    }
    template <typename T>
    void value(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        bytes(&v, sizeof(T));
    }
    void string(const std::string& s) {
        value<std::uint64_t>(s.size());
        bytes(s.data(), s.size());
    }
};

/// The name a field of a contact list has in a checkpoint: the list's own ("shear_displacement"), or a model's
/// history field prefixed by the model's name ("parallel_bond.moment").
template <int D, typename Owner, typename Field>
std::string field_name(const Field& f) {
    if constexpr (std::is_same_v<std::remove_const_t<Owner>, ContactList<D>>)
        return f.name;
    else
        return std::string(model_of_history<D, std::remove_const_t<Owner>>()) + "." + f.name;
}

/// A contact list, field by field as it declares them (ContactList::fields, each model's History<D>::fields), each
/// as its name, its size per slot and its array.
template <int D>
void write_list(CheckpointWriter& o, const ContactList<D>& c) {
    o.value<std::uint64_t>(c.size());
    std::uint64_t fields = 0;
    c.for_each_field([&](const auto&, const auto&) { ++fields; });
    o.value(fields);
    c.for_each_field([&](const auto& f, const auto& owner) {
        o.string(field_name<D, std::remove_reference_t<decltype(owner)>>(f));
        o.value<std::uint64_t>(sizeof(typename std::remove_cvref_t<decltype(f)>::value_type));
        o.array(owner.*f.array);
    });
}

/// The names of a contact list's fields in the messages.
struct ListFields {
    const char *i, *j, *pair, *state, *bond_length, *bond_strength_factor, *shear_displacement, *normal_force, *force, *torque,
        *moment, *arm;
};
constexpr ListFields kContactFields{"contacts.i", "contacts.j", "contacts.pair", "contacts.state", "contacts.bond_length",
                                    "contacts.bond_strength_factor", "contacts.shear_displacement", "contacts.normal_force",
                                    "contacts.force", "contacts.torque", "contacts.moment", "contacts.arm"};
constexpr ListFields kWallContactFields{"wall_contacts.i", "wall_contacts.j", "wall_contacts.pair", "wall_contacts.state",
                                        "wall_contacts.bond_length", "wall_contacts.bond_strength_factor",
                                        "wall_contacts.shear_displacement", "wall_contacts.normal_force", "wall_contacts.force",
                                        "wall_contacts.torque", "wall_contacts.moment", "wall_contacts.arm"};

/// A contact list, checked: every index in range, each pair once and in the list's order ((i, j) ascending,
/// i < j for particle pairs), the material pair that of its two ends, and every number finite and in range.
/// `material_of_j`: the material of partner j (a particle, or a wall primitive's wall).
template <int D, typename MaterialOfJ>
ContactList<D> read_list(CheckpointReader& in, const char* what, const World<D>& w, const ContactList<D>& scenario_list,
                         Index j_limit, bool particle_pairs, MaterialOfJ material_of_j) {
    using R = CheckpointReader;
    ContactList<D> c;
    for (std::size_t m = 0; m < ContactModels::count; ++m)
        if (scenario_list.uses_model(m)) c.use_model(m);
    const Index particles = w.particles.size();
    const std::uint64_t n = in.count(what, 15);
    // The fields the scenario's list holds, each by its name, in the order of their declarations.
    std::uint64_t expected = 0;
    c.for_each_field([&](const auto&, const auto&) { ++expected; });
    const std::uint64_t fields = in.value<std::uint64_t>();
    if (fields != expected)
        in.fail(fmt::format("{}: {} fields per contact where this scenario's contact models have {}", what, fields, expected));
    c.for_each_field([&](const auto& f, auto& owner) {
        const std::string name = field_name<D, std::remove_reference_t<decltype(owner)>>(f);
        const std::string stored = in.string();
        if (stored != name) in.fail(fmt::format("{}: the field '{}' where '{}' is expected (another contact model?)", what, stored, name));
        const auto bytes = in.value<std::uint64_t>();
        if (bytes != sizeof(typename std::remove_cvref_t<decltype(f)>::value_type))
            in.fail(fmt::format("{}: the field '{}' has {} bytes per contact where this build has {}", what, name, bytes,
                                sizeof(typename std::remove_cvref_t<decltype(f)>::value_type)));
        in.array(owner.*f.array, what, n);
    });
    const ListFields& f = particle_pairs ? kContactFields : kWallContactFields;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const long e = long(k);
        if (c.i[k] < 0 || c.i[k] >= particles)
            in.refuse(f.i, "contact", e, fmt::format("particle {} is outside [0, {}]", c.i[k], particles - 1));
        if (c.j[k] < 0 || c.j[k] >= j_limit)
            in.refuse(f.j, "contact", e,
                      fmt::format("{} {} is outside [0, {}]", particle_pairs ? "particle" : "wall primitive", c.j[k], j_limit - 1));
        if (particle_pairs && c.i[k] >= c.j[k])
            in.refuse(f.j, "contact", e, fmt::format("the pair ({}, {}) is not ordered i < j, as the list requires", c.i[k], c.j[k]));
        if (k > 0 && !(c.i[k - 1] < c.i[k] || (c.i[k - 1] == c.i[k] && c.j[k - 1] < c.j[k])))
            in.refuse(f.i, "contact", e, fmt::format("the pair ({}, {}) does not follow ({}, {}): the list is sorted by (i, j), each pair once",
                                                        c.i[k], c.j[k], c.i[k - 1], c.j[k - 1]));
        const int pair = w.interactions.pair_index(w.particles.material[c.i[k]], material_of_j(c.j[k]));
        if (c.pair[k] != pair)
            in.refuse(f.pair, "contact", e, fmt::format("material pair {} where its two ends' materials give {}", c.pair[k], pair));
        if (c.state[k] & ~kAllStateBits)
            in.refuse(f.state, "contact", e, fmt::format("state bits {} are outside [0, {}]", int(c.state[k]), int(kAllStateBits)));
        if (bool(c.state[k] & kOtherModel) != (w.interactions.by_pair_index(pair).model != model_number<Brittle>()))
            in.refuse(f.state, "contact", e, fmt::format("state bits {}: the other-model bit does not match the pair's model '{}'",
                                                         int(c.state[k]), contact_model_name(w.interactions.by_pair_index(pair).model)));
        in.check(c.bond_length[k], f.bond_length, "contact", e,
                 c.bonded(k) ? R::Range{0, kMaxMagnitude, "m", true} : R::Range{0, kMaxMagnitude, "m"});
        in.check(c.bond_strength_factor[k], f.bond_strength_factor, "contact", e, R::non_negative(""));
        in.check_components(c.shear_displacement[k], f.shear_displacement, "contact", e, R::finite("m"));
        in.check(c.normal_force[k], f.normal_force, "contact", e, R::finite(D == 2 ? "N/m" : "N"));
        const auto& load = c.load[k];
        in.check_components(load.force, f.force, "contact", e, R::finite(D == 2 ? "N/m" : "N"));
        if constexpr (D == 2) {
            for (real t : load.torque) in.check(t, f.torque, "contact", e, R::finite("N m/m"));
        } else {
            in.check_components(load.moment, f.moment, "contact", e, R::finite("N"));
            for (real a : load.arm) in.check(a, f.arm, "contact", e, R::magnitude("m"));
        }
    }
    return c;
}

}  // namespace

/// The one place that reads and writes World's private state (a friend of World).
template <int D>
struct CheckpointAccess {

    static void save(CheckpointWriter& o, const World<D>& w) {
        o.tag("WRLD");
        o.value(w.time_), o.value(w.step_), o.value(w.dt_), o.value(w.skin_), o.value<std::int64_t>(w.rebuilds_);
        const auto& p = w.particles;
        o.array(p.position), o.array(p.velocity), o.array(p.angular_velocity), o.array(p.orientation);
        o.array(p.radius), o.array(p.mass), o.array(p.inertia), o.array(p.material), o.array(p.constraint);
        o.array(p.rotation_locked), o.array(p.prescribed_velocity), o.array(p.force), o.array(p.torque);
        o.array(p.initial_position), o.array(p.id);
        o.value<std::int64_t>(w.renumber_count_), o.value<std::int64_t>(w.last_renumber_step_);
        write_list(o, w.contacts);
        o.value<std::uint64_t>(w.walls.size());
        for (const auto& wall : w.walls) {
            o.string(wall.name);
            o.value(wall.material), o.value(wall.velocity), o.value(wall.angular_velocity), o.value(wall.centre);
            o.value(wall.first_primitive), o.value(wall.primitive_count), o.value(wall.force), o.value(wall.moment);
            o.value(wall.displacement), o.value(wall.work);
        }
        o.value<std::uint64_t>(w.primitives.size());
        for (const auto& pr : w.primitives) {
            o.value(std::uint8_t(pr.kind)), o.value(pr.vertex), o.value(pr.normal), o.value(pr.wall), o.value(pr.neighbour);
        }
        write_list(o, w.wall_contacts);
        o.value<std::uint64_t>(w.broken_bonds.size());
        for (const auto& e : w.broken_bonds) {
            o.value(e.time), o.value<std::int64_t>(e.step), o.value(e.i), o.value(e.j), o.value(e.point);
            o.value(std::uint8_t(e.mode)), o.value(e.normal_force), o.value(e.shear_force);
        }
        o.value<std::uint64_t>(w.notices.size());
        for (const auto& s : w.notices) o.string(s);
        o.array(w.position_at_build_);
        o.array(w.primitive_at_build_);
        o.array(w.clearance_), o.array(w.wall_clearance_);
        o.array(w.kinetic_energy_h_);
        if (w.settings.confining_pressure != 0) o.value<std::int64_t>(w.surface_rebuild_), o.array(w.confining_force_);
    }

    /// Reads into `w` (a copy of `scenario`, the world built from the scenario; the caller swaps it in when all
    /// is read), checking every value as the scenario reader checks its own: finite and in range, every index
    /// in range, and what the set-up fixes (each particle's radius, mass, inertia, material, constraint,
    /// rotation lock and initial position, the skin, a fixed time step) the same as the scenario's.
    static void load(CheckpointReader& in, World<D>& w, const World<D>& scenario) {
        using R = CheckpointReader;
        const char* force_unit = D == 2 ? "N/m" : "N";
        const char* moment_unit = D == 2 ? "N m/m" : "N m";
        in.tag("WRLD");
        const Index n = w.particles.size();
        const std::uint64_t un = std::uint64_t(n);
        in.value(w.time_), in.value(w.step_), in.value(w.dt_), in.value(w.skin_);
        w.rebuilds_ = long(in.value<std::int64_t>());
        in.check(w.time_, "time", nullptr, -1, R::non_negative("s"));
        if (w.step_ < 0) in.refuse("step", nullptr, -1, fmt::format("{} is below 0", w.step_));
        if (w.rebuilds_ < 0) in.refuse("neighbour_rebuilds", nullptr, -1, fmt::format("{} is below 0", w.rebuilds_));
        // The time step: a fixed one is the scenario's; the automatic one only ever shrinks from its start.
        if (scenario.settings.auto_time_step)
            in.check(w.dt_, "time_step", nullptr, -1, R::Range{0, scenario.dt_, "s (the automatic step at the start)", true});
        else if (w.dt_ != scenario.dt_)
            in.refuse("time_step", nullptr, -1, fmt::format("{:g} s where the scenario's fixed time step is {:g} s", w.dt_, scenario.dt_));
        if (!(w.time_ + w.dt_ > w.time_))
            in.refuse("time_step", nullptr, -1, fmt::format("{:g} s does not advance the time {:g} s", w.dt_, w.time_));
        if (w.skin_ != scenario.skin_)
            in.refuse("skin", nullptr, -1, fmt::format("{:g} m where the scenario's is {:g} m", w.skin_, scenario.skin_));

        auto& p = w.particles;
        in.array(p.position, "positions", un), in.array(p.velocity, "velocities", un);
        in.array(p.angular_velocity, "angular velocities", un), in.array(p.orientation, "orientations", un);
        in.array(p.radius, "radii", un), in.array(p.mass, "masses", un), in.array(p.inertia, "inertias", un);
        in.array(p.material, "particle materials", un), in.array(p.constraint, "constraints", un);
        in.array(p.rotation_locked, "rotation locks", un), in.array(p.prescribed_velocity, "prescribed velocities", un);
        in.array(p.force, "forces", un), in.array(p.torque, "torques", un);
        in.array(p.initial_position, "initial positions", un), in.array(p.id, "particle numbers", un);
        const std::optional<std::vector<Index>> index_of_id = inverse_permutation(p.id);
        if (!index_of_id) in.refuse("particles.id", nullptr, -1, "the particle numbers are not each of 0..n-1 once");
        in.check_each(p.position, "particles.position", "particle", R::magnitude("m"));
        in.check_each(p.velocity, "particles.velocity", "particle", R::magnitude("m/s"));
        in.check_each(p.angular_velocity, "particles.angular_velocity", "particle", R::finite("rad/s"));
        in.check_each(p.radius, "particles.radius", "particle", R::Range{0, kMaxMagnitude, "m", true});
        in.check_each(p.mass, "particles.mass", "particle", R::positive(D == 2 ? "kg/m" : "kg"));
        in.check_each(p.inertia, "particles.inertia", "particle", R::positive(D == 2 ? "kg m^2/m" : "kg m^2"));
        in.check_each(p.prescribed_velocity, "particles.prescribed_velocity", "particle", R::magnitude("m/s"));
        in.check_each(p.force, "particles.force", "particle", R::finite(force_unit));
        in.check_each(p.torque, "particles.torque", "particle", R::finite(moment_unit));
        in.check_each(p.initial_position, "particles.initial_position", "particle", R::magnitude("m"));
        const std::vector<Index> scenario_index = scenario.index_of_id();
        for (Index k = 0; k < n; ++k) {
            if constexpr (D == 2) {
                in.check(p.orientation[k], "particles.orientation", "particle", k, R::finite("rad"));
            } else {
                in.check_components(p.orientation[k], "particles.orientation", "particle", k, R::Range{-1 - 1e-6, 1 + 1e-6, ""});
                const auto& q = p.orientation[k];
                const real norm_q = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
                if (!(std::abs(norm_q - 1) <= 1e-6))
                    in.refuse("particles.orientation", "particle", k, fmt::format("the quaternion's norm {:.9g} is not 1 (within 1e-6)", norm_q));
            }
            if (p.material[k] < 0 || p.material[k] >= Index(w.materials.size()))
                in.refuse("particles.material", "particle", k, fmt::format("material {} is outside [0, {}]", p.material[k], w.materials.size() - 1));
            if (std::uint8_t(p.constraint[k]) > std::uint8_t(Constraint::Pinned))
                in.refuse("particles.constraint", "particle", k,
                          fmt::format("constraint {} is outside [0, {}]", int(p.constraint[k]), int(Constraint::Pinned)));
            if (p.rotation_locked[k] > 1)
                in.refuse("particles.rotation_locked", "particle", k, fmt::format("{} is neither 0 nor 1", int(p.rotation_locked[k])));
            // What the set-up fixes: the same as the scenario's particle of the same input number.
            const Index s = scenario_index[std::size_t(p.id[k])];
            const auto& sp = scenario.particles;
            // The texts of a difference are made only where there is one (this runs for every particle).
            auto same = [&](const auto& mine, const auto& theirs, const char* field, const char* format) {
                if (!(mine == theirs))
                    in.refuse(field, "particle", k,
                              fmt::format("{} where the scenario's particle {} (input number) has {}",
                                          fmt::format(fmt::runtime(format), mine), p.id[k], fmt::format(fmt::runtime(format), theirs)));
            };
            same(p.radius[k], sp.radius[s], "particles.radius", "{:g} m");
            same(p.mass[k], sp.mass[s], "particles.mass", "{:g}");
            same(p.inertia[k], sp.inertia[s], "particles.inertia", "{:g}");
            if (p.material[k] != sp.material[s])
                in.refuse("particles.material", "particle", k,
                          fmt::format("material {} where the scenario's particle {} (input number) has {}", p.material[k], p.id[k], sp.material[s]));
            if (p.constraint[k] != sp.constraint[s])
                in.refuse("particles.constraint", "particle", k,
                          fmt::format("constraint {} where the scenario's particle {} (input number) has {}", int(p.constraint[k]), p.id[k],
                                      int(sp.constraint[s])));
            same(int(p.rotation_locked[k]), int(sp.rotation_locked[s]), "particles.rotation_locked", "{}");
            if (!(p.initial_position[k] == sp.initial_position[s]))
                in.refuse("particles.initial_position", "particle", k,
                          fmt::format("another initial position where the scenario's particle {} (input number) has another", p.id[k]));
        }
        w.renumber_count_ = long(in.value<std::int64_t>());
        w.last_renumber_step_ = long(in.value<std::int64_t>());
        if (w.renumber_count_ < 0 || w.last_renumber_step_ < 0 || w.last_renumber_step_ > w.step_)
            in.refuse("renumberings", nullptr, -1,
                      fmt::format("count {} or step {} is outside [0, the step {}]", w.renumber_count_, w.last_renumber_step_, w.step_));
        w.new_index_of_old_.clear();
        w.contacts = read_list<D>(in, "particle contacts", w, scenario.contacts, n, true, [&](Index j) { return w.particles.material[j]; });
        // An intact bond is one of the scenario's, with its length and strength factor (by input numbers).
        std::unordered_map<std::uint64_t, std::size_t> scenario_bond;
        auto pair_key = [&](Index a, Index b) { return std::uint64_t(std::min(a, b)) * un + std::uint64_t(std::max(a, b)); };
        const ContactList<D>& sc = scenario.contacts;
        for (std::size_t k = 0; k < sc.size(); ++k)
            if (sc.bonded(k)) scenario_bond.emplace(pair_key(scenario.particles.id[sc.i[k]], scenario.particles.id[sc.j[k]]), k);
        const ContactList<D>& c = w.contacts;
        for (std::size_t k = 0; k < c.size(); ++k) {
            if (!c.bonded(k)) continue;
            const Index a = p.id[c.i[k]], b = p.id[c.j[k]];
            const auto found = scenario_bond.find(pair_key(a, b));
            if (found == scenario_bond.end())
                in.refuse("contacts.state", "contact", long(k),
                          fmt::format("an intact bond between particles {} and {} (input numbers), which the scenario does not bond", a, b));
            if (c.bond_length[k] != sc.bond_length[found->second])
                in.refuse("contacts.bond_length", "contact", long(k),
                          fmt::format("{:g} m where the scenario's bond has {:g} m", c.bond_length[k], sc.bond_length[found->second]));
            if (c.bond_strength_factor[k] != sc.bond_strength_factor[found->second])
                in.refuse("contacts.bond_strength_factor", "contact", long(k),
                          fmt::format("{:g} where the scenario's bond has {:g}", c.bond_strength_factor[k], sc.bond_strength_factor[found->second]));
        }

        const std::uint64_t walls = in.count("walls", 8);
        if (walls != w.walls.size())
            in.fail(fmt::format("it holds {} walls where the scenario has {}", walls, w.walls.size()));
        for (std::size_t k = 0; k < w.walls.size(); ++k) {
            auto& wall = w.walls[k];
            const long e = long(k);
            const std::string name = in.string();
            if (name != wall.name) in.fail(fmt::format("wall '{}' where the scenario has '{}'", name, wall.name));
            const Index first = wall.first_primitive, count = wall.primitive_count, material = wall.material;
            in.value(wall.material), in.value(wall.velocity), in.value(wall.angular_velocity), in.value(wall.centre);
            in.value(wall.first_primitive), in.value(wall.primitive_count), in.value(wall.force), in.value(wall.moment);
            in.value(wall.displacement), in.value(wall.work);
            if (wall.first_primitive != first || wall.primitive_count != count || wall.material != material)
                in.refuse("walls", "wall", e, "'" + name + "' has other primitives or another material than the scenario's");
            in.check_components(wall.velocity, "walls.velocity", "wall", e, R::magnitude("m/s"));
            in.check_components(wall.angular_velocity, "walls.angular_velocity", "wall", e, R::finite("rad/s"));
            in.check_components(wall.centre, "walls.centre", "wall", e, R::magnitude("m"));
            in.check_components(wall.force, "walls.force", "wall", e, R::finite(force_unit));
            in.check_components(wall.moment, "walls.moment", "wall", e, R::finite(moment_unit));
            in.check_components(wall.displacement, "walls.displacement", "wall", e, R::Range{-2 * kMaxMagnitude, 2 * kMaxMagnitude, "m"});
            in.check(wall.work, "walls.work", "wall", e, R::finite(D == 2 ? "J/m" : "J"));
        }
        const std::uint64_t prims = in.count("primitives", 8);
        if (prims != w.primitives.size())
            in.fail(fmt::format("it holds {} wall primitives where the scenario has {}", prims, w.primitives.size()));
        for (std::size_t k = 0; k < w.primitives.size(); ++k) {
            auto& pr = w.primitives[k];
            const long e = long(k);
            const auto kind = in.value<std::uint8_t>();
            const Index wall = pr.wall;
            const auto neighbour = pr.neighbour;
            in.value(pr.vertex), in.value(pr.normal), in.value(pr.wall), in.value(pr.neighbour);
            if (kind != std::uint8_t(pr.kind) || pr.wall != wall || pr.neighbour != neighbour)
                in.refuse("primitives", "wall primitive", e, "its kind, wall or neighbours differ from the scenario's");
            for (const auto& v : pr.vertex) in.check_components(v, "primitives.vertex", "wall primitive", e, R::magnitude("m"));
            in.check_components(pr.normal, "primitives.normal", "wall primitive", e, R::Range{-1 - 1e-6, 1 + 1e-6, ""});
            if (pr.kind == PrimitiveKind::Plane && !(std::abs(norm(pr.normal) - 1) <= 1e-6))
                in.refuse("primitives.normal", "wall primitive", e, fmt::format("the plane's normal has length {:.9g}, not 1 (within 1e-6)", norm(pr.normal)));
        }
        w.wall_contacts = read_list<D>(in, "wall contacts", w, scenario.wall_contacts, Index(w.primitives.size()), false,
                                       [&](Index j) { return w.walls[std::size_t(w.primitives[std::size_t(j)].wall)].material; });
        const std::uint64_t breaks = in.count("broken bonds", 8);
        w.broken_bonds.clear();
        for (std::uint64_t k = 0; k < breaks; ++k) {
            const long e = long(k);
            BondBreak<D> b;
            in.value(b.time);
            b.step = long(in.value<std::int64_t>());
            in.value(b.i), in.value(b.j), in.value(b.point);
            const auto mode = in.value<std::uint8_t>();
            in.value(b.normal_force), in.value(b.shear_force);
            in.check(b.time, "broken_bonds.time", "break", e, R::Range{0, w.time_, "s (the time)"});
            if (b.step < 0 || b.step > w.step_)
                in.refuse("broken_bonds.step", "break", e, fmt::format("{} is outside [0, {}] (the step)", b.step, w.step_));
            if (b.i < 0 || b.j < 0 || b.i >= n || b.j >= n || b.i == b.j)
                in.refuse("broken_bonds.i", "break", e, fmt::format("the pair ({}, {}) is not two particles of [0, {}]", b.i, b.j, n - 1));
            if (mode < 1 || mode > 3) in.refuse("broken_bonds.mode", "break", e, fmt::format("{} is outside [1, 3]", int(mode)));
            in.check_components(b.point, "broken_bonds.point", "break", e, R::magnitude("m"));
            in.check(b.normal_force, "broken_bonds.normal_force", "break", e, R::finite(force_unit));
            in.check(b.shear_force, "broken_bonds.shear_force", "break", e, R::finite(force_unit));
            b.mode = BreakMode(mode);
            w.broken_bonds.push_back(b);
        }
        const std::uint64_t notices = in.count("notices", 8);
        w.notices.clear();
        for (std::uint64_t k = 0; k < notices; ++k) w.notices.push_back(in.string());
        in.array(w.position_at_build_, "positions at the last rebuild", un);
        in.array(w.primitive_at_build_, "primitives at the last rebuild", w.primitives.size());
        in.array(w.clearance_, "clearances at the last rebuild", un);
        in.array(w.wall_clearance_, "wall clearances at the last rebuild", un);
        in.check_each(w.position_at_build_, "positions_at_rebuild", "particle", R::magnitude("m"));
        for (std::size_t k = 0; k < w.primitive_at_build_.size(); ++k)
            for (const auto& v : w.primitive_at_build_[k])
                in.check_components(v, "primitives_at_rebuild", "wall primitive", long(k), R::magnitude("m"));
        const R::Range clearance{w.skin_, std::numeric_limits<real>::max(), "m (the skin and up)"};
        in.check_each(w.clearance_, "clearances", "particle", clearance);
        in.check_each(w.wall_clearance_, "wall_clearances", "particle", clearance);
        in.array(w.kinetic_energy_h_, "kinetic energies", un);
        in.check_each(w.kinetic_energy_h_, "particles.kinetic_energy", "particle", R::finite(D == 2 ? "J/m" : "J"));
        if (w.settings.confining_pressure != 0) {  // the surface found at the last rebuild, held until the next
            w.surface_rebuild_ = long(in.value<std::int64_t>());
            if (w.surface_rebuild_ < -1 || w.surface_rebuild_ > w.rebuilds_)
                in.refuse("confining_pressure.rebuild", nullptr, -1,
                          fmt::format("{} is outside [-1, the rebuilds {}]", w.surface_rebuild_, w.rebuilds_));
            in.array(w.confining_force_, "confining pressure forces");
            if (!w.confining_force_.empty() && w.confining_force_.size() != un)
                in.refuse("confining_pressure.force", nullptr, -1,
                          fmt::format("{} forces for {} particles", w.confining_force_.size(), un));
            in.check_each(w.confining_force_, "confining_pressure.force", "particle", R::finite(force_unit));
        }

        // What follows from the state above: the per-particle adjacency of the contact lists and the
        // per-step scratch (all zero between steps).
        w.rebuild_adjacency();
        w.compute_inverse_masses();
        w.break_mode_.assign(w.contacts.size(), 0);
        w.break_normal_force_.assign(w.contacts.size(), 0);
        w.break_shear_force_.assign(w.contacts.size(), 0);
        w.breaks_this_step_ = 0;
        w.candidate_pairs_.clear();
        w.scratch_.clear();
        w.prepared_ = true;
    }
};

std::string CheckpointReader::Range::text() const {
    auto num = [](real v) {
        return v >= std::numeric_limits<real>::max() ? std::string("inf") : v <= -std::numeric_limits<real>::max() ? "-inf" : fmt::format("{:g}", v);
    };
    return fmt::format("{}{}, {}]{}{}", min_open ? "(" : "[", num(min), num(max), *unit ? " " : "", unit);
}

void CheckpointReader::refuse(const std::string& field, const char* entry, long k, const std::string& why) const {
    throw InputError(file_, field, (entry ? fmt::format("{} {}: ", entry, k) : std::string()) + why +
                                       " (a damaged checkpoint, or one of another set-up)");
}

void CheckpointReader::refuse_range(real v, const char* field, const char* entry, long k, const Range& range) const {
    refuse(field, entry, k, fmt::format("{:g} is {}", v, std::isfinite(v) ? "outside " + range.text() : "not a finite number in " + range.text()));
}

std::uint64_t CheckpointSetup::fingerprint() const {
    Fnv f;
    f.string(experiment_type);
    f.value<std::uint64_t>(parts.size());
    for (const auto& [name, value] : parts) f.string(name), f.string(value);
    return f.h;
}

template <int D>
CheckpointSetup checkpoint_setup(const World<D>& w, const std::string& experiment_type, const nlohmann::json& inputs) {
    CheckpointSetup setup;
    setup.experiment_type = experiment_type;
    auto hash_text = [](const Fnv& f) { return fmt::format("#{:016x}", f.h); };
    // The inputs, each key with its value (long values, such as arrays, by their fingerprint).
    for (const auto& [key, value] : inputs.items()) {
        if (std::find(kAppliedOnRestart.begin(), kAppliedOnRestart.end(), key) != kAppliedOnRestart.end()) continue;
        std::string text = value.dump();
        if (text.size() > 80) {
            Fnv f;
            f.string(text);
            text = hash_text(f);
        }
        setup.parts.emplace_back(key, std::move(text));
    }
    // What the world was built with, by part.
    auto part = [&](const char* name, auto&& hash) {
        Fnv f;
        f.value(std::int32_t(D));
        hash(f);
        setup.parts.emplace_back(name, hash_text(f));
    };
    part("simulation settings (the world's)", [&](Fnv& f) {
        const auto& s = w.settings;
        f.value(s.thickness), f.value(s.gravity), f.value(std::uint8_t(s.auto_time_step)), f.value(s.time_step);
        f.value(s.time_step_safety), f.value(std::uint8_t(s.allow_unstable_time_step)), f.value(std::uint8_t(s.damping_form));
        f.value(s.neighbour_skin), f.value<std::int64_t>(s.renumber_interval), f.value(w.time_step());
    });
    part("materials (the world's: names, densities, damping)", [&](Fnv& f) {
        f.value<std::uint64_t>(w.materials.size());
        for (const auto& m : w.materials) {
            f.string(m.name);
            f.value(m.density), f.value(m.translational_damping), f.value(m.rotational_damping);
        }
    });
    part("interactions (the world's, with the tool's and the platens')", [&](Fnv& f) {
        for (int a = 0; a < w.interactions.material_count(); ++a)
            for (int b = 0; b < w.interactions.material_count(); ++b) {
                const ContactParams& c = w.interactions.get(a, b);
                f.value(std::uint8_t(c.defined));
                if (!c.defined) continue;
                f.value(c.normal_stiffness), f.value(c.shear_stiffness), f.value(c.friction_coefficient);
                f.value(c.bond_tensile_strength), f.value(c.bond_shear_strength);
                if (c.model == model_number<Brittle>()) continue;  // (the paper's law: the fingerprint of before)
                with_contact_model(c.model, [&](auto model) {
                    using M = decltype(model);
                    f.string(M::name);
                    const auto& mp = w.interactions.template parameters<M>(w.interactions.pair_index(a, b));
                    for (const auto& q : M::parameters) f.value(mp.*q.member);
                });
            }
    });
    const auto& p = w.particles;
    const std::vector<Index> by_id = w.index_of_id();  // by input number: the same for any numbering
    part("particles (initial positions, radii, masses, materials, constraints, rotation locks)", [&](Fnv& f) {
        f.value<std::int64_t>(p.size());
        for (Index k : by_id) {
            f.value(p.initial_position[k]), f.value(p.radius[k]), f.value(p.mass[k]), f.value(p.inertia[k]);
            f.value(p.material[k]), f.value(p.constraint[k]), f.value(p.rotation_locked[k]);
        }
    });
    part("particles' initial and prescribed velocities", [&](Fnv& f) {
        for (Index k : by_id) f.value(p.velocity[k]), f.value(p.angular_velocity[k]), f.value(p.prescribed_velocity[k]);
    });
    part("bonds (pairs, lengths, strength factors)", [&](Fnv& f) {
        const auto& c = w.contacts;
        for (std::size_t k = 0; k < c.size(); ++k)
            if (c.bonded(k)) f.value(p.id[c.i[k]]), f.value(p.id[c.j[k]]), f.value(c.bond_length[k]), f.value(c.bond_strength_factor[k]);
    });
    part("walls and tool (names, materials, geometry, motion)", [&](Fnv& f) {
        f.value<std::uint64_t>(w.walls.size());
        for (const auto& wall : w.walls) {
            f.string(wall.name);
            f.value(wall.material), f.value(wall.velocity), f.value(wall.angular_velocity), f.value(wall.centre);
            f.value(wall.first_primitive), f.value(wall.primitive_count);
        }
        for (const auto& pr : w.primitives)
            f.value(std::uint8_t(pr.kind)), f.value(pr.vertex), f.value(pr.normal), f.value(pr.wall), f.value(pr.neighbour);
    });
    return setup;
}

namespace {

void write_setup(CheckpointWriter& o, const CheckpointSetup& setup) {
    o.tag("SETU");
    o.value<std::uint64_t>(setup.parts.size());
    for (const auto& [name, value] : setup.parts) o.string(name), o.string(value);
}

/// The set-up record of a checkpoint against the scenario's: refuses with the parts that differ.
void check_setup(CheckpointReader& r, std::uint64_t fingerprint, const CheckpointSetup& mine) {
    r.tag("SETU");
    const std::uint64_t n = r.count("set-up record", 16);
    CheckpointSetup theirs;
    theirs.experiment_type = mine.experiment_type;
    for (std::uint64_t k = 0; k < n; ++k) {
        std::string name = r.string();
        theirs.parts.emplace_back(std::move(name), r.string());
    }
    if (theirs.fingerprint() != fingerprint) r.fail("the set-up record does not match the header's fingerprint");
    if (fingerprint == mine.fingerprint()) return;
    std::vector<std::string> differ;
    auto value_in = [](const CheckpointSetup& s, const std::string& name) -> const std::string* {
        for (const auto& [key, value] : s.parts)
            if (key == name) return &value;
        return nullptr;
    };
    for (const auto& [name, value] : theirs.parts) {
        const std::string* other = value_in(mine, name);
        if (other && *other == value) continue;
        if (value[0] == '#' && other && (*other)[0] == '#')
            differ.push_back(name);
        else
            differ.push_back(fmt::format("{} ({} in the checkpoint, {} in the scenario)", name, value, other ? *other : "none"));
    }
    for (const auto& [name, value] : mine.parts)
        if (!value_in(theirs, name)) differ.push_back(fmt::format("{} (none in the checkpoint, {} in the scenario)", name, value));
    std::string list;
    for (std::size_t k = 0; k < differ.size() && k < 12; ++k) list += (k ? "; " : "") + differ[k];
    if (differ.size() > 12) list += fmt::format("; and {} more", differ.size() - 12);
    throw InputError(r.file(), "", "the checkpoint belongs to another scenario: the set-up differs in " + list +
                                       ". Only the run control may change on restart (simulation.steps, duration, "
                                       "output_interval, checkpoint_interval, threads, domain_limit and [output]; "
                                       "docs/scenario_format.md)");
}

/// The run loop's state, checked.
RunLoopState read_loop(CheckpointReader& r, std::size_t walls) {
    using R = CheckpointReader;
    RunLoopState loop;
    r.tag("LOOP");
    loop.steps_done = long(r.value<std::int64_t>());
    r.array(loop.peak_force, "peak wall forces", walls);
    r.value(loop.initial_energy), r.value(loop.kinetic_early_max), r.value(loop.kinematic_work);
    r.check_each(loop.peak_force, "run.peak_force", "wall", R::non_negative("N (2D: N/m)"));
    r.check(loop.initial_energy, "run.initial_energy", nullptr, -1, R::finite("J (2D: J/m)"));
    r.check(loop.kinetic_early_max, "run.kinetic_early_max", nullptr, -1, R::non_negative("J (2D: J/m)"));
    r.check(loop.kinematic_work, "run.kinematic_work", nullptr, -1, R::finite("J (2D: J/m)"));
    return loop;
}

}  // namespace

template <int D>
void write_checkpoint(const std::string& path, const World<D>& world, const CheckpointedState<D>* experiment,
                      const CheckpointSetup& setup, const RunLoopState& loop) {
    CheckpointWriter o;
    o.tag("MATL");
    o.value<std::uint64_t>(world.materials.size());
    for (const auto& m : world.materials) o.string(m.name);
    o.string(setup.experiment_type);
    write_setup(o, setup);
    o.tag("LOOP");
    o.value<std::int64_t>(loop.steps_done);
    o.array(loop.peak_force);
    o.value(loop.initial_energy), o.value(loop.kinetic_early_max), o.value(loop.kinematic_work);
    CheckpointAccess<D>::save(o, world);
    o.tag("EXPT");
    if (experiment) experiment->save(o);
    o.tag("END.");
    const std::vector<char>& payload = o.bytes();

    Fnv checksum;
    checksum.bytes(payload.data(), payload.size());
    CheckpointWriter h;
    for (char c : kCheckpointMagic) h.value(c);
    h.value(kCheckpointVersion), h.value(kEndianMarker), h.value(std::int32_t(D));
    h.value<std::int64_t>(world.particles.size());
    h.value(setup.fingerprint());
    h.value<std::uint64_t>(payload.size());
    h.value(checksum.h);

    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw RunError("cannot write the checkpoint " + tmp);
        out.write(h.bytes().data(), std::streamsize(h.bytes().size()));
        out.write(payload.data(), std::streamsize(payload.size()));
        out.flush();
        if (!out) throw RunError("cannot write the checkpoint " + tmp + " (disk full?)");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw RunError("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

template <int D>
RunLoopState read_checkpoint(const std::string& path, World<D>& world, CheckpointedState<D>* experiment,
                             const CheckpointSetup& setup) {
    const std::string& experiment_type = setup.experiment_type;
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", "is a folder, not a checkpoint file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "", "cannot open the checkpoint file");
    std::vector<char> data;
    {
        char buffer[1 << 16];
        while (in.read(buffer, sizeof buffer) || in.gcount() > 0) data.insert(data.end(), buffer, buffer + in.gcount());
    }
    auto refuse = [&](const std::string& why) { throw InputError(path, "", why); };
    if (data.size() < kHeaderBytes || std::memcmp(data.data(), kCheckpointMagic, sizeof kCheckpointMagic) != 0)
        refuse(data.size() < kHeaderBytes && data.size() >= 11 && std::memcmp(data.data(), kCheckpointMagic, 11) == 0
                   ? "truncated checkpoint (the header is incomplete)"
                   : "not a rockdem checkpoint (no ROCKDEMCKPT header)");
    CheckpointReader h(data.data() + sizeof kCheckpointMagic, kHeaderBytes - sizeof kCheckpointMagic, path);
    const auto version = h.value<std::uint32_t>();
    if (version != kCheckpointVersion)
        refuse(fmt::format("checkpoint format version {}; this rockdem reads version {}{}", version, kCheckpointVersion,
                           version == 8 ? " (version 9 names each contact field by its contact model; a run of version 8 "
                                          "must be restarted from its beginning)"
                                        : ""));
    if (h.value<std::uint32_t>() != kEndianMarker) refuse("the checkpoint was written on a machine of another byte order");
    const auto dimension = h.value<std::int32_t>();
    const auto particles = h.value<std::int64_t>();
    const auto fingerprint = h.value<std::uint64_t>();
    const auto payload_size = h.value<std::uint64_t>();
    const auto payload_checksum = h.value<std::uint64_t>();
    if (dimension != D)
        refuse(fmt::format("the checkpoint belongs to another scenario: it is {}D, the scenario {}D", dimension, D));
    if (payload_size != data.size() - kHeaderBytes)
        refuse(fmt::format("truncated or damaged checkpoint: {} bytes of state where the header announces {}",
                           data.size() - kHeaderBytes, payload_size));
    Fnv checksum;
    checksum.bytes(data.data() + kHeaderBytes, data.size() - kHeaderBytes);
    if (checksum.h != payload_checksum) refuse("corrupt checkpoint: the checksum of its contents does not match");
    if (particles != world.particles.size())
        refuse(fmt::format("the checkpoint belongs to another scenario: it holds {} particles, the scenario has {}",
                           particles, world.particles.size()));

    CheckpointReader r(data.data() + kHeaderBytes, data.size() - kHeaderBytes, path);
    r.tag("MATL");
    const std::uint64_t materials = r.count("materials", 8);
    std::vector<std::string> names;
    for (std::uint64_t k = 0; k < materials; ++k) names.push_back(r.string());
    std::vector<std::string> mine;
    for (const auto& m : world.materials) mine.push_back(m.name);
    if (names != mine) {
        auto list = [](const std::vector<std::string>& v) {
            std::string s;
            for (const auto& x : v) s += (s.empty() ? "'" : ", '") + x + "'";
            return s;
        };
        refuse(fmt::format("the checkpoint belongs to another scenario: its materials are {}, the scenario's {}", list(names),
                           list(mine)));
    }
    const std::string type = r.string();
    if (type != experiment_type)
        refuse(fmt::format("the checkpoint belongs to another scenario: a '{}' run, the scenario is '{}'", type, experiment_type));
    check_setup(r, fingerprint, setup);

    RunLoopState loop = read_loop(r, world.walls.size());
    World<D> loaded = world;
    CheckpointAccess<D>::load(r, loaded, world);
    if (loop.steps_done < 0 || loop.steps_done != loaded.step_count())
        r.refuse("run.steps_done", nullptr, -1, fmt::format("{} where the world's step count is {}", loop.steps_done, loaded.step_count()));
    r.tag("EXPT");
    if (experiment) experiment->load(r, loaded);
    r.tag("END.");
    if (!r.at_end()) r.fail("unexpected data after the end");
    world = std::move(loaded);
    return loop;
}

template struct CheckpointAccess<2>;
template struct CheckpointAccess<3>;
template CheckpointSetup checkpoint_setup<2>(const World<2>&, const std::string&, const nlohmann::json&);
template CheckpointSetup checkpoint_setup<3>(const World<3>&, const std::string&, const nlohmann::json&);
template void write_checkpoint<2>(const std::string&, const World<2>&, const CheckpointedState<2>*, const CheckpointSetup&, const RunLoopState&);
template void write_checkpoint<3>(const std::string&, const World<3>&, const CheckpointedState<3>*, const CheckpointSetup&, const RunLoopState&);
template RunLoopState read_checkpoint<2>(const std::string&, World<2>&, CheckpointedState<2>*, const CheckpointSetup&);
template RunLoopState read_checkpoint<3>(const std::string&, World<3>&, CheckpointedState<3>*, const CheckpointSetup&);

}  // namespace rockdem
