// Checkpoint and restart: the full state of a run in one binary file, so that a run continued from it
// (`rockdem run SCENARIO --restart FILE`) gives the same bits as one that was never interrupted.
//
// The scenario defines the set-up; the checkpoint replaces its state: every particle array, both contact
// lists with their history, the walls and primitives with their motion and recorded force and work, the
// crack log, the notices, time, step, dt and the world's neighbour-list bookkeeping (positions at the last
// rebuild, rebuild count), the state of what drives the world (CheckpointedState::save / load: the
// experiment's, scenario/experiment.hpp) and the run loop's (steps done, peak wall forces, the stability
// monitor).
//
// File layout (native byte order, checked by an endianness marker; docs/scenario_format.md):
//   header:  "ROCKDEMCKPT\0" (12 bytes), u32 format version, u32 0x01020304, i32 dimension,
//            i64 particle count, u64 set-up fingerprint, u64 payload size, u64 payload checksum (FNV-1a)
//   payload: tagged sections "MATL" (material names, experiment type), "SETU" (the set-up record), "LOOP",
//            "WRLD", "EXPT", "END."
// A file that is truncated, corrupt, of another version or dimension, or written for another set-up, or that
// holds a value out of range, is refused with an InputError naming the file and the reason, never a crash.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/limits.hpp"
#include "core/vec.hpp"

namespace rockdem {

template <int D>
class World;

inline constexpr char kCheckpointMagic[12] = {'R', 'O', 'C', 'K', 'D', 'E', 'M', 'C', 'K', 'P', 'T', '\0'};
inline constexpr std::uint32_t kCheckpointVersion = 9;  // 2: per-bond strength factors; 3: clearances of the contact list, no stored energy; 4: particle numbers and renumbering state; 5: the 3D load record holds n x F and the two arm lengths; 6: a 2D tangential spring is one number, its length along t; 7: the set-up record (section SETU); 8: the cutting tool's wear (section WEAR of the cutting test); 9: the contact lists field by field, each by its declared name (contact models, model/contact_list.hpp)

/// Appends plain values and arrays to a byte buffer.
class CheckpointWriter {
public:
    template <typename T>
    void value(const T& v) {
        static_assert(std::is_trivially_copyable_v<T> && !std::is_same_v<T, bool>, "plain values only (write bools as u8)");
        append(&v, sizeof(T));
    }
    void flag(bool b) { value<std::uint8_t>(b ? 1 : 0); }
    template <typename T>
    void array(const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T> && !std::is_same_v<T, bool>);
        value<std::uint64_t>(v.size());
        if (!v.empty()) append(v.data(), v.size() * sizeof(T));
    }
    void string(const std::string& s) {
        value<std::uint64_t>(s.size());
        append(s.data(), s.size());
    }
    /// A 4-character section marker, checked on reading.
    void tag(const char (&t)[5]) { append(t, 4); }
    const std::vector<char>& bytes() const { return buf_; }

private:
    void append(const void* p, std::size_t n) {
        const char* c = static_cast<const char*>(p);
        buf_.insert(buf_.end(), c, c + n);
    }
    std::vector<char> buf_;
};

/// Reads back what a CheckpointWriter wrote; every read is bounds-checked and a short or inconsistent
/// payload throws InputError ("corrupt checkpoint").
class CheckpointReader {
public:
    static constexpr std::uint64_t kAnyLength = std::numeric_limits<std::uint64_t>::max();

    CheckpointReader(const char* data, std::size_t size, std::string file) : data_(data), size_(size), file_(std::move(file)) {}

