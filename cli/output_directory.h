#pragma once
/// The pre-flight check of a command's output folder (`--out`): done before
/// any computation, so a folder that cannot take the results is bad input
/// (exit 2) rather than a `filesystem error` after minutes of work.
#include <ostream>
#include <string>

namespace dribble {

/// Checks that `dir` can take output files, creating nothing: a path that
/// is not valid UTF-8 (results record their paths as JSON text) is refused,
/// so is one that names something other than a folder; the folder, or the
/// nearest existing folder above it (where the command will create it), must
/// take a new file (a probe file is created and removed). On failure prints
/// "<option> <dir>: <reason>" to `err` and returns false.
bool CheckOutputDirectory(const std::string& option, const std::string& dir, std::ostream& err);

class ProcessGroup;

/// The same for `--out` of a command spread over `group`: rank 0 (the one
/// that writes the files) checks `dir`, when not empty, and every rank
/// learns the verdict, so all of them stop alike. Collective.
bool OutputDirectoryReady(const std::string& dir, const ProcessGroup& group, std::ostream& err);

}  // namespace dribble
