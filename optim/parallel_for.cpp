#include "optim/parallel_for.h"

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace dribble {

void ParallelFor(int count, int threads, const std::function<void(int)>& task,
                 std::atomic<bool>* failed) {
  std::atomic<bool> own_failed{false};
  std::atomic<bool>& any_failed = failed != nullptr ? *failed : own_failed;
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(std::max(0, count)));
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < count && !any_failed; i = next++) {
      try {
        task(i);
      } catch (...) {
        // An exception must not leave its thread (std::terminate): kept for
        // the caller, in the slot of its index.
        errors[static_cast<std::size_t>(i)] = std::current_exception();
        any_failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, count); ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

}  // namespace dribble
