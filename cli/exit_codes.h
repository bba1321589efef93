#pragma once
/// Process exit codes (the README's command table; docs/study_format.md,
/// Errors and exit code).
namespace dribble {
inline constexpr int kExitSuccess = 0;
inline constexpr int kExitComputationFailed = 1;  ///< the computation failed (reported)
inline constexpr int kExitBadInput = 2;           ///< the study or arguments are invalid
}  // namespace dribble
