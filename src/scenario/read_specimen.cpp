// The specimen of a scenario file: [specimen], a dense random packing generated in a box, disc or cylinder or
// imported from a CSV file, bonded where particles touch; and [bonding], more bonds (by gap or listed pairs)
// and the spread of their strengths.
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <tuple>

#include "io/input_file.hpp"
#include "scenario/scenario_sections.hpp"
#include "specimen/bond_strength_spread.hpp"
#include "specimen/packing.hpp"

namespace rockdem::scenario_reading {

namespace {

/// A CSV cell without the spaces around it (and the '\r' of a Windows line end).
std::string trimmed(std::string c) {
    while (!c.empty() && (c.back() == '\r' || c.back() == ' ')) c.pop_back();
    while (!c.empty() && c.front() == ' ') c.erase(c.begin());
    return c;
}

/// A CSV header's column names, trimmed, each cut at its first space ("x [m]" -> "x").
std::vector<std::string> csv_columns(const std::string& line) {
    std::vector<std::string> columns;
    std::stringstream hs(line);
    std::string c;
    while (std::getline(hs, c, ',')) {
        c = trimmed(c);
        columns.push_back(c.substr(0, c.find(' ')));
    }
    return columns;
}

/// A CSV row's cells, trimmed.
std::vector<std::string> csv_cells(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(trimmed(c));
    return cells;
}

/// A CSV file opened for reading row by row, within the CSV limits (io/input_file.hpp), with its header row
/// read (less a UTF-8 byte-order mark); `fail` reports a file that cannot be read or has no header (`columns`:
/// what the header names, for the message).
std::optional<LineReader> open_csv(const std::string& path, const std::string& what, const std::string& columns,
                                   std::string& header, const std::function<void(const std::string&)>& fail) {
    std::optional<LineReader> csv;
    try {
        csv.emplace(path, what, kMaxCsvFileBytes, kMaxCsvRowBytes);
    } catch (const InputError& e) {
        fail("'" + path + "': " + e.reason());
    }
    if (!csv->next(header)) fail("'" + path + "' is empty: the first row must be a header such as " + columns);
    if (header.rfind("\xEF\xBB\xBF", 0) == 0) header.erase(0, 3);  // a UTF-8 byte-order mark
    return csv;
}

/// One bond of [bonding] pairs or pairs_file: its two particles' input numbers (i < j) and where it is listed
/// (the entry of the array, from 0, and its line in the scenario; or the row of the file, twice).
struct ListedBond {
    Index i, j;
    long where, line;
};

/// [bonding] pairs = [[i, j], ...] or pairs_file = "bonds.csv" (columns i,j): the bonds listed, each two
/// different particles of the n, none listed twice (either way round), sorted by (i, j) for World::bond_pairs.
std::vector<std::pair<Index, Index>> read_bond_list(TableReader& b, Index n) {
    std::vector<ListedBond> listed;
    std::string file = b.file(), key = b.key_path("pairs"), place = "entry";
    auto add = [&](long i, long j, long where, long line) {
        if (i < 0 || j < 0 || i >= n || j >= n || i == j)
            throw InputError(file, key, fmt::format("{} {}: [{}, {}]: indices must be distinct and in [0, {}]", place, where, i, j, n - 1), int(line));
        listed.push_back({Index(std::min(i, j)), Index(std::max(i, j)), where, line});
    };
    if (b.has("pairs") && b.has("pairs_file")) b.fail("pairs_file", "give only one of bonding.pairs and bonding.pairs_file");
    if (const toml::node* pn = b.node("pairs")) {
        const toml::array* a = pn->as_array();
        if (!a) b.fail("pairs", "must be an array of particle index pairs [[i, j], ...]");
        for (std::size_t k = 0; k < a->size(); ++k) {
            const toml::array* q = (*a)[k].as_array();
            if (!q || q->size() != 2 || !(*q)[0].is_integer() || !(*q)[1].is_integer())
                throw InputError(file, key, fmt::format("entry {}: each entry is a pair of particle indices [i, j]", k), line_of((*a)[k]));
            add(long(*(*q)[0].value<int64_t>()), long(*(*q)[1].value<int64_t>()), long(k), line_of((*a)[k]));
        }
    } else if (b.has("pairs_file")) {
        file = beside_scenario(b.file(), b.string("pairs_file"));
        key = b.key_path("pairs_file"), place = "row";
        std::string line;
        std::optional<LineReader> csv = open_csv(file, "bond file", "i,j", line, [&](const std::string& why) { b.fail("pairs_file", why); });
        const std::vector<std::string> columns = csv_columns(line);
        const auto ci = std::find(columns.begin(), columns.end(), "i"), cj = std::find(columns.begin(), columns.end(), "j");
        if (ci == columns.end() || cj == columns.end()) b.fail("pairs_file", "'" + file + "': the header needs columns i,j");
        while (csv->next(line)) {
            const long row = csv->line_number();
            if (line.empty()) continue;
            const std::vector<std::string> cells = csv_cells(line);
            if (cells.size() != columns.size())
                throw InputError(file, key, fmt::format("row {}: {} values, the header has {} columns", row, cells.size(), columns.size()), int(row));
            auto index = [&](auto column) {
                const std::string& c = cells[std::size_t(column - columns.begin())];
                long v = 0;
                const auto [end, err] = std::from_chars(c.data(), c.data() + c.size(), v);
                if (c.empty() || err != std::errc() || end != c.data() + c.size())
                    throw InputError(file, key, fmt::format("row {}: '{}' is not a particle number (an integer in [0, {}])", row, c, n - 1), int(row));
                return v;
            };
            add(index(ci), index(cj), row, row);
        }
        if (listed.empty()) b.fail("pairs_file", "'" + file + "' lists no pairs");
    }
    std::sort(listed.begin(), listed.end(), [](const ListedBond& x, const ListedBond& y) { return std::tie(x.i, x.j) < std::tie(y.i, y.j); });
    std::vector<std::pair<Index, Index>> pairs(listed.size());
    for (std::size_t k = 0; k < listed.size(); ++k) {
        if (k > 0 && listed[k].i == listed[k - 1].i && listed[k].j == listed[k - 1].j) {
            const ListedBond& second = listed[k].where > listed[k - 1].where ? listed[k] : listed[k - 1];
            throw InputError(file, key, fmt::format("{} {} and {} list the same pair [{}, {}] (a bond is listed once, in either order)",
                                                    place == "row" ? "rows" : "entries", std::min(listed[k].where, listed[k - 1].where), second.where, listed[k].i,
                                                    listed[k].j), int(second.line));
        }
        pairs[k] = {listed[k].i, listed[k].j};
    }
    return pairs;
}

}  // namespace

template <int D>
bool read_specimen(TableReader& root, World<D>& w, Scenario& sc, std::vector<long>& rows) {
    const toml::node* n = root.node("specimen");
    if (!n->is_table()) root.fail("specimen", "must be a table [specimen]");
    TableReader r(*n->as_table(), "specimen", root.file());
    const Index material = material_by_name(r, w, "material");
    std::vector<Vec<D>> positions;
    std::vector<real> radii;
    std::vector<Constraint> constraint_of;
    std::vector<Index> materials_of;
    real domain_volume = 0;  // the generated packing's domain (0: imported)
    const bool from_file = r.has("file");
    if (from_file) {
        const std::string path = beside_scenario(root.file(), r.string("file"));
        std::string line;
        std::optional<LineReader> csv = open_csv(path, "CSV file", D == 2 ? "x,y,radius" : "x,y,z,radius", line, [&](const std::string& why) { r.fail("file", why); });
        long row = 1;
        auto next_row = [&]() {
            const bool more = csv->next(line);
            row = csv->line_number();
            while (!line.empty() && line.back() == ' ') line.pop_back();
            return more;
        };
        const std::vector<std::string> columns = csv_columns(line);  // "x [m]" -> "x"
        auto column = [&](const std::string& name) {
            for (std::size_t k = 0; k < columns.size(); ++k)
                if (columns[k] == name) return int(k);
            return -1;
        };
        const char* names[3] = {"x", "y", "z"};
        int cx[3] = {-1, -1, -1};
        for (int k = 0; k < D; ++k) cx[k] = column(names[k]);
        const int cr = column("radius"), cf = column("fixed"), cm = column("material");
        for (int k = 0; k < D; ++k)
            if (cx[k] < 0) r.fail("file", fmt::format("{}: the header needs columns {} and radius", path, D == 2 ? "x,y" : "x,y,z"));
        if (cr < 0) r.fail("file", path + ": the header needs a radius column");
        if (D == 2 && column("z") >= 0)
            r.fail("file", fmt::format("{}: the header has a z column (column {}): a 3D specimen, but simulation.dimension = 2",
                                       path, column("z") + 1));
        const long max_rows = max_particles_in_memory(D);
        while (next_row()) {
            if (line.empty()) continue;
            const std::vector<std::string> cells = csv_cells(line);
            if (cells.size() > columns.size())
                throw InputError(path, "", fmt::format("row {} has {} columns, more than the {} of the header", row, cells.size(),
                                                       columns.size()), int(row));
            auto value = [&](int col) {
                if (col < 0 || col >= int(cells.size()))
                    throw InputError(path, "", fmt::format("row {}: missing column {} ({})", row, col + 1, col >= 0 ? columns[std::size_t(col)] : ""), int(row));
                const std::string& cell = cells[std::size_t(col)];
                std::size_t used = 0;
                real v = 0;
                try {
                    v = std::stod(cell, &used);
                } catch (const std::exception&) {
                    used = 0;
                }
                if (used == 0 || used != cell.size() || !std::isfinite(v) || std::abs(v) > kMaxMagnitude)
                    throw InputError(path, "", fmt::format("row {}, column {} ({}): '{}' is not a finite number of magnitude at most {:g}",
                                                           row, col + 1, columns[std::size_t(col)], cell, kMaxMagnitude), int(row));
                return v;
            };
            if (long(positions.size()) >= max_rows) check_run_memory(real(positions.size() + 1), D, path, "");
            Vec<D> x;
            for (int k = 0; k < D; ++k) x[k] = value(cx[k]);
            const real radius = value(cr);
            if (!kRadius.contains(radius))
                throw InputError(path, "radius", fmt::format("row {}, column {}: radius {:g} m is outside {}", row, cr + 1, radius, kRadius.text()), int(row));
            positions.push_back(x);
            radii.push_back(radius);
            rows.push_back(row);
            const real held = cf >= 0 ? value(cf) : 0.0;
            constraint_of.push_back(held == 2 ? Constraint::Pinned : held != 0 ? Constraint::Fixed : Constraint::Free);  // 2: pinned, other non-zero: fixed
            Index m = material;
            if (cm >= 0 && cm < int(cells.size())) {
                const std::string& name = cells[std::size_t(cm)];
                m = w.find_material(name);
                if (m < 0) throw InputError(path, "material", fmt::format("row {}: unknown material '{}'", row, name), int(row));
            }
            materials_of.push_back(m);
        }
        if (positions.empty()) r.fail("file", path + " lists no particles");
        if (const auto same = coincident_pair(positions))
            throw InputError(path, "", fmt::format("rows {} and {} place two particles at the same position ({}): "
                                                   "every particle needs a centre of its own",
                                                   rows[same->first], rows[same->second], position_text(positions[same->first])),
                             int(rows[same->second]));
        sc.specimen = {{"source", path}, {"count", positions.size()}};
    } else {
        PackingSpec<D> spec;
        const std::string shape = r.choice("shape", D == 2 ? std::vector<std::string>{"box", "circle"} : std::vector<std::string>{"box", "cylinder"}, "box");
        spec.shape = shape == "box" ? SpecimenShape::Box : SpecimenShape::Cylinder;
        const toml::node* sn = r.node("size");
        if (!sn || !sn->is_array()) r.fail("size", D == 2 ? "missing: [width, height] (box) or [diameter] (circle), in m" : "missing: [x, y, z] (box) or [diameter, height] (cylinder), in m");
        std::vector<real> size;
        for (auto& e : *sn->as_array()) {
            const std::optional<double> v = e.value<double>();
            if (!v || e.is_boolean() || !(*v > 0) || !(*v <= kMaxMagnitude))
                r.fail("size", fmt::format("entries must be numbers in (0, {:g}] (m)", kMaxMagnitude));
            size.push_back(*v);
        }
        const std::size_t wanted = spec.shape == SpecimenShape::Box ? std::size_t(D) : std::size_t(D - 1);
        if (size.size() != wanted) r.fail("size", fmt::format("needs {} numbers for a {} (m)", wanted, shape));
        if (spec.shape == SpecimenShape::Box) {
            for (int k = 0; k < D; ++k) spec.size[k] = size[std::size_t(k)];
        } else {
            spec.size[0] = spec.size[1] = size[0];
            if constexpr (D == 3) spec.size[2] = size[1];
        }
        spec.origin = r.vector<D>("origin", Vec<D>{});
        spec.radius_min = r.number("radius_min", kRadius);
        spec.radius_max = r.number("radius_max", kRadius);
        const bool by_count = r.has("count"), by_fraction = r.has("solid_fraction");
        if (by_count == by_fraction) r.fail("count", "give exactly one of specimen.count and specimen.solid_fraction");
        if (by_count) spec.count = r.integer("count", 1, kMaxSpecimenCount);
        if (by_fraction) spec.solid_fraction = r.number("solid_fraction", Range{0, D == 2 ? 0.95 : 0.75, true, false, ""});
        spec.seed = std::uint64_t(r.integer("seed", 0, std::numeric_limits<long>::max(), 1));
        spec.growth_sweeps = r.integer("growth_sweeps", 10, 10'000'000, spec.growth_sweeps);
        spec.relaxation_sweeps = r.integer("relaxation_sweeps", 0, 10'000'000, spec.relaxation_sweeps);
        Packing<D> pk;
        try {
            pk = generate_packing(spec);
        } catch (const InputError& e) {
            throw InputError(root.file(), e.key(), e.reason());
        }
        domain_volume = domain_measure(spec);
        positions = std::move(pk.position);
        radii = std::move(pk.radius);
        constraint_of.assign(radii.size(), Constraint::Free);
        materials_of.assign(radii.size(), material);
        sc.specimen = {{"source", "generated"},
                       {"method", "staged radius growth with FIRE overlap relaxation"},
                       {"count", pk.stats.count},
                       {"seed", spec.seed},
                       {"solid_fraction", pk.stats.solid_fraction},
                       {"mean_overlap_over_mean_radius", pk.stats.mean_overlap},
                       {"max_overlap_over_radius", pk.stats.max_overlap},
                       {"generation_seconds", pk.stats.seconds}};
        if (pk.stats.mean_overlap > 0.05)
            w.notices.push_back(fmt::format(
                "warning: specimen: {} particles at solid fraction {:.3f} overlap by {:.1f}% of the mean radius on average "
                "(far above random close packing); bonds are stress-free, but broken pairs will push apart hard",
                pk.stats.count, pk.stats.solid_fraction, 100 * pk.stats.mean_overlap));
    }
    for (std::size_t k = 0; k < positions.size(); ++k) {
        ParticleSpec<D> ps;
        ps.position = positions[k];
        ps.radius = radii[k];
        ps.material = materials_of[k];
        ps.constraint = constraint_of[k];
        w.add_particle(ps);
    }
    real r_min = radii[0], r_max = radii[0];
    for (real x : radii) r_min = std::min(r_min, x), r_max = std::max(r_max, x);
    const real tolerance = r.number("gap_tolerance", gap_tolerance(r_max), 0.01 * r_min);
    const bool ranged = r.has("interaction_range");  // absent: touching pairs only, as before (no echo either)
    const real range = ranged ? r.number("interaction_range", kInteractionRange) : 1.0;
    const long bonds = w.bond_touching_pairs(tolerance, range);
    sc.bonds_installed += bonds;
    sc.specimen["material"] = w.materials[material].name;
    sc.specimen["gap_tolerance"] = tolerance;
    if (ranged) sc.specimen["interaction_range"] = range;
    sc.specimen["bonds"] = bonds;
    sc.specimen["coordination_number"] = 2.0 * real(bonds) / real(positions.size());
    // The residual stress after bonding: bonds are stress-free, so only unbonded overlaps (none when the
    // gap tolerance bonds every overlapping pair) leave any. V: the generated domain, or the particles' box.
    real volume = domain_volume;
    if (!(volume > 0)) {
        const Bounds<D> box = particle_bounds(w.particles);
        volume = 1;
        for (int c = 0; c < D; ++c) volume *= box.hi[c] - box.lo[c];
    }
    sc.specimen["residual_mean_stress"] = w.pair_mean_stress(volume);
    r.finish();
    return from_file;
}

template <int D>
void read_bonding(TableReader& root, World<D>& w, Scenario& sc) {
    const std::string& file = root.file();
    const toml::node* bn = root.node("bonding");
    if (!bn) return;
    if (!bn->is_table()) root.fail("bonding", "must be a table [bonding]");
    TableReader b(*bn->as_table(), "bonding", file);
    if (b.has("gap_tolerance")) {
        const real r_max = *std::max_element(w.particles.radius.begin(), w.particles.radius.end());
        sc.bonds_installed += w.bond_touching_pairs(b.number("gap_tolerance", gap_tolerance(r_max)));
    }
    if (b.has("pairs") || b.has("pairs_file")) sc.bonds_installed += w.bond_pairs(read_bond_list(b, w.particles.size()));
    // Heterogeneous bond strengths (off by default): applied to every bond made so far.
    const std::string distribution = b.choice("strength_distribution", {"none", "weibull", "normal"}, "none");
    if (distribution != "none") {
        BondStrengthSpread spread;
        if (distribution == "weibull") {
            spread.kind = BondStrengthSpread::Kind::Weibull;
            spread.weibull_modulus = b.number("weibull_modulus", Range{1, 100, false, false, ""});
        } else {
            spread.kind = BondStrengthSpread::Kind::Normal;
            spread.coefficient_of_variation = b.number("strength_cv", Range{0, 1, true, false, ""});
        }
        const long default_seed = sc.specimen.is_object() ? sc.specimen.value("seed", 1L) : 1L;
        spread.seed = std::uint64_t(b.integer("strength_seed", 0, std::numeric_limits<long>::max(), default_seed));
        const BondStrengthStats st = apply_bond_strength_spread(w.contacts, spread);
        if (st.bonds == 0)
            w.notices.push_back(fmt::format("warning: {}: bonding.strength_distribution = \"{}\": there are no bonds "
                                            "to give strengths to", file, distribution));
        sc.bond_strengths = {{"distribution", distribution},
                             {"seed", spread.seed},
                             {"bonds", st.bonds},
                             {"factor_mean", st.mean},
                             {"factor_standard_deviation", st.standard_deviation},
                             {"factor_min", st.min},
                             {"factor_max", st.max}};
        if (spread.kind == BondStrengthSpread::Kind::Weibull) sc.bond_strengths["weibull_modulus"] = spread.weibull_modulus;
        else sc.bond_strengths["strength_cv"] = spread.coefficient_of_variation;
    } else {
        for (const char* key : {"weibull_modulus", "strength_cv", "strength_seed"})
            if (b.has(key))
                b.fail(key, "is only used with strength_distribution = \"weibull\" or \"normal\"");
    }
    b.finish();
}

template bool read_specimen<2>(TableReader&, World<2>&, Scenario&, std::vector<long>&);
template bool read_specimen<3>(TableReader&, World<3>&, Scenario&, std::vector<long>&);
template void read_bonding<2>(TableReader&, World<2>&, Scenario&);
template void read_bonding<3>(TableReader&, World<3>&, Scenario&);

}  // namespace rockdem::scenario_reading