    template <typename T>
    T value() {
        static_assert(std::is_trivially_copyable_v<T> && !std::is_same_v<T, bool>);
        need(sizeof(T), "a value");
        T v;
        std::memcpy(&v, data_ + pos_, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    template <typename T>
    void value(T& v) {
        v = value<T>();
    }
    bool flag() {
        const std::uint8_t b = value<std::uint8_t>();
        if (b > 1) fail("a flag is neither 0 nor 1");
        return b == 1;
    }
    /// An array; `expected` (unless kAnyLength) is the length it must have.
    template <typename T>
    std::vector<T> array(const char* what, std::uint64_t expected = kAnyLength) {
        static_assert(std::is_trivially_copyable_v<T> && !std::is_same_v<T, bool>);
        const std::uint64_t n = value<std::uint64_t>();
        if (expected != kAnyLength && n != expected)
            fail(std::string(what) + ": " + std::to_string(n) + " entries where " + std::to_string(expected) + " are expected");
        if (n > (size_ - pos_) / sizeof(T)) fail(std::string(what) + ": the array runs past the end of the file");
        std::vector<T> v(static_cast<std::size_t>(n));
        if (n) std::memcpy(v.data(), data_ + pos_, std::size_t(n) * sizeof(T));
        pos_ += std::size_t(n) * sizeof(T);
        return v;
    }
    template <typename T>
    void array(std::vector<T>& v, const char* what, std::uint64_t expected = kAnyLength) {
        v = array<T>(what, expected);
    }
    std::string string() {
        const std::uint64_t n = value<std::uint64_t>();
        if (n > size_ - pos_) fail("a string runs past the end of the file");
        std::string s(data_ + pos_, std::size_t(n));
        pos_ += std::size_t(n);
        return s;
    }
    /// A length (count of items that follow, each of at least `min_item_bytes`), checked against the file size.
    std::uint64_t count(const char* what, std::uint64_t min_item_bytes = 1) {
        const std::uint64_t n = value<std::uint64_t>();
        if (min_item_bytes > 0 && n > (size_ - pos_) / min_item_bytes) fail(std::string(what) + ": count runs past the end of the file");
        return n;
    }
    void tag(const char (&t)[5]) {
        need(4, std::string("section ") + t);
        if (std::memcmp(data_ + pos_, t, 4) != 0) fail(std::string("section '") + t + "' not found where expected");
        pos_ += 4;
    }
    bool at_end() const { return pos_ == size_; }
    [[noreturn]] void fail(const std::string& why) const {
        throw InputError(file_, "", "corrupt or unreadable checkpoint: " + why);
    }

    // ---- the values read, checked as the scenario reader checks its own --------------------------------
    /// What a number read may be (coordinates, lengths and velocities within kMaxMagnitude, core/limits.hpp,
    /// the scenario reader's limit): finite, in [min, max] (or (min, max] when min_open), with its unit.
    struct Range {
        real min = -std::numeric_limits<real>::max(), max = std::numeric_limits<real>::max();
        const char* unit = "";
        bool min_open = false;
        bool contains(real v) const { return (min_open ? v > min : v >= min) && v <= max; }  // false for NaN; inf > max
        std::string text() const;
    };
    static constexpr Range finite(const char* unit) { return {-std::numeric_limits<real>::max(), std::numeric_limits<real>::max(), unit}; }
    static constexpr Range non_negative(const char* unit) { return {0, std::numeric_limits<real>::max(), unit}; }
    static constexpr Range positive(const char* unit) { return {0, std::numeric_limits<real>::max(), unit, true}; }
    static constexpr Range magnitude(const char* unit) { return {-kMaxMagnitude, kMaxMagnitude, unit}; }

    /// Refuse a value of the checkpoint: InputError naming the file, the field (e.g. "particles.radius"), the
    /// entry (`entry` `k`, e.g. "particle 12"; k < 0: none) and why (e.g. the allowed range).
    [[noreturn]] void refuse(const std::string& field, const char* entry, long k, const std::string& why) const;
    /// Refuse `v` unless `range` contains it.
    void check(real v, const char* field, const char* entry, long k, const Range& range) const {
        if (!range.contains(v)) refuse_range(v, field, entry, k, range);
    }
    /// Every component of every entry of `values` (numbers, vectors, quaternions) in `range`.
    template <typename T>
    void check_each(const std::vector<T>& values, const char* field, const char* entry, const Range& range) const {
        for (std::size_t k = 0; k < values.size(); ++k) check_components(values[k], field, entry, long(k), range);
    }
    template <typename T>
    void check_components(const T& v, const char* field, const char* entry, long k, const Range& range) const {
        if constexpr (std::is_arithmetic_v<T>) {
            check(real(v), field, entry, k, range);
        } else {
            for (real c : components(v)) check(c, field, entry, k, range);
        }
    }
    const std::string& file() const { return file_; }

private:
    template <int D>
    static const std::array<real, D>& components(const Vec<D>& v) { return v.c; }
    template <std::size_t N>
    static const std::array<real, N>& components(const std::array<real, N>& v) { return v; }
    [[noreturn]] void refuse_range(real v, const char* field, const char* entry, long k, const Range& range) const;
    void need(std::size_t n, const std::string& what) const {
        if (n > size_ - pos_) fail(what + " runs past the end of the file (truncated?)");
    }
    const char* data_;
    std::size_t size_;
    std::size_t pos_ = 0;
    std::string file_;
};

/// The state that drives a world besides the world's own, saved in the checkpoint's section "EXPT": an
/// experiment's curves, histories and flags (scenario/experiment.hpp implements it). load() reads it back into
/// an object that has been prepared from the same scenario; `world` is the restored world, to check indices
/// against. load() throws InputError on inconsistent data and changes nothing then.
template <int D>
class CheckpointedState {
public:
    virtual ~CheckpointedState() = default;
    virtual void save(CheckpointWriter& out) const { (void)out; }
    virtual void load(CheckpointReader& in, const World<D>& world) {
        (void)in;
        (void)world;
    }
};

/// The run loop's own state (scenario/simulation.cpp), saved beside the world's and the experiment's.
struct RunLoopState {
    long steps_done = 0;                 ///< steps of the loop so far (== world step count)
    std::vector<real> peak_force;        ///< per wall: the largest |force| so far
    // The stability monitor (energy blow-up check).
    real initial_energy = 0;             ///< elastic + kinetic energy of the free particles at the start
    real kinetic_early_max = 0;          ///< the largest free-particle kinetic energy of the first 1000 steps
    real kinematic_work = 0;             ///< work done by particles moving at a prescribed velocity
};

/// The scenario keys that are not part of the set-up: the run control, applied on restart (a restart may run
/// longer, record at another interval, use other threads). The file names `specimen.file` and
/// `scenario.tool_file` are left out too: what the files hold is part of the set-up, through the particles
/// and the walls. docs/scenario_format.md, "Checkpoint and restart", has the table.
inline const std::vector<std::string> kAppliedOnRestart = {
    "simulation.steps",      "simulation.duration",   "simulation.max_steps", "simulation.output_interval", "simulation.threads",
    "simulation.checkpoint_interval", "simulation.domain_limit", "output.vtk_interval", "output.snapshot_times",
    "output.snapshot_colouring", "specimen.file", "scenario.tool_file"};

/// The set-up a checkpoint belongs to, in named parts, so that a refusal can say which part differs: every
/// input value of the scenario (Scenario::inputs, with the defaults filled in) except kAppliedOnRestart, each
/// as its key and its value's text, and fingerprints of what the inputs do not list, taken from the world as
/// the scenario built it (step 0): the simulation settings, the materials, the interactions, the particles
/// (initial position, radius, mass, inertia, material, constraint, rotation lock), the particles' initial and
/// prescribed velocities, the bonds, and the walls and tool (geometry, materials, motion).
struct CheckpointSetup {
    std::string experiment_type;
    std::vector<std::pair<std::string, std::string>> parts;  ///< (name, value text or "#" + 16 hex digits of a fingerprint)
    std::uint64_t fingerprint() const;  ///< FNV-1a of the type and the parts
};

/// The set-up of `world`, which must be as the scenario built it (before its first step).
template <int D>
CheckpointSetup checkpoint_setup(const World<D>& world, const std::string& experiment_type, const nlohmann::json& inputs);

/// Write the checkpoint atomically: into `path`.tmp, then renamed over `path`. Throws RunError when the
/// file cannot be written.
template <int D>
void write_checkpoint(const std::string& path, const World<D>& world, const CheckpointedState<D>* experiment,
                      const CheckpointSetup& setup, const RunLoopState& loop);

/// Read a checkpoint into `world` and `experiment`, which must have been built (and prepared) from the same
/// scenario, whose set-up is `setup`; returns the run loop's state. Throws InputError (file unreadable,
/// truncated or corrupt, another format version, dimension, particle count, material list or set-up: naming
/// the parts that differ; a value out of range: naming the field, the entry and the range) before changing
/// anything.
template <int D>
RunLoopState read_checkpoint(const std::string& path, World<D>& world, CheckpointedState<D>* experiment,
                             const CheckpointSetup& setup);

}  // namespace rockdem
