// The lane helpers are instantiated at the end of this file, outside the header's own -Wpsabi pragma; they are all
// inlined into the target-attributed entry points below, so no vector crosses a call.
#pragma GCC diagnostic ignored "-Wpsabi"

#include "engine/simd_lanes.hpp"

#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace rockdem {

namespace {

// Rows of the second particle of the pairs this many slots ahead are fetched early (no effect on results), as
// in the scalar pair loop.
constexpr std::size_t kPrefetchSlots = 16;

template <int W>
[[gnu::always_inline]] inline std::size_t run_groups(const PairArrays<3>& arrays, std::size_t begin,
                                                     std::size_t groups, std::size_t* fallback) {
    // A local copy: the caller's may be changed by any store of a state byte (a char may alias anything), and the
    // compiler would load the pointers again for every group.
    const PairArrays<3> a = arrays;
    std::size_t handed_back = 0;
    const std::size_t count = std::size_t(a.count);
    for (std::size_t g = 0; g < groups; ++g) {
        const std::size_t k = begin + g * W;
        if (k + kPrefetchSlots + W <= count)
            for (std::size_t l = 0; l < std::size_t(W); ++l) {
                const Index ahead = a.second[k + kPrefetchSlots + l];
                __builtin_prefetch(&a.x[ahead]), __builtin_prefetch(&a.v[ahead]), __builtin_prefetch(&a.w[ahead]);
            }
        if (!lanes::bonded_pairs_in_lanes<W>(a, k)) fallback[handed_back++] = k;
    }
    return handed_back;
}

#if defined(__x86_64__) && defined(__GNUC__)
#define ROCKDEM_HAS_SIMD_LANES 1
// The instruction sets as target attributes: the rest of the program stays baseline x86-64. No "fma": the lanes
// must round as the scalar code does (the build also says -ffp-contract=off).
[[gnu::target("avx2")]] std::size_t run_avx2(const PairArrays<3>& a, std::size_t begin, std::size_t groups,
                                             std::size_t* fallback) {
    return run_groups<4>(a, begin, groups, fallback);
}
[[gnu::target("avx512f")]] std::size_t run_avx512(const PairArrays<3>& a, std::size_t begin, std::size_t groups,
                                                  std::size_t* fallback) {
    return run_groups<8>(a, begin, groups, fallback);
}
#else
#define ROCKDEM_HAS_SIMD_LANES 0
#endif

bool supported(SimdLanes lanes) {
#if ROCKDEM_HAS_SIMD_LANES
    switch (lanes) {
        case SimdLanes::Scalar: return true;
        case SimdLanes::Avx2: return __builtin_cpu_supports("avx2");
        case SimdLanes::Avx512: return __builtin_cpu_supports("avx512f");
    }
    return false;
#else
    return lanes == SimdLanes::Scalar;
#endif
}

/// std::invalid_argument naming `what` if this processor lacks the lanes.
SimdLanes require_supported(SimdLanes lanes, const std::string& what) {
    if (!supported(lanes))
        throw std::invalid_argument(fmt::format("{}: this processor has no {}", what, simd_lanes_name(lanes)));
    return lanes;
}

SimdLanes lanes_from_environment() {
    const char* name = std::getenv("ROCKDEM_SIMD_LANES");
    if (!name || !*name) return best_simd_lanes();
    const std::string what = "environment variable ROCKDEM_SIMD_LANES";
    return require_supported(parse_simd_lanes(name, what), what + "=" + name);
}

std::atomic<int> chosen{-1};

}  // namespace

SimdLanes best_simd_lanes() {
    // AVX2 before AVX-512: on the development machine (AMD Zen 5) the 8 lanes ran the 3D bench 22% slower than
    // the 4 (docs/performance.md, "SIMD lanes"). Both give the same bits.
    if (supported(SimdLanes::Avx2)) return SimdLanes::Avx2;
    if (supported(SimdLanes::Avx512)) return SimdLanes::Avx512;
    return SimdLanes::Scalar;
}

SimdLanes simd_lanes() {
    int c = chosen.load(std::memory_order_relaxed);
    if (c < 0) {
        c = int(lanes_from_environment());
        chosen.store(c, std::memory_order_relaxed);
    }
    return SimdLanes(c);
}

void set_simd_lanes(SimdLanes lanes) {
    chosen.store(int(require_supported(lanes, "set_simd_lanes")), std::memory_order_relaxed);
}

SimdLanesKernel simd_lanes_kernel(SimdLanes lanes) {
#if ROCKDEM_HAS_SIMD_LANES
    switch (lanes) {
        case SimdLanes::Avx2: return {4, run_avx2};
        case SimdLanes::Avx512: return {8, run_avx512};
        case SimdLanes::Scalar: break;
    }
#endif
    (void)lanes;
    return {};
}

const char* simd_lanes_name(SimdLanes lanes) {
    switch (lanes) {
        case SimdLanes::Avx2: return "avx2";
        case SimdLanes::Avx512: return "avx512";
        case SimdLanes::Scalar: break;
    }
    return "scalar";
}

SimdLanes parse_simd_lanes(const std::string& name, const std::string& what) {
    if (name == "scalar") return SimdLanes::Scalar;
    if (name == "avx2") return SimdLanes::Avx2;
    if (name == "avx512") return SimdLanes::Avx512;
    throw std::invalid_argument(fmt::format("{}: '{}' is not one of scalar, avx2, avx512", what, name));
}

}  // namespace rockdem
