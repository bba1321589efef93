#pragma once
/// The `dribble` command line: every subcommand and option, parsed from an
/// argument vector and dispatched. main() adds only the MPI session and the
/// last resort for an exception; the argument-vector fuzzer
/// (tests/fuzz/cli_fuzz_target.h) calls this directly.
#include <ostream>

#include "cli/process_group.h"

namespace dribble {

/// Output of one command-line run. Rank 0 speaks for a group: `out` and
/// `parse_err` are the streams of its stdout and stderr (the other ranks
/// give streams that drop everything); `err` is this process's stderr.
struct CommandStreams {
  std::ostream& out;
  std::ostream& parse_err;
  std::ostream& err;
};

/// Parses `argv` (argv[0] is the program) and runs the subcommand over
/// `group`; returns the exit code: 0, 1 (the computation failed), 2 (bad
/// input, including every command-line error), 130/143 (stopped by
/// SIGINT/SIGTERM). Exceptions of the commands propagate: main() turns
/// InvalidParameters into 2 and any other into 1.
int RunCommandLine(int argc, const char* const* argv, const ProcessGroup& group,
                   const CommandStreams& streams);

}  // namespace dribble
