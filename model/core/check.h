#pragma once
/// The assertion tier for internal invariants. A failed check is a bug in
/// dribble, never bad input (that is a ValidationReport or a typed status):
/// it is always on, costs one branch, and throws InternalError naming the
/// condition and where it failed, so the CLI reports it instead of crashing.
#include <stdexcept>
#include <string>

namespace dribble {

class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] inline void FailCheck(const char* condition, const char* file, int line) {
  throw InternalError(std::string("internal error: ") + condition + " failed at " + file + ":" +
                      std::to_string(line));
}

}  // namespace dribble

#define DRIBBLE_CHECK(condition)                                            \
  do {                                                                      \
    if (!(condition)) ::dribble::FailCheck(#condition, __FILE__, __LINE__); \
  } while (false)
