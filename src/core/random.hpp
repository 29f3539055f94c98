// A small seeded random stream (SplitMix64): the same seed gives the same numbers on every platform and
// compiler (std:: distributions are implementation-defined, so rockdem does not use them).
#pragma once

#include <cstdint>

#include "core/vec.hpp"

namespace rockdem {

class Random {
public:
    explicit Random(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    /// Uniform in [0, 1).
    real uniform() { return real(next() >> 11) * 0x1.0p-53; }
    /// Uniform in [a, b).
    real uniform(real a, real b) { return a + (b - a) * uniform(); }

private:
    std::uint64_t state_;
};

}  // namespace rockdem
