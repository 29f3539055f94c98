// rockdem's choice of the OpenMP wait policy (core/threads.hpp): passive when the run's threads and the tasks
// already running would share a core, the runtime's spinning default otherwise; and the thread count it
// reads before the command line is parsed.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "core/threads.hpp"

namespace rockdem {
namespace {

TEST(WaitPolicy, PassiveExactlyWhenTheThreadsWouldShareACore) {
    EXPECT_EQ(choose_wait_policy(0, 2, 2), "");         // an idle 2-core machine, 2 threads: spin
    EXPECT_EQ(choose_wait_policy(1, 2, 2), "passive");  // one other task: a thread would wait for a core
    EXPECT_EQ(choose_wait_policy(1, 1, 2), "");         // one thread beside one task: each has a core
    EXPECT_EQ(choose_wait_policy(2, 1, 2), "passive");
    EXPECT_EQ(choose_wait_policy(0, 64, 2), "passive");  // more threads than cores
    EXPECT_EQ(choose_wait_policy(3, 12, 16), "");
    EXPECT_EQ(choose_wait_policy(5, 12, 16), "passive");
}

TEST(WaitPolicy, RequestedThreadsFromTheCommandLineThenTheEnvironment) {
    const char* before = std::getenv("OMP_NUM_THREADS");
    const std::string saved = before ? before : "";
    char prog[] = "rockdem", run[] = "run", threads[] = "--threads", three[] = "3", eq[] = "--threads=5", bad[] = "x";
    unsetenv("OMP_NUM_THREADS");
    char* a1[] = {prog, run, threads, three};
    EXPECT_EQ(requested_threads(4, a1, 16), 3);
    char* a2[] = {prog, run, eq};
    EXPECT_EQ(requested_threads(3, a2, 16), 5);
    char* a3[] = {prog, run};
    EXPECT_EQ(requested_threads(2, a3, 16), 16);  // nothing given: every core
    char* a4[] = {prog, run, threads, bad};
    EXPECT_EQ(requested_threads(4, a4, 16), 16);  // not a number: CLI11 refuses it later; the cores here
    setenv("OMP_NUM_THREADS", "4,2", 1);
    EXPECT_EQ(requested_threads(2, a3, 16), 4);  // the leading number of OMP_NUM_THREADS
    EXPECT_EQ(requested_threads(4, a1, 16), 3);  // --threads wins
    if (before) setenv("OMP_NUM_THREADS", saved.c_str(), 1);
    else unsetenv("OMP_NUM_THREADS");
}

// Two threads of this process that spin are running (or queued to run) while the count is read: at least 2.
TEST(WaitPolicy, OtherRunnableTasksCountsSpinningThreads) {
    std::atomic<bool> stop{false};
    auto spin = [&] {
        while (!stop.load(std::memory_order_relaxed)) {
        }
    };
    std::thread a(spin), b(spin);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const int others = other_runnable_tasks();
    stop = true;
    a.join(), b.join();
    EXPECT_GE(others, 2);
    EXPECT_LT(others, 100000);
}

}  // namespace
}  // namespace rockdem
