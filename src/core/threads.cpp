#include "core/threads.hpp"

#include <unistd.h>

#include <cstdlib>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace rockdem {

namespace {
constexpr const char* kDefaultMarker = "ROCKDEM_DEFAULT_WAIT_POLICY";
}  // namespace

void set_thread_count(int threads) {
#ifdef _OPENMP
    if (threads > 0) omp_set_num_threads(threads);
#else
    (void)threads;
#endif
}

int thread_count() {
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

void apply_default_wait_policy(char** argv) {
#if defined(_OPENMP) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)  // libgomp
    if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT") || std::getenv(kDefaultMarker)) return;
    if (setenv("OMP_WAIT_POLICY", kDefaultWaitPolicy, 1) != 0 || setenv(kDefaultMarker, "1", 1) != 0) return;
    execv("/proc/self/exe", argv);
    unsetenv("OMP_WAIT_POLICY");  // the exec failed: this process keeps the runtime's default, and says so
    unsetenv(kDefaultMarker);
#else
    (void)argv;
#endif
}

std::string wait_policy() {
    std::vector<std::string> set;
    for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"})
        if (const char* value = std::getenv(name)) set.push_back(fmt::format("{}={}", name, value));
    if (set.empty()) return "the OpenMP runtime's default";
    const char* policy = std::getenv("OMP_WAIT_POLICY");
    const bool ours = std::getenv(kDefaultMarker) && set.size() == 1 && policy && std::string(policy) == kDefaultWaitPolicy;
    return fmt::format("{} ({})", fmt::join(set, " "), ours ? "rockdem's default" : "set by the user");
}

}  // namespace rockdem
