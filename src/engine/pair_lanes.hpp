// Which instruction set the 3D pair loop runs its common case in (contact/bonded_pairs_in_lanes.hpp): chosen once
// from what the processor has, or by the environment variable ROCKDEM_PAIR_LANES (scalar, avx2, avx512). The
// results are the same bits whichever it is; only the speed differs.
#pragma once

#include <cstddef>
#include <string>

#include "contact/bonded_pairs_in_lanes.hpp"

namespace rockdem {

enum class PairLanes { Scalar, Avx2, Avx512 };

/// The lane kernel: groups of `width` slots from slot `begin` on, `groups` of them; the first slot of each group
/// that the lanes handed back (see bonded_pairs_in_lanes) goes into `fallback`, and their count is returned.
struct PairLanesKernel {
    int width = 1;  ///< 1: none, the scalar pair loop only
    std::size_t (*run)(const PairLoopArrays3& a, std::size_t begin, std::size_t groups, std::size_t* fallback) = nullptr;
};

/// The lanes used unless told otherwise: AVX2 where the processor has it (faster than AVX-512 where measured),
/// else AVX-512, else Scalar (also on a processor or a compiler without them).
PairLanes best_pair_lanes();
/// The lanes in use: ROCKDEM_PAIR_LANES if set (an unknown name or one this processor lacks is an error,
/// std::invalid_argument, naming the variable and the allowed values), else best_pair_lanes().
PairLanes pair_lanes();
/// Choose the lanes (tests, benchmarks); std::invalid_argument if this processor lacks them.
void set_pair_lanes(PairLanes lanes);
PairLanesKernel pair_lanes_kernel(PairLanes lanes);
const char* pair_lanes_name(PairLanes lanes);
/// "scalar", "avx2" or "avx512" to PairLanes; std::invalid_argument naming `what` for anything else.
PairLanes parse_pair_lanes(const std::string& name, const std::string& what);

}  // namespace rockdem
