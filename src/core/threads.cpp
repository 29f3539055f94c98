#include "core/threads.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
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

std::string choose_wait_policy(int other_runnable, int threads, int cores) {
    return other_runnable + threads > cores ? kBusyMachineWaitPolicy : "";
}

int other_runnable_tasks() {
    // The least of five readings 1 ms apart: a parent that has just started this program is still running
    // for a moment, and a task that runs for a millisecond does not make the machine busy.
    long least = std::numeric_limits<long>::max();
    for (int reading = 0; reading < 5; ++reading) {
        if (reading > 0) usleep(1000);
        std::ifstream stat("/proc/stat");
        std::string name;
        long value = 0;
        while (stat >> name) {
            if (name == "procs_running" && stat >> value) {
                least = std::min(least, value - 1);
                break;
            }
            stat.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
        }
    }
    return least == std::numeric_limits<long>::max() ? 0 : int(std::max(0L, least));
}

int requested_threads(int argc, char** argv, int cores) {
    auto leading_number = [](const char* text) {
        char* end = nullptr;
        const long n = text ? std::strtol(text, &end, 10) : 0;
        return end != text && n > 0 && n <= 1024 ? int(n) : 0;
    };
    for (int k = 1; k < argc; ++k) {
        const std::string arg = argv[k];
        if (arg == "--threads" && k + 1 < argc) {
            if (const int n = leading_number(argv[k + 1])) return n;
        } else if (arg.rfind("--threads=", 0) == 0) {
            if (const int n = leading_number(argv[k] + 10)) return n;
        }
    }
    if (const int n = leading_number(std::getenv("OMP_NUM_THREADS"))) return n;
    return cores;
}

void apply_default_wait_policy(int argc, char** argv) {
#if defined(_OPENMP) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)  // libgomp
    if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT") || std::getenv(kDefaultMarker)) return;
    const int cores = std::max(1, int(sysconf(_SC_NPROCESSORS_ONLN)));
    const int others = other_runnable_tasks();
    const std::string policy = choose_wait_policy(others, requested_threads(argc, argv, cores), cores);
    if (policy.empty()) {  // idle: the runtime's default, already in effect; only the record of the choice
        setenv(kDefaultMarker, "idle", 1);
        return;
    }
    if (setenv("OMP_WAIT_POLICY", policy.c_str(), 1) != 0 || setenv(kDefaultMarker, std::to_string(others).c_str(), 1) != 0) return;
    execv("/proc/self/exe", argv);
    unsetenv("OMP_WAIT_POLICY");  // the exec failed: this process keeps the runtime's default, and says so
    unsetenv(kDefaultMarker);
#else
    (void)argc, (void)argv;
#endif
}

std::string wait_policy() {
    std::vector<std::string> set;
    for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"})
        if (const char* value = std::getenv(name)) set.push_back(fmt::format("{}={}", name, value));
    const char* marker = std::getenv(kDefaultMarker);
    if (set.empty())
        return marker && std::string(marker) == "idle"
                   ? "the OpenMP runtime's default, spinning (rockdem's choice: the machine was idle at start)"
                   : "the OpenMP runtime's default";
    const char* policy = std::getenv("OMP_WAIT_POLICY");
    const bool ours = marker && set.size() == 1 && policy && std::string(policy) == kBusyMachineWaitPolicy;
    return fmt::format("{} ({})", fmt::join(set, " "),
                       ours ? fmt::format("rockdem's choice: {} other task(s) running at start", marker) : "set by the user");
}

}  // namespace rockdem
