#pragma once
/// Writing result files so that a user never loses one: the new content goes
/// to a temporary file in the same folder, is flushed to the disk (fsync),
/// and only then renamed over the old file, in one step. A full disk, a
/// file-size limit or a failed write leaves the old file as it was (or no
/// file), never a truncated one, and no temporary file behind.
#include <string>

namespace dribble {

/// Writes `text` to `path` atomically (see above). The temporary file is
/// `<path>.tmp-<pid>-<n>`, created with the permissions a plain new file
/// gets (0666 less the umask). The folder must exist. Throws
/// std::runtime_error naming `path` and the reason ("cannot write
/// out/summary.json: File too large") after removing the temporary file.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace dribble
