#pragma once
/// Independent tasks on a few threads: multistart starts, robustness samples
/// and the work items of `dribble optimize`. Each task writes only its own
/// slot of the caller's results, so the results do not depend on the thread
/// count or the order in which the tasks finish.
#include <atomic>
#include <functional>

namespace dribble {

/// Runs task(i) for every i in [0, count), each once, on up to `threads`
/// threads (the calling one among them). After a task throws, no further
/// index is started and `*failed` (when given) becomes true, so running tasks
/// can stop early (e.g. through a DesignProblem's stop_requested). Once every
/// thread has joined, the exception of the lowest failed index is rethrown.
void ParallelFor(int count, int threads, const std::function<void(int)>& task,
                 std::atomic<bool>* failed = nullptr);

}  // namespace dribble
