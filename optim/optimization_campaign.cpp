#include "optim/optimization_campaign.h"

#include <algorithm>

#include "optim/parallel_for.h"

namespace dribble {

namespace {

std::vector<WorkItem> AssignWorkItems(int candidates, int starts, ProcessShare share,
                                      bool every_item) {
  std::vector<WorkItem> mine;
  for (int c = 0; c < candidates; ++c) {
    for (int s = 0; s < starts; ++s) {
      if (!every_item && (c * starts + s) % share.size != share.rank) continue;
      mine.push_back({c, s, StartRun(c, s, candidates)});
    }
  }
  return mine;
}

}  // namespace

CampaignPlan PlanCampaign(std::vector<std::string> materials, const std::string& own_material,
                          const OptimizerOptions& optimizer, bool robust, ProcessShare share,
                          int threads) {
  CampaignPlan plan;
  plan.materials = std::move(materials);
  if (plan.materials.empty()) plan.materials.push_back(own_material);
  plan.candidates = static_cast<int>(plan.materials.size());
  plan.starts = NumStarts(optimizer);
  plan.spread_samples = share.size > 1 && robust && plan.candidates * plan.starts == 1;
  plan.mine = AssignWorkItems(plan.candidates, plan.starts, share, plan.spread_samples);
  const int items = static_cast<int>(plan.mine.size());
  plan.item_threads = UsesIpopt(optimizer) ? 1 : std::max(1, std::min(threads, items));
  plan.sample_threads = std::max(1, threads / plan.item_threads);
  return plan;
}

IndexedStarts RunCampaignItems(const CampaignPlan& plan,
                               const CandidateProblemFactory& make_problem,
                               const OptimizerOptions& optimizer, double solver_rtol,
                               std::atomic<bool>* failed) {
  IndexedStarts done(plan.mine.size());
  ParallelFor(
      static_cast<int>(plan.mine.size()), plan.item_threads,
      [&](int k) {
        const WorkItem& item = plan.mine[static_cast<std::size_t>(k)];
        DesignProblem problem = make_problem(item.candidate, item.store_run);
        done[static_cast<std::size_t>(k)] = {item.candidate,
                                             RunStart(problem, optimizer, solver_rtol, item.start)};
      },
      failed);
  return done;
}

std::vector<OptimizationResult> CombineCandidates(const CampaignPlan& plan,
                                                  const CandidateProblemFactory& make_problem,
                                                  const OptimizerOptions& optimizer,
                                                  IndexedStarts done) {
  std::vector<std::vector<StartOutcome>> by_candidate(plan.materials.size());
  for (auto& [candidate, outcome] : done) {
    by_candidate.at(static_cast<std::size_t>(candidate)).push_back(std::move(outcome));
  }
  std::vector<OptimizationResult> runs;
  for (int k = 0; k < plan.candidates; ++k) {
    runs.push_back(CombineStarts(make_problem(k, k), optimizer,
                                 std::move(by_candidate[static_cast<std::size_t>(k)])));
  }
  return runs;
}

std::vector<OptimizationResult> RunCampaign(const CampaignPlan& plan,
                                            const CandidateProblemFactory& make_problem,
                                            const OptimizerOptions& optimizer, double solver_rtol) {
  return CombineCandidates(plan, make_problem, optimizer,
                           RunCampaignItems(plan, make_problem, optimizer, solver_rtol));
}

}  // namespace dribble
