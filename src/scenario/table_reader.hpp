// Reading one table of a scenario file with every key checked: TableReader knows which keys it has been
// asked for, so that the rest are reported as unknown (with a "did you mean"), and it checks each value's type
// and range (Range) and echoes it into summary.json's inputs. Shared by the readers of the scenario's sections
// (scenario/scenario_sections.hpp); the keys are documented in docs/scenario_format.md.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "core/error.hpp"
#include "core/limits.hpp"
#include "core/vec.hpp"

namespace rockdem::scenario_reading {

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

/// Bounds of the particle, material and contact properties (docs/scenario_format.md, "Limits"): wide enough for
/// grains of a micrometre to blocks of metres, and for mass scaling; narrow enough that masses, moments of
/// inertia, critical time steps and contact forces stay finite and non-zero in double precision.
constexpr Range kRadius{1e-9, 1e3, false, false, "m"};
constexpr Range kDensity{1e-3, 1e9, false, false, "kg/m^3"};
constexpr Range kThickness{1e-9, kMaxMagnitude, false, false, "m"};
constexpr Range kFriction{0, 100, false, false, ""};
constexpr Range normal_stiffness(const char* unit) { return {1, 1e16, false, false, unit}; }
constexpr Range shear_stiffness(const char* unit) { return {0, 1e16, false, false, unit}; }
constexpr Range bond_strength(const char* unit) { return {0, 1e20, false, false, unit}; }
/// A bonding gap wider than the largest particle would bond particles that are not neighbours (and make the
/// neighbour search quadratic).
constexpr Range gap_tolerance(real largest_radius) { return {0, largest_radius, false, false, "m (at most the largest radius)"}; }
/// The relative interaction range gamma of the bonding, d <= gamma (r_i + r_j) (Scholtes & Donze 2013 use
/// 1.2-1.5): beyond 2 a bond would reach past the next particle to the one behind it.
constexpr Range kInteractionRange{1, 2, false, false, "(relative to r_i + r_j)"};

/// The Levenshtein distance between two names (for "did you mean").
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The name in `names` nearest to `key` if it is close enough to be a typo of it ('raduis', 'simulaton'), or "".
template <typename Names>
std::string nearest_name(const std::string& key, const Names& names) {
    std::string best;
    std::size_t best_d = 100;
    for (const std::string& c : names) {
        const std::size_t d = edit_distance(key, c);
        if (d < best_d) best_d = d, best = c;
    }
    return best_d <= std::max<std::size_t>(2, key.size() / 3) ? best : std::string();
}

inline int line_of(const toml::node& n) { return int(n.source().begin.line); }
/// "file:line" of a node (an included file's node names that file).
std::string where(const toml::node& n);

/// Where TableReader echoes the values it reads (set while read_scenario runs).
extern thread_local nlohmann::json* g_inputs;

/// Reads one TOML table, remembering which keys were used, so that the rest can be reported as unknown.
class TableReader {
public:
    TableReader(const toml::table& t, std::string path, const std::string& file) : t_(t), path_(std::move(path)), file_(file) {}

    std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
    [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
        const toml::node* n = t_.get(key);
        throw InputError(file_, key_path(key), reason, n ? line_of(*n) : line_of(t_));
    }
    /// A required key is missing. If the table holds a key not read so far that is close to it (a typo such as
    /// 'raduis'), say so: otherwise the typo would only be reported as this missing key.
    [[noreturn]] void fail_missing(const std::string& key, const std::string& reason) const {
        std::string hint;
        for (auto&& [k, v] : t_) {
            const std::string other(k.str());
            if (known_.count(other) || other == key) continue;
            if (edit_distance(other, key) <= std::max<std::size_t>(2, key.size() / 3)) {
                hint = "; found the unknown key '" + other + "': did you mean '" + key + "'?";
                break;
            }
        }
        fail(key, reason + hint);
    }
    bool has(const std::string& key) {
        known_.insert(key);
        return t_.contains(key);
    }
    const toml::node* node(const std::string& key) {
        known_.insert(key);
        return t_.get(key);
    }

