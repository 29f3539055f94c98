// Thread count of the OpenMP loops in the time step. Results do not depend on it (see docs/method.md).
#pragma once

#include <string>

namespace rockdem {

void set_thread_count(int threads);  ///< no effect in a build without OpenMP
int thread_count();                  ///< 1 in a build without OpenMP

/// rockdem's OpenMP wait policy: a thread that waits at a barrier sleeps at once (OMP_WAIT_POLICY=passive)
/// instead of spinning (libgomp's default: 300,000 spins, ~3 ms). Spinning is a little faster on an idle
/// machine; on a busy one the spinning thread burns the core its partner needs, and a run on 2 threads gets
/// 5-70 times slower (docs/performance.md, "The OpenMP wait policy").
inline constexpr const char* kDefaultWaitPolicy = "passive";

/// Applies rockdem's wait policy unless the user set OMP_WAIT_POLICY or GOMP_SPINCOUNT. libgomp reads these
/// once, when it loads (before main), so the program starts itself again (execv of /proc/self/exe with
/// `argv`) with OMP_WAIT_POLICY = kDefaultWaitPolicy and the marker ROCKDEM_DEFAULT_WAIT_POLICY set; the
/// second start finds OMP_WAIT_POLICY set and goes on. Call it first thing in main(). Without libgomp, or
/// where the exec fails, it does nothing and the runtime's default stays.
void apply_default_wait_policy(char** argv);

/// The wait policy in effect, for summary.json and --version: e.g. "OMP_WAIT_POLICY=passive (rockdem's
/// default)", "OMP_WAIT_POLICY=passive (set by the user)", or "the OpenMP runtime's default" where
/// nothing is set (a program that does not call apply_default_wait_policy, such as the unit tests).
std::string wait_policy();

}  // namespace rockdem
