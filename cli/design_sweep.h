#pragma once
/// A sweep that scores every grid point like an optimiser's evaluation
/// (sweep.evaluation.kind "closed_loop_trial"): the point's closed-loop
/// trial, or the robust aggregate over the section's robustness samples
/// (sensor-noise seeds), with every metric of optim/metric_table.h as a
/// column of sweep.csv. The paper's question, which finger stiffness the
/// blind controller needs at which noise, is one such sweep
/// (studies/closed_loop_stiffness_sweep.json).
#include <ostream>

#include "cli/study.h"
#include "cli/sweep_command.h"

namespace dribble {

/// Runs the grid of `sweep` (validated) on `sweep.threads` threads in this
/// process; writes sweep.csv and sweep_summary.json to options.out_dir.
/// Exit 0 when some point succeeded.
int RunDesignSweep(const SweepCommandOptions& options, const Study& study,
                   const SweepOptions& sweep, std::ostream& out, std::ostream& err);

}  // namespace dribble
