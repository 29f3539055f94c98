// rockdem_bench: the speed of World::step on bonded specimens under platen compression.
//
//   (a) a2d_2k   : 1,940 bonded discs in a 109 x 109 mm box (the size of the peers' A2k specimen)
//   (b) a2d_96k  : 94,943 bonded discs in a 763 x 763 mm box (the size of the peers' A96k specimen)
//   (c) b3d_50k  : 49,677 bonded spheres in a 90 x 90 x 90 mm box
//   a2d_2m       : (b)'s packing in a 3.5 x 3.5 m box, about 2 million discs (cost linear in N?)
//   a2d_96k_shuffled: (b) with the particles numbered in random order (the cost of no spatial ordering)
//   a2d_96k_renumbered: the shuffled block renumbered along the curve (World::renumber_along_curve) after
//                 bonding: what the renumbering gives back
//
// Specimens: bench/packing.hpp ("drop and roll" deposition, deterministic and seeded), radii uniform in
// [1, 1.5] mm, every pair with a gap <= 1e-5 m bonded. Loading: two planes touching the extreme particles
// along y (2D) / z (3D), each moving inward at 0.1 m/s. 2D: k_n = k_t = 2e10 Pa, R_n = 1e5 N/m,
// R_t = 1e6 N/m; 3D: k_n = k_t = 5e7 N/m, R_n = R_t = 2.5e3 N; both mu = 0.839, density 2650, damping 0.2.
// Fixed time step 1e-7 s (if that is above World::critical_time_step(), 0.8 x the estimate is used; the
// counter `dt` says which). 20 warm-up steps, then one benchmark iteration = one World::step, no output.
//
// Counters: items_per_second = particle-steps per second (real time), N, contacts_per_particle (2 x pairs
// carrying force / N, at the end), bonds_per_particle (2 x intact bonds / N), pairs_per_particle (2 x
// candidate pairs in the contact list / N), world_B_per_particle (heap bytes held by the World after the
// warm-up, from a counting operator new), peak_RSS (VmHWM of the process so far), allocs_per_step (heap
// allocations inside the timed steps), rebuilds (neighbour-list rebuilds inside the timed steps),
// broken (bonds broken by the end), dt, dt_crit, threads, mean_index_gap (mean |j - i| over the pairs: how
// local the particle numbering is).
//
// Environment: ROCKDEM_BENCH_STEPS_SCALE multiplies the number of timed steps (default 1).
// Extra flags: --rockdem_specimens prints the specimens' statistics (and the World's heap use) and exits;
// --rockdem_checksum runs each case's steps untimed and prints a hash of the final state (to check that a
// speed-up changes no result bit; it must not depend on OMP_NUM_THREADS either).
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>
#include <string>

#include "engine/world.hpp"
#include "neighbour/cell_grid.hpp"
#include "packing.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

