#include "io/checkpoint.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "core/permutation.hpp"
#include "engine/world.hpp"
#include "scenario/experiment.hpp"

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

template <int D>
void write_list(CheckpointWriter& o, const ContactList<D>& c) {
    o.value<std::uint64_t>(c.size());
    o.array(c.i), o.array(c.j), o.array(c.pair), o.array(c.state), o.array(c.bond_length), o.array(c.bond_strength_factor);
    o.array(c.shear_displacement), o.array(c.normal_force), o.array(c.load);
}

/// A contact list; `j_limit`: the number of particles (particle pairs) or of primitives (wall pairs).
template <int D>
ContactList<D> read_list(CheckpointReader& in, const char* what, Index particles, Index j_limit, int pair_limit) {
    ContactList<D> c;
    const std::uint64_t n = in.count(what, 15);
    in.array(c.i, what, n), in.array(c.j, what, n), in.array(c.pair, what, n), in.array(c.state, what, n);
    in.array(c.bond_length, what, n), in.array(c.bond_strength_factor, what, n);
    in.array(c.shear_displacement, what, n), in.array(c.normal_force, what, n);
    in.array(c.load, what, n);
    for (std::size_t k = 0; k < c.size(); ++k)
        if (c.i[k] < 0 || c.i[k] >= particles || c.j[k] < 0 || c.j[k] >= j_limit || c.pair[k] < 0 || c.pair[k] >= pair_limit)
            in.fail(fmt::format("{}: entry {} refers to a particle, partner or material pair that does not exist", what, k));
    for (std::size_t k = 0; k < c.size(); ++k)
        if (!(c.bond_strength_factor[k] >= 0.0f) || !std::isfinite(c.bond_strength_factor[k]))
            in.fail(fmt::format("{}: entry {} has a bond strength factor {} (must be finite and >= 0)", what, k,
                                c.bond_strength_factor[k]));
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
    }

    /// Reads into `w` (a copy of the world built from the scenario; the caller swaps it in when all is read).
    static void load(CheckpointReader& in, World<D>& w) {
        in.tag("WRLD");
        const Index n = w.particles.size();
        const std::uint64_t un = std::uint64_t(n);
        const int pair_limit = w.interactions.material_count() * w.interactions.material_count();
        in.value(w.time_), in.value(w.step_), in.value(w.dt_), in.value(w.skin_);
        w.rebuilds_ = long(in.value<std::int64_t>());
        if (w.step_ < 0 || !(w.dt_ > 0) || !std::isfinite(w.time_) || !(w.skin_ >= 0))
            in.fail("the time, step, time step or skin is out of range");
        auto& p = w.particles;
        in.array(p.position, "positions", un), in.array(p.velocity, "velocities", un);
        in.array(p.angular_velocity, "angular velocities", un), in.array(p.orientation, "orientations", un);
        in.array(p.radius, "radii", un), in.array(p.mass, "masses", un), in.array(p.inertia, "inertias", un);
        in.array(p.material, "particle materials", un), in.array(p.constraint, "constraints", un);
        in.array(p.rotation_locked, "rotation locks", un), in.array(p.prescribed_velocity, "prescribed velocities", un);
        in.array(p.force, "forces", un), in.array(p.torque, "torques", un);
        in.array(p.initial_position, "initial positions", un), in.array(p.id, "particle numbers", un);
        if (!inverse_permutation(p.id)) in.fail("the particle numbers are not each of 0..n-1 once");
        w.renumber_count_ = long(in.value<std::int64_t>());
        w.last_renumber_step_ = long(in.value<std::int64_t>());
        if (w.renumber_count_ < 0 || w.last_renumber_step_ < 0 || w.last_renumber_step_ > w.step_)
            in.fail("the renumbering count or step is out of range");
        w.new_index_of_old_.clear();
        for (Index k = 0; k < n; ++k)
            if (p.material[k] < 0 || p.material[k] >= Index(w.materials.size()) || std::uint8_t(p.constraint[k]) > std::uint8_t(Constraint::Pinned) ||
                p.rotation_locked[k] > 1)
                in.fail(fmt::format("particle {} has an unknown material or constraint", k));
        w.contacts = read_list<D>(in, "particle contacts", n, n, pair_limit);
        for (std::size_t k = 0; k < w.contacts.size(); ++k)
            if (w.contacts.i[k] >= w.contacts.j[k]) in.fail("particle contacts: a pair is not ordered i < j");

        const std::uint64_t walls = in.count("walls", 8);
        if (walls != w.walls.size())
            in.fail(fmt::format("it holds {} walls where the scenario has {}", walls, w.walls.size()));
        for (auto& wall : w.walls) {
            const std::string name = in.string();
            if (name != wall.name) in.fail(fmt::format("wall '{}' where the scenario has '{}'", name, wall.name));
            const Index first = wall.first_primitive, count = wall.primitive_count;
            in.value(wall.material), in.value(wall.velocity), in.value(wall.angular_velocity), in.value(wall.centre);
            in.value(wall.first_primitive), in.value(wall.primitive_count), in.value(wall.force), in.value(wall.moment);
            in.value(wall.displacement), in.value(wall.work);
            if (wall.first_primitive != first || wall.primitive_count != count || wall.material < 0 ||
                wall.material >= Index(w.materials.size()))
                in.fail("wall '" + name + "' has other primitives or an unknown material");
        }
        const std::uint64_t prims = in.count("primitives", 8);
        if (prims != w.primitives.size())
            in.fail(fmt::format("it holds {} wall primitives where the scenario has {}", prims, w.primitives.size()));
        for (auto& pr : w.primitives) {
            const auto kind = in.value<std::uint8_t>();
            const Index wall = pr.wall;
            const auto neighbour = pr.neighbour;
            in.value(pr.vertex), in.value(pr.normal), in.value(pr.wall), in.value(pr.neighbour);
            if (kind != std::uint8_t(pr.kind) || pr.wall != wall || pr.neighbour != neighbour)
                in.fail("a wall primitive differs from the scenario's");
        }
        w.wall_contacts = read_list<D>(in, "wall contacts", n, Index(w.primitives.size()), pair_limit);
        const std::uint64_t breaks = in.count("broken bonds", 8);
        w.broken_bonds.clear();
        for (std::uint64_t k = 0; k < breaks; ++k) {
            BondBreak<D> e;
            in.value(e.time);
            e.step = long(in.value<std::int64_t>());
            in.value(e.i), in.value(e.j), in.value(e.point);
            const auto mode = in.value<std::uint8_t>();
            in.value(e.normal_force), in.value(e.shear_force);
            if (mode > 3 || e.i < 0 || e.j < 0 || e.i >= n || e.j >= n) in.fail("broken bonds: an entry is out of range");
            e.mode = BreakMode(mode);
            w.broken_bonds.push_back(e);
        }
        const std::uint64_t notices = in.count("notices", 8);
        w.notices.clear();
        for (std::uint64_t k = 0; k < notices; ++k) w.notices.push_back(in.string());
        in.array(w.position_at_build_, "positions at the last rebuild", un);
        in.array(w.primitive_at_build_, "primitives at the last rebuild", w.primitives.size());
        in.array(w.clearance_, "clearances at the last rebuild", un);
        in.array(w.wall_clearance_, "wall clearances at the last rebuild", un);
        for (Index k = 0; k < n; ++k)
            if (!(w.clearance_[k] >= w.skin_) || !(w.wall_clearance_[k] >= w.skin_))
                in.fail(fmt::format("particle {} has a clearance below the skin", k));
        in.array(w.kinetic_energy_h_, "kinetic energies", un);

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

template <int D>
std::uint64_t setup_fingerprint(const World<D>& w, const std::string& experiment_type) {
    Fnv f;
    f.value(std::int32_t(D));
    f.string(experiment_type);
    const auto& s = w.settings;
    f.value(s.thickness), f.value(s.gravity), f.value(std::uint8_t(s.auto_time_step)), f.value(s.time_step);
    f.value(s.time_step_safety), f.value(std::uint8_t(s.allow_unstable_time_step)), f.value(std::uint8_t(s.damping_form));
    f.value(s.neighbour_skin), f.value<std::int64_t>(s.renumber_interval);
    f.value<std::uint64_t>(w.materials.size());
    for (const auto& m : w.materials) {
        f.string(m.name);
        f.value(m.density), f.value(m.translational_damping), f.value(m.rotational_damping);
    }
    for (int a = 0; a < w.interactions.material_count(); ++a)
        for (int b = 0; b < w.interactions.material_count(); ++b) {
            const ContactParams& c = w.interactions.get(a, b);
            f.value(std::uint8_t(c.defined));
            if (!c.defined) continue;
            f.value(c.normal_stiffness), f.value(c.shear_stiffness), f.value(c.friction_coefficient);
            f.value(c.bond_tensile_strength), f.value(c.bond_shear_strength);
        }
    const auto& p = w.particles;
    f.value<std::int64_t>(p.size());
    for (Index k : w.index_of_id()) {  // by input number: the same for the scenario and a renumbered world
        f.value(p.initial_position[k]), f.value(p.radius[k]), f.value(p.mass[k]), f.value(p.material[k]);
        f.value(p.constraint[k]), f.value(p.rotation_locked[k]);
    }
    f.value<std::uint64_t>(w.walls.size());
    for (const auto& wall : w.walls) {
        f.string(wall.name);
        f.value(wall.material), f.value(wall.primitive_count);
    }
    for (const auto& pr : w.primitives) f.value(std::uint8_t(pr.kind));
    return f.h;
}

template <int D>
void write_checkpoint(const std::string& path, const World<D>& world, const Experiment<D>* experiment,
                      const std::string& experiment_type, const RunLoopState& loop) {
    CheckpointWriter o;
    o.tag("MATL");
    o.value<std::uint64_t>(world.materials.size());
    for (const auto& m : world.materials) o.string(m.name);
    o.string(experiment_type);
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
    h.value(setup_fingerprint(world, experiment_type));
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
RunLoopState read_checkpoint(const std::string& path, World<D>& world, Experiment<D>* experiment,
                             const std::string& experiment_type) {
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
        refuse(fmt::format("checkpoint format version {}; this rockdem reads version {}", version, kCheckpointVersion));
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
    if (fingerprint != setup_fingerprint(world, experiment_type))
        refuse("the checkpoint belongs to another scenario: the set-up differs (specimen, materials, interactions, walls "
               "or simulation settings other than duration, steps and output)");

    RunLoopState loop;
    r.tag("LOOP");
    loop.steps_done = long(r.value<std::int64_t>());
    r.array(loop.peak_force, "peak wall forces", world.walls.size());
    r.value(loop.initial_energy), r.value(loop.kinetic_early_max), r.value(loop.kinematic_work);
    World<D> loaded = world;
    CheckpointAccess<D>::load(r, loaded);
    if (loop.steps_done < 0 || loop.steps_done != loaded.step_count()) r.fail("the run loop's step count disagrees with the world's");
    r.tag("EXPT");
    if (experiment) experiment->load(r, loaded);
    r.tag("END.");
    if (!r.at_end()) r.fail("unexpected data after the end");
    world = std::move(loaded);
    return loop;
}

template struct CheckpointAccess<2>;
template struct CheckpointAccess<3>;
template std::uint64_t setup_fingerprint<2>(const World<2>&, const std::string&);
template std::uint64_t setup_fingerprint<3>(const World<3>&, const std::string&);
template void write_checkpoint<2>(const std::string&, const World<2>&, const Experiment<2>*, const std::string&, const RunLoopState&);
template void write_checkpoint<3>(const std::string&, const World<3>&, const Experiment<3>*, const std::string&, const RunLoopState&);
template RunLoopState read_checkpoint<2>(const std::string&, World<2>&, Experiment<2>*, const std::string&);
template RunLoopState read_checkpoint<3>(const std::string&, World<3>&, Experiment<3>*, const std::string&);

}  // namespace rockdem
