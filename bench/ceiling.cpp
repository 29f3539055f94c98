// rockdem_ceiling: what one core of this machine can do at best, for the "ceiling" of docs/performance.md.
//   (1) memory bandwidth: a STREAM-like triad a[i] = b[i] + s c[i] over three arrays far larger than the caches
//       (bytes counted as 24 per element: two loads and one store; write-allocate traffic not counted, as in
//       STREAM), plus a read-only sum and a copy;
//   (2) arithmetic rates, compiled with the project's flags (-O3, no -march: SSE2): independent multiply-adds
//       (add and multiply throughput), and the throughput of divisions and square roots, scalar and two per
//       SSE2 instruction, on independent chains (the contact law is bound by these, see the ceiling section).
// Single thread; best of several repetitions, timed by the thread's CPU time (the machine is shared: wall time
// would count the time the thread waits for a core). Usage: rockdem_ceiling [megabytes per array, default 256].
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

namespace {

double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

volatile double g_sink = 0;

template <typename F>
double best_of(int reps, F&& f) {
    double best = 1e300;
    for (int r = 0; r < reps; ++r) {
        const double t0 = cpu_seconds();
        f();
        best = std::min(best, cpu_seconds() - t0);
    }
    return best;
}

// 16 independent accumulators x = x m + c (a multiply and an add each; no FMA: -ffp-contract=off), enough
// chains to cover the 6-cycle latency of the pair: the add and multiply throughput.
[[gnu::noinline]] double mul_add_chains(long iterations) {
    double a[16] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
    const double m = 0.999999, c = 1e-7;
    for (long k = 0; k < iterations; ++k)
        for (double& x : a) x = x * m + c;
    double s = 0;
    for (double x : a) s += x;
    return s;
}

// 8 independent division chains x = c / x (reciprocal-like), scalar code the compiler may pair into SSE2.
[[gnu::noinline]] double division_chains(long iterations) {
    double a[8] = {1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8};
    for (long k = 0; k < iterations; ++k)
        for (double& x : a) x = 1.0000001 / x;
    double s = 0;
    for (double x : a) s += x;
    return s;
}

// The same, kept scalar (one divsd per division, as in most of the engine's code).
[[gnu::noinline, gnu::optimize("no-tree-vectorize", "no-tree-slp-vectorize")]] double scalar_division_chains(long iterations) {
    double a[8] = {1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8};
    for (long k = 0; k < iterations; ++k)
        for (double& x : a) x = 1.0000001 / x;
    double s = 0;
    for (double x : a) s += x;
    return s;
}

// 8 independent square-root chains x = sqrt(x + c).
[[gnu::noinline]] double sqrt_chains(long iterations) {
    double a[8] = {1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8};
    for (long k = 0; k < iterations; ++k)
        for (double& x : a) x = std::sqrt(x + 0.5);
    double s = 0;
    for (double x : a) s += x;
    return s;
}

// One chain of dependent divisions: the latency.
[[gnu::noinline]] double division_latency(long iterations) {
    double x = 1.1;
    for (long k = 0; k < iterations; ++k) x = 1.0000001 / x;
    return x;
}

}  // namespace

int main(int argc, char** argv) {
    const long mb = argc > 1 ? std::atol(argv[1]) : 256;
    const std::size_t n = std::size_t(mb) * 1024 * 1024 / sizeof(double);
    std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 0.5);
    const double s = 3.0;
    const int reps = 5;

    const double t_triad = best_of(reps, [&] {
        for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
        g_sink = a[n / 2];
    });
    const double t_copy = best_of(reps, [&] {
        for (std::size_t i = 0; i < n; ++i) a[i] = b[i];
        g_sink = a[n / 3];
    });
    const double t_sum = best_of(reps, [&] {
        double x0 = 0, x1 = 0, x2 = 0, x3 = 0;
        for (std::size_t i = 0; i + 3 < n; i += 4) x0 += b[i], x1 += b[i + 1], x2 += b[i + 2], x3 += b[i + 3];
        g_sink = x0 + x1 + x2 + x3;
    });
    const double gb = 1e-9 * double(n) * sizeof(double);
    std::printf("memory (%ld MiB per array, 1 thread, best of %d)\n", mb, reps);
    std::printf("  triad a = b + s c : %6.1f GB/s (24 B per element)\n", 3 * gb / t_triad);
    std::printf("  copy  a = b       : %6.1f GB/s (16 B per element)\n", 2 * gb / t_copy);
    std::printf("  sum   of b        : %6.1f GB/s (8 B per element)\n", gb / t_sum);

    // Arithmetic: a small working set, 8 independent chains.
    const long iters = 50'000'000;
    double r = 0;
    const double t_ma = best_of(reps, [&] { r += mul_add_chains(iters); });
    const double t_div = best_of(reps, [&] { r += division_chains(iters / 10); });
    const double t_sdiv = best_of(reps, [&] { r += scalar_division_chains(iters / 10); });
    const double t_sqrt = best_of(reps, [&] { r += sqrt_chains(iters / 10); });
    const double t_lat = best_of(reps, [&] { r += division_latency(iters / 10); });
    g_sink = r;
    const double ops_ma = 16.0 * double(iters), ops_div = 8.0 * double(iters / 10);
    std::printf("arithmetic (1 thread, SSE2 as compiled, 16 (multiply-add) / 8 independent chains)\n");
    std::printf("  multiply + add    : %6.2f Gflop/s (%.3f ns per multiply-add pair)\n", 2 * ops_ma / t_ma * 1e-9,
                t_ma / ops_ma * 1e9);
    std::printf("  division          : %6.3f G/s     (%.3f ns each, throughput)\n", ops_div / t_div * 1e-9,
                t_div / ops_div * 1e9);
    std::printf("  division, scalar  : %6.3f G/s     (%.3f ns each, throughput)\n", ops_div / t_sdiv * 1e-9,
                t_sdiv / ops_div * 1e9);
    std::printf("  square root (+add): %6.3f G/s     (%.3f ns each, throughput)\n", ops_div / t_sqrt * 1e-9,
                t_sqrt / ops_div * 1e9);
    std::printf("  division latency : %6.3f ns (one dependent chain)\n", t_lat / double(iters / 10) * 1e9);
    return 0;
}