// ---- a counting heap: live bytes and allocation count (all threads) -----------------------------------
namespace {
std::atomic<long long> g_live_bytes{0};
std::atomic<long long> g_allocations{0};

void* counted_alloc(std::size_t n) {
    void* p = std::malloc(n ? n : 1);
    if (!p) throw std::bad_alloc();
    g_live_bytes.fetch_add(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    return p;
}
void* counted_alloc_aligned(std::size_t n, std::size_t align) {
    void* p = std::aligned_alloc(align, ((n ? n : 1) + align - 1) / align * align);
    if (!p) throw std::bad_alloc();
    g_live_bytes.fetch_add(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    return p;
}
void counted_free(void* p) noexcept {
    if (!p) return;
    g_live_bytes.fetch_sub(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
    std::free(p);
}
}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
    try { return counted_alloc(n); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
    try { return counted_alloc(n); } catch (...) { return nullptr; }
}
void* operator new(std::size_t n, std::align_val_t a) { return counted_alloc_aligned(n, std::size_t(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_alloc_aligned(n, std::size_t(a)); }
void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { counted_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { counted_free(p); }

namespace rockdem::bench {
namespace {

constexpr real kGapTolerance = 1e-5;   // [m]: pairs this close are bonded (0.8 % of the mean radius)
constexpr real kPlatenSpeed = 0.1;     // [m/s], each platen, inward
constexpr real kTimeStep = 1e-7;       // [s]
constexpr int kWarmupSteps = 20;

struct Case {
    const char* name;
    PackingSpec packing;
    ContactParams contact;
    long steps;
    bool shuffled = false;  ///< particles numbered at random instead of in deposition (bottom-up) order
    bool renumbered = false;  ///< then renumbered along the space-filling curve, bonds and all
};

ContactParams params_2d() {
    ContactParams c;
    c.normal_stiffness = 2e10, c.shear_stiffness = 2e10, c.friction_coefficient = 0.839;
    c.bond_tensile_strength = 1e5, c.bond_shear_strength = 1e6;
    return c;
}
ContactParams params_3d() {
    ContactParams c;
    c.normal_stiffness = 5e7, c.shear_stiffness = 5e7, c.friction_coefficient = 0.839;
    c.bond_tensile_strength = 2.5e3, c.bond_shear_strength = 2.5e3;
    return c;
}
PackingSpec packing_spec(int dim, real width, real height, std::uint64_t seed) {
    PackingSpec s;
    s.dim = dim, s.width = width, s.height = height, s.seed = seed;
    return s;
}

Case g_cases[] = {
    {"a2d_2k", packing_spec(2, 0.109, 0.109, 20261), params_2d(), 2000},
    {"a2d_96k", packing_spec(2, 0.763, 0.763, 20262), params_2d(), 50},
    {"b3d_50k", packing_spec(3, 0.090, 0.090, 20263), params_3d(), 50},
    // (b) at 21 x the area: ~2 million discs, for the cost per particle-step against N
    {"a2d_2m", packing_spec(2, 3.50, 3.50, 20264), params_2d(), 10},
    // (b) again with the particles numbered at random: what a specimen without spatial ordering costs
    {"a2d_96k_shuffled", packing_spec(2, 0.763, 0.763, 20262), params_2d(), 50, true},
    // ... and renumbered along the curve after bonding (as the scenario reader does with a specimen file)
    {"a2d_96k_renumbered", packing_spec(2, 0.763, 0.763, 20262), params_2d(), 50, true, true},
};
constexpr int kCases = int(sizeof(g_cases) / sizeof(g_cases[0]));

/// The specimen of case c (deposited once per process and kept).
const Packing& packing_of(int c) {
    static std::unique_ptr<Packing> cache[kCases];
    if (!cache[c]) {
        Packing p = deposit(g_cases[c].packing);
        if (g_cases[c].shuffled) {  // Fisher-Yates with a fixed generator
            std::uint64_t state = 0x5eed;
            for (std::size_t k = p.centre.size(); k > 1; --k) {
                state = state * 6364136223846793005ULL + 1442695040888963407ULL;
                const std::size_t m = std::size_t((state >> 33) % k);
                std::swap(p.centre[k - 1], p.centre[m]);
                std::swap(p.radius[k - 1], p.radius[m]);
            }
        }
        cache[c] = std::make_unique<Packing>(std::move(p));
    }
    return *cache[c];
}

/// Bonds every pair with gap <= tol, as World::bond_touching_pairs does, but in one pass: that function
/// inserts bond by bond into the sorted contact list (World::add_bond copies the whole list per bond,
/// quadratic: hours for 100k discs). The grid returns the pairs sorted by (i, j), so the list is appended
/// in order. Must be called before the first step, on a world without contacts.
template <int D>
long bond_touching_pairs_bulk(World<D>& w, real tol) {
    CellGrid<D> grid;
    std::vector<std::pair<Index, Index>> pairs;
    grid.find_pairs(w.particles.position, w.particles.radius, tol, pairs);
    long made = 0;
    for (auto [a, b] : pairs) {
        const int mi = w.particles.material[a], mj = w.particles.material[b];
        const ContactParams& p = w.interactions.get(mi, mj);
        if (!p.defined || (p.bond_tensile_strength <= 0 && p.bond_shear_strength <= 0)) continue;
        const real distance = norm(w.particles.position[b] - w.particles.position[a]);
        if (distance - w.particles.radius[a] - w.particles.radius[b] > tol) continue;
        const int pair = w.interactions.pair_index(mi, mj);
        w.contacts.push_back(a, b, pair, w.interactions.slot_state(pair));
        w.contacts.state.back() |= kBonded | kFresh;
        w.contacts.bond_length.back() = distance;
        ++made;
    }
    return made;
}

/// The specimen between two platens; not yet prepared.
template <int D>
std::unique_ptr<World<D>> make_world(const Packing& pk, const ContactParams& cp, bool bulk_bonding = true) {
    auto w = std::make_unique<World<D>>();
    Material m;
    m.name = "rock";
    m.density = 2650;
    m.translational_damping = 0.2;
    m.rotational_damping = 0.2;
    w->add_material(m);
    w->set_interaction(0, 0, cp);
    real bottom = 1e300, top = -1e300;
    for (std::size_t k = 0; k < pk.centre.size(); ++k) {
        ParticleSpec<D> s;
        for (int c = 0; c < D; ++c) s.position[c] = pk.centre[k][c];
        s.radius = pk.radius[k];
        s.material = 0;
        w->add_particle(s);
        bottom = std::min(bottom, s.position[D - 1] - s.radius);
        top = std::max(top, s.position[D - 1] + s.radius);
    }
    if (bulk_bonding)
        bond_touching_pairs_bulk(*w, kGapTolerance);
    else
        w->bond_touching_pairs(kGapTolerance);
    Vec<D> point{}, normal{};
    point[D - 1] = bottom, normal[D - 1] = 1;
    const Index lower = w->add_plane("bottom", point, normal, 0);
    point[D - 1] = top, normal[D - 1] = -1;
    const Index upper = w->add_plane("top", point, normal, 0);
    w->walls[lower].velocity[D - 1] = kPlatenSpeed;
    w->walls[upper].velocity[D - 1] = -kPlatenSpeed;
    return w;
}

/// The world of case c (make_world, then the case's renumbering).
template <int D>
std::unique_ptr<World<D>> world_of_case(int c) {
    auto w = make_world<D>(packing_of(c), g_cases[c].contact);
    if (g_cases[c].renumbered) w->renumber_along_curve();
    return w;
}

/// Fixes the step: 1e-7 s if that is at or below the critical estimate, else 0.8 x the estimate.
template <int D>
real prepare_with_time_step(World<D>& w) {
    w.settings.auto_time_step = true;
    w.settings.time_step_safety = 0.8;
    w.prepare();
    const real estimate = w.critical_time_step();
    if (kTimeStep <= estimate) {
        w.settings.auto_time_step = false;
        w.settings.time_step = kTimeStep;
        w.prepare();
    }
    return estimate;
}

long read_status_kib(const char* key) {
    std::ifstream f("/proc/self/status");
    std::string line;
    const std::size_t len = std::strlen(key);
    while (std::getline(f, line))
        if (line.compare(0, len, key) == 0) return std::atol(line.c_str() + len + 1);
    return -1;
}

int thread_count() {
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

template <int D>
void BM_step(benchmark::State& state, int c) {
    const long long heap0 = g_live_bytes.load();
    auto w = world_of_case<D>(c);
    const real estimate = prepare_with_time_step(*w);
    w->run(kWarmupSteps);
    const long long world_bytes = g_live_bytes.load() - heap0;
    const long n = w->particles.size();
    const long rebuilds0 = w->neighbour_rebuilds();
    const long long allocs0 = g_allocations.load();

    for (auto _ : state) w->step();

    const long long allocs = g_allocations.load() - allocs0;
    state.SetItemsProcessed(state.iterations() * n);
    using benchmark::Counter;
    state.counters["N"] = Counter(real(n));
    state.counters["contacts_per_particle"] = Counter(2.0 * real(w->touching_contact_count()) / real(n));
    state.counters["bonds_per_particle"] = Counter(2.0 * real(w->intact_bond_count()) / real(n));
    state.counters["pairs_per_particle"] = Counter(2.0 * real(w->contacts.size()) / real(n));
    state.counters["world_B_per_particle"] = Counter(real(world_bytes) / real(n));
    state.counters["peak_RSS"] = Counter(1024.0 * real(read_status_kib("VmHWM:")), Counter::kDefaults,
                                         Counter::kIs1024);
    state.counters["allocs_per_step"] = Counter(real(allocs) / real(state.iterations()));
    state.counters["rebuilds"] = Counter(real(w->neighbour_rebuilds() - rebuilds0));
    state.counters["broken"] = Counter(real(w->broken_bond_count()));
    state.counters["dt"] = Counter(w->time_step());
    state.counters["dt_crit"] = Counter(estimate);
    state.counters["threads"] = Counter(thread_count());
    double index_gap = 0;  // locality of the numbering: mean |j - i| over the pairs
    for (std::size_t k = 0; k < w->contacts.size(); ++k) index_gap += double(w->contacts.j[k] - w->contacts.i[k]);
    state.counters["mean_index_gap"] = Counter(w->contacts.size() ? index_gap / double(w->contacts.size()) : 0);
}

template <class T>
std::size_t held(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}
template <int D>
std::size_t held(const ParticleStore<D>& p) {
    return held(p.position) + held(p.velocity) + held(p.angular_velocity) + held(p.orientation) + held(p.radius) +
           held(p.mass) + held(p.inertia) + held(p.material) + held(p.constraint) + held(p.rotation_locked) +
           held(p.prescribed_velocity) + held(p.force) + held(p.torque) + held(p.initial_position) + held(p.id);
}
template <int D>
std::size_t held(const ContactList<D>& c) {
    return held(c.i) + held(c.j) + held(c.pair) + held(c.state) + held(c.bond_length) + held(c.shear_displacement) +
           held(c.normal_force) + held(c.load);
}

template <int D>
void print_specimen(int c) {
    const Packing& pk = packing_of(c);
    const PackingStats st = packing_stats(pk, kGapTolerance);
    std::printf("%-8s dim %d  N %ld  box %.4g m wide x %.4g m (top %.5g, bottom %.3g)  solid fraction %.4f\n",
                g_cases[c].name, pk.dim, st.n, pk.width, st.top - st.bottom, st.top, st.bottom, st.solid_fraction);
    std::printf("         pairs with gap <= %.0e m: %ld  -> bonds per particle %.3f; fewer than 2: %.2f %%; "
                "max overlap %.2e m\n",
                kGapTolerance, st.pairs_within_tolerance, st.bonds_per_particle, 100 * st.rattler_fraction,
                st.max_overlap);
    std::printf("         deposition: %ld drops, %ld too high, %ld stuck, %ld marginal rests, %.2f s\n", pk.drops,
                pk.rejected_high, pk.rejected_stuck, pk.odd_rests, pk.build_seconds);
    const long long heap0 = g_live_bytes.load();
    auto w = world_of_case<D>(c);
    const real estimate = prepare_with_time_step(*w);
    w->run(kWarmupSteps);
    const double n = double(pk.centre.size()), total = double(g_live_bytes.load() - heap0);
    const double parts = double(held(w->particles)), pairs = double(held(w->contacts)),
                 walls = double(held(w->wall_contacts));
    std::printf("         heap per particle: %.0f B = particle store %.0f (size-exact %.0f) + contact list %.0f "
                "(%.0f per pair, size-exact %.0f) + wall pairs %.0f + the World's private buffers %.0f\n",
                total / n, parts / n, double(sizeof(Vec<D>) * 5 + sizeof(Spin<D>) * 2 + sizeof(Orientation<D>) + 8 * 3 + 6),
                pairs / n, pairs / double(w->contacts.size()), double(4 * 3 + 1 + 8 * 3 + sizeof(Vec<D>) * 2 + sizeof(Spin<D>) * 2),
                walls / n, (total - parts - pairs - walls) / n);
    std::printf("         world: %ld bonds, %zu candidate pairs, %zu wall pairs; dt %.4g s (critical estimate "
                "%.4g s)\n",
                w->intact_bond_count(), w->contacts.size(), w->wall_contacts.size(), w->time_step(), estimate);
    if (pk.centre.size() < 5000) {  // the engine's own bonding gives the same list (and how long it takes)
        const auto t0 = std::chrono::steady_clock::now();
        auto w2 = make_world<D>(pk, g_cases[c].contact, false);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        auto w1 = make_world<D>(pk, g_cases[c].contact, true);
        w1->prepare(), w2->prepare();
        const auto &a = w1->contacts, &b = w2->contacts;
        const bool same = a.i == b.i && a.j == b.j && a.pair == b.pair && a.state == b.state &&
                          a.bond_length == b.bond_length && a.shear_displacement == b.shear_displacement;
        std::printf("         World::bond_touching_pairs: same contact list as the bulk bonding: %s (%.3f s)\n",
                    same ? "yes" : "NO", s);
    }
}

template <class T>
void hash_bytes(std::uint64_t& h, const std::vector<T>& v) {
    const auto* b = reinterpret_cast<const unsigned char*>(v.data());
    for (std::size_t k = 0; k < v.size() * sizeof(T); ++k) h = (h ^ b[k]) * 0x100000001b3ULL;  // FNV-1a
}

/// Runs a case's warm-up and timed steps untimed and prints a hash of the final state, to check that a
/// speed change leaves the results bit for bit the same (the hash must not depend on the thread count).
template <int D>
void print_checksum(int c) {
    auto w = world_of_case<D>(c);
    prepare_with_time_step(*w);
    w->run(kWarmupSteps + g_cases[c].steps);
    std::uint64_t h = 0xcbf29ce484222325ULL;
    hash_bytes(h, w->particles.position), hash_bytes(h, w->particles.velocity);
    hash_bytes(h, w->particles.angular_velocity), hash_bytes(h, w->contacts.shear_displacement);
    hash_bytes(h, w->contacts.normal_force);
    hash_bytes(h, w->particles.force), hash_bytes(h, w->particles.torque), hash_bytes(h, w->particles.orientation);
    std::printf("%-8s %ld steps: state hash %016llx, elastic energy %.17g, intact bonds %ld\n", g_cases[c].name,
                w->step_count(), static_cast<unsigned long long>(h), w->elastic_energy(), w->intact_bond_count());
}

}  // namespace
}  // namespace rockdem::bench

int main(int argc, char** argv) {
    using namespace rockdem::bench;
    for (int a = 1; a < argc; ++a)
        if (std::strcmp(argv[a], "--rockdem_specimens") == 0) {
            print_specimen<2>(0);
            print_specimen<2>(1);
            print_specimen<3>(2);
            return 0;
        } else if (std::strcmp(argv[a], "--rockdem_checksum") == 0) {
            print_checksum<2>(0);
            print_checksum<2>(1);
            print_checksum<3>(2);
            return 0;
        }
    double scale = 1;
    if (const char* e = std::getenv("ROCKDEM_BENCH_STEPS_SCALE")) scale = std::atof(e);
    for (int c = 0; c < kCases; ++c) {
        auto* b = g_cases[c].packing.dim == 2
                      ? benchmark::RegisterBenchmark(g_cases[c].name, BM_step<2>, c)
                      : benchmark::RegisterBenchmark(g_cases[c].name, BM_step<3>, c);
        b->Iterations(std::max<long>(1, long(scale * double(g_cases[c].steps))))
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
