#pragma once
/// What a rank sends rank 0 at the end of a spread command, encoded exactly
/// (cli/byte_codec.h), so rank 0 writes the bytes a single process writes.
#include <string>
#include <utility>
#include <vector>

#include "model/analysis/parameter_sweep.h"
#include "optim/optimization_campaign.h"
#include "optim/optimizer.h"

namespace dribble {

/// The points of `share` that `options` (its rank) owns, with their grid
/// indices, and the share's progress (points done, interrupted).
std::string EncodeSweepShare(const SweepResult& share, const SweepOptions& options);
/// Puts a share's points into their slots of `merged` (sized for the whole
/// grid), adds its points done and carries its interruption over. Throws
/// std::runtime_error on a malformed message or an index outside the grid.
void MergeSweepShare(const std::string& bytes, SweepResult* merged);

/// A rank's campaign starts (optim/optimization_campaign.h); rank 0
/// combines each candidate's starts.
std::string EncodeStartOutcomes(const IndexedStarts& starts);
IndexedStarts DecodeStartOutcomes(const std::string& bytes);

/// Solved robustness samples, each with its sample index.
using IndexedSamples = std::vector<std::pair<int, DesignEvaluation>>;
std::string EncodeSamples(const IndexedSamples& samples);
IndexedSamples DecodeSamples(const std::string& bytes);

}  // namespace dribble