    /// Every value read, with the defaults filled in, goes into the scenario's echo of its inputs (except the
    /// particles listed one by one, which particles.csv and specimen.csv hold).
    void echo_as(std::string path) { echo_path_ = std::move(path); }
    std::string echo_key(const std::string& key) const { return echo_path_.empty() ? key_path(key) : echo_path_ + "." + key; }
    template <typename T>
    T record(const std::string& key, T value) const {
        if (g_inputs && path_.rfind("particles[", 0) != 0) (*g_inputs)[echo_key(key)] = value;
        return value;
    }
    template <int D>
    Vec<D> record_vector(const std::string& key, const Vec<D>& v) const {
        if (g_inputs && path_.rfind("particles[", 0) != 0) {
            nlohmann::json a = nlohmann::json::array();
            for (int k = 0; k < D; ++k) a.push_back(v[k]);
            (*g_inputs)[echo_key(key)] = a;
        }
        return v;
    }
    real number(const std::string& key, Range range, std::optional<real> fallback = std::nullopt) {
        const toml::node* n = node(key);
        if (!n) {
            if (fallback) return record(key, *fallback);
            fail_missing(key, "missing (a number in " + range.text() + ")");
        }
        std::optional<double> v = n->value<double>();
        if (!v || n->is_boolean()) fail(key, fmt::format("must be a number in {}", range.text()));
        if (!range.contains(*v)) fail(key, fmt::format("{:g} is outside {}", *v, range.text()));
        return record(key, *v);
    }
    long integer(const std::string& key, long lo, long hi, std::optional<long> fallback = std::nullopt) {
        const toml::node* n = node(key);
        if (!n) {
            if (fallback) return record(key, *fallback);
            fail_missing(key, fmt::format("missing (an integer in [{}, {}])", lo, hi));
        }
        if (!n->is_integer()) fail(key, fmt::format("must be an integer in [{}, {}]", lo, hi));
        const long v = long(*n->value<int64_t>());
        if (v < lo || v > hi) fail(key, fmt::format("{} is outside [{}, {}]", v, lo, hi));
        return record(key, v);
    }
    bool boolean(const std::string& key, bool fallback) {
        const toml::node* n = node(key);
        if (!n) return record(key, fallback);
        if (!n->is_boolean()) fail(key, "must be true or false");
        return record(key, *n->value<bool>());
    }
    std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt) {
        const toml::node* n = node(key);
        if (!n) {
            if (fallback) return record(key, *fallback);
            fail_missing(key, "missing (a string)");
        }
        if (!n->is_string()) fail(key, "must be a string");
        return record(key, std::string(*n->value<std::string>()));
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
            if (fallback) return record_vector(key, *fallback);
            fail_missing(key, fmt::format("missing (an array of {} numbers in m or m/s)", D));
        }
        return record_vector(key, to_vector<D>(*n, key));
    }
    template <int D>
    Vec<D> to_vector(const toml::node& n, const std::string& key) const {
        const toml::array* a = n.as_array();
        if (!a || a->size() != std::size_t(D)) fail(key, fmt::format("must be an array of {} numbers ({}D)", D, D));
        Vec<D> v;
        for (int k = 0; k < D; ++k) {
            std::optional<double> x = (*a)[std::size_t(k)].value<double>();
            if (!x || (*a)[std::size_t(k)].is_boolean() || !std::isfinite(*x)) fail(key, "components must be finite numbers");
            if (std::abs(*x) > kMaxMagnitude)
                fail(key, fmt::format("component {:g} is beyond the sanity limit of {:g} (m or m/s)", *x, kMaxMagnitude));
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
            std::string reason = "unknown key";
            if (const std::string best = nearest_name(key, known_); !best.empty()) reason += "; did you mean '" + best + "'?";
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
    std::string echo_path_;
};

/// The array of tables `key` (e.g. [[particles]]), or empty.
std::vector<const toml::table*> tables(TableReader& r, const std::string& key, bool required);

/// A file a scenario names: a relative path is taken from the scenario file's folder.
std::string beside_scenario(const std::string& scenario_file, std::string path);

}  // namespace rockdem::scenario_reading
