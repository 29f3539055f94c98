// Thread count of the OpenMP loops in the time step. Results do not depend on it (see docs/method.md).
#pragma once

#include <string>

namespace rockdem {

/// Below this many items a loop of the time step runs on the calling thread: for small worlds the cost of
/// starting a parallel region (several per step, and far more when the cores are oversubscribed) exceeds the
/// work. The result does not depend on it (each item is computed and stored independently, in a fixed order).
inline constexpr long kMinParallelItems = 1024;

void set_thread_count(int threads);  ///< no effect in a build without OpenMP
int thread_count();                  ///< 1 in a build without OpenMP

/// rockdem's OpenMP wait policy. A thread that waits at a barrier either spins first (libgomp's default:
/// 300,000 spins, ~3 ms), which is the fastest on an idle machine, or sleeps at once (OMP_WAIT_POLICY=passive).
/// On a busy machine the spinning thread burns the core its partner needs, and a run on 2 threads gets 5-70
/// times slower; on an idle one, sleeping costs the 2D cut ~60% on 2 threads (docs/performance.md, "Threads
/// and the OpenMP wait policy"). So rockdem chooses at start, from the machine's load then.
inline constexpr const char* kBusyMachineWaitPolicy = "passive";

/// The wait policy for a run of `threads` threads on `cores` cores while `other_runnable` other tasks are
/// running: passive when they would share a core (other_runnable + threads > cores), else "" (the runtime's
/// default, spinning).
std::string choose_wait_policy(int other_runnable, int threads, int cores);

/// The tasks running on the machine now besides this one: /proc/stat's procs_running less one, the least of
/// five readings 1 ms apart (0 if unknown).
int other_runnable_tasks();

/// The threads a run will use, before the command line is parsed: `--threads N` in argv, else the leading
/// number of OMP_NUM_THREADS, else the cores.
int requested_threads(int argc, char** argv, int cores);

/// Applies rockdem's choice unless the user set OMP_WAIT_POLICY or GOMP_SPINCOUNT. libgomp reads these once,
/// when it loads (before main), so on a busy machine the program starts itself again (execv of
/// /proc/self/exe with `argv`) with OMP_WAIT_POLICY=passive; the marker ROCKDEM_DEFAULT_WAIT_POLICY records
/// the choice (and that it was made) for wait_policy(). Call it first thing in main(). Without libgomp, or
/// where the exec fails, the runtime's default stays.
void apply_default_wait_policy(int argc, char** argv);

/// The wait policy in effect, for summary.json: e.g. "OMP_WAIT_POLICY=passive (rockdem's choice: 3 other tasks
/// running at start)", "the OpenMP runtime's default, spinning (rockdem's choice: the machine was idle at
/// start)", "OMP_WAIT_POLICY=active (set by the user)", or "the OpenMP runtime's default" where nothing chose
/// (a program that does not call apply_default_wait_policy, such as the unit tests).
std::string wait_policy();

}  // namespace rockdem
