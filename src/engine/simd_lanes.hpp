// Which instruction set the 3D pair loop runs its common case in (contact/bonded_pairs_in_lanes.hpp): chosen once
// from what the processor has, or by the environment variable ROCKDEM_SIMD_LANES (scalar, avx2, avx512). The
// results are the same bits whichever it is; only the speed differs.
#pragma once

#include <cstddef>
#include <string>

#include "contact/bonded_pairs_in_lanes.hpp"

namespace rockdem {

enum class SimdLanes { Scalar, Avx2, Avx512 };

/// The lane kernel of the 3D pair loop.
struct SimdLanesKernel {
    /// `groups` groups of `width` slots from slot `begin` on; the first slot of each group that the
    /// lanes handed back (see bonded_pairs_in_lanes) goes into `fallback`, and their count is returned.
    int width = 1;  ///< 1: none, the scalar pair loop only
    std::size_t (*run)(const PairArrays<3>& a, std::size_t begin, std::size_t groups, std::size_t* fallback) = nullptr;
};

/// The lanes used unless told otherwise: AVX2 where the processor has it (faster than AVX-512 where measured),
/// else AVX-512, else Scalar (also on a processor or a compiler without them).
SimdLanes best_simd_lanes();
/// The lanes in use: ROCKDEM_SIMD_LANES if set (an unknown name or one this processor lacks is an error,
/// std::invalid_argument, naming the variable and the allowed values), else best_simd_lanes().
SimdLanes simd_lanes();
/// Choose the lanes (tests, benchmarks); std::invalid_argument if this processor lacks them.
void set_simd_lanes(SimdLanes lanes);
SimdLanesKernel simd_lanes_kernel(SimdLanes lanes);
const char* simd_lanes_name(SimdLanes lanes);
/// "scalar", "avx2" or "avx512" to SimdLanes; std::invalid_argument naming `what` for anything else.
SimdLanes parse_simd_lanes(const std::string& name, const std::string& what);

}  // namespace rockdem
