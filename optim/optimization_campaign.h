#pragma once
/// An optimisation campaign: every start (optimize.multistart) of every
/// material candidate (optimize.materials), each an independent
/// DesignProblem run (optimizer.h), shared out over processes and threads,
/// then combined per candidate. The same for any split: a start's outcome
/// depends on its candidate and start index only. The command line adds MPI
/// and the study store around it (cli/optimize_command.cpp); a library user
/// runs one with PlanCampaign and RunCampaign.
#include <atomic>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "optim/design_problem.h"
#include "optim/optimizer.h"

namespace dribble {

/// Starts, each with its candidate index; the start index is in the outcome.
using IndexedStarts = std::vector<std::pair<int, StartOutcome>>;

/// One start of one candidate, journalled as store run `store_run`
/// (StartRun(candidate, start, candidates)).
struct WorkItem {
  int candidate = 0, start = 0, store_run = 0;
};

/// This process's place among those sharing the campaign (MPI rank and
/// size); rank 0 of 1 alone.
struct ProcessShare {
  int rank = 0, size = 1;
};

/// How a campaign is shared out.
struct CampaignPlan {
  std::vector<std::string> materials;  ///< one per candidate
  int candidates = 0, starts = 0;
  /// A robust study with a single item (one candidate, one start) would
  /// leave every process but rank 0 idle: there the processes spread each
  /// design's robustness samples instead, and every one runs the one item
  /// in lock-step (the caller's evaluator and stop request must then be
  /// collective).
  bool spread_samples = false;
  std::vector<WorkItem> mine;  ///< this process's items
  /// The threads go to the items first; threads they cannot use (a single
  /// item, or Ipopt, which must run alone) go to each design's robustness
  /// samples instead.
  int item_threads = 1, sample_threads = 1;
};

/// The plan for `materials` (empty: `own_material` alone) times
/// NumStarts(optimizer) starts: item candidate * starts + start goes to
/// rank (that number % share.size), all of them when samples are spread.
CampaignPlan PlanCampaign(std::vector<std::string> materials, const std::string& own_material,
                          const OptimizerOptions& optimizer, bool robust, ProcessShare share,
                          int threads);

/// The problem of candidate `candidate`, journalled as store run
/// `store_run`, fresh (no evaluations yet). Called from the items' threads.
using CandidateProblemFactory = std::function<DesignProblem(int candidate, int store_run)>;

/// This process's items of `plan` on plan.item_threads threads, each with
/// its own problem and solver memory. An item that throws sets `failed`
/// (nullable), which the caller's stop request may read to stop the
/// others; the exception is rethrown.
IndexedStarts RunCampaignItems(const CampaignPlan& plan,
                               const CandidateProblemFactory& make_problem,
                               const OptimizerOptions& optimizer, double solver_rtol,
                               std::atomic<bool>* failed = nullptr);

/// Each candidate's starts combined (CombineStarts), in candidate order.
std::vector<OptimizationResult> CombineCandidates(const CampaignPlan& plan,
                                                  const CandidateProblemFactory& make_problem,
                                                  const OptimizerOptions& optimizer,
                                                  IndexedStarts done);

/// A whole campaign in this process: RunCampaignItems, then CombineCandidates.
std::vector<OptimizationResult> RunCampaign(const CampaignPlan& plan,
                                            const CandidateProblemFactory& make_problem,
                                            const OptimizerOptions& optimizer, double solver_rtol);

}  // namespace dribble
