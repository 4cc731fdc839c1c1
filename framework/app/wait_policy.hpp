// How OpenMP threads wait at barriers, chosen by cfsim when the user has not.
//
// libgomp reads its wait policy once, as it loads, from OMP_WAIT_POLICY and GOMP_SPINCOUNT. Its
// default spins a waiting thread for up to 300 000 pauses (milliseconds) before the thread sleeps:
// on a machine whose cores are taken by other work, a thread then spins through its time slice
// while the thread it waits for has no core, and every barrier costs a slice. When neither variable
// is set, cfsim picks a policy and executes itself again with it: passive (sleep at once) when other
// tasks are runnable at the start, so the cores are not free; otherwise a spin bounded to 20 000
// pauses (under a millisecond), long enough that the threads of a step's short serial parts are
// still spinning when the next loop starts (a sleeping thread costs a wake-up at every loop), and
// short enough to bound the loss if other work starts later. On the full L-flow with 2 threads,
// 20 000 pauses measured 1.73x the 1-thread speed, 1 000 pauses 1.41x, libgomp's default 1.60x
// (docs/benchmarks.md).
#pragma once

#include <string>

namespace cf {

// Call first in main(). Returns only when no re-execution was needed (a policy is set, by the user
// or by an earlier call) or possible.
void choose_openmp_wait_policy(char** argv);

// What the run used: the user's setting or cfsim's choice and why, for summary.json.
std::string openmp_wait_policy();

}  // namespace cf
