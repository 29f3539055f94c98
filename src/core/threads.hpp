// Thread count of the OpenMP loops in the time step. Results do not depend on it (see docs/method.md).
#pragma once

namespace rockdem {

void set_thread_count(int threads);  ///< no effect in a build without OpenMP
int thread_count();                  ///< 1 in a build without OpenMP

}  // namespace rockdem
