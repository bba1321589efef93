#pragma once
/// Reading the files a user names (a study, a trajectory CSV) with bounded
/// work: only regular files are read (a device such as /dev/zero, a FIFO or
/// a folder is refused before any byte is read, and opening never blocks),
/// and only up to a documented size limit, so that any input costs time and
/// memory linear in at most that many bytes.
#include <cstddef>
#include <string>

namespace dribble {

/// The largest study file read [bytes] (docs/study_format.md, Limits): a
/// study is a few kilobytes; 4 MiB leaves room for long notes.
inline constexpr std::size_t kMaxStudyFileBytes = std::size_t{4} << 20;

/// The largest trajectory CSV read [bytes]: 16 MiB holds about 100 000
/// samples of 7 columns, a minute and a half at 1 kHz.
inline constexpr std::size_t kMaxTrajectoryCsvBytes = std::size_t{16} << 20;

/// Reads the whole regular file at `path`, of at most `max_bytes` bytes,
/// into *text. On failure returns false and sets *error to the reason,
/// without the path: "cannot open (No such file or directory)", "not a
/// regular file (a character device)", "larger than the limit of 4194304
/// bytes (4 MiB)".
bool ReadInputFile(const std::string& path, std::size_t max_bytes, std::string* text,
                   std::string* error);

/// "4 MiB", "16 MiB", "512 KiB", "100 bytes": a limit for messages.
std::string FormatByteLimit(std::size_t bytes);

}  // namespace dribble
