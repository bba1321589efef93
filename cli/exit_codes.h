#pragma once
/// Process exit codes (DESIGN.md, Command line).
namespace dribble {
inline constexpr int kExitSuccess = 0;
inline constexpr int kExitComputationFailed = 1;  ///< the computation failed (reported)
inline constexpr int kExitBadInput = 2;           ///< the study or arguments are invalid
}  // namespace dribble
