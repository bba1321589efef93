// The optimisation machinery: a known analytic optimum through the same
// design space and back-ends, agreement of NLopt and Ipopt on the paper
// study, local optimality, resume from the study store, and infeasibility.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>

#include "model/physics/finger.h"
#include "model/physics/material.h"
#include "optim/design_problem.h"
#include "optim/optimization_campaign.h"
#include "optim/optimizer.h"
#include "optim/pareto_front.h"
#include "optim/robustness.h"
#include "optim/study_store.h"
#include "paper_optimisation.h"
#include "test_support.h"

namespace dribble {
namespace {

// min (x - 0.3)^2 + (y - 0.5)^2  s.t.  x + y <= 0.6  on [0, 1]^2, with x and y
// the strip's width and thickness: the optimum is the projection of
// (0.3, 0.5) onto the line, (0.2, 0.4), with the constraint active.
DesignProblem AnalyticProblem(StudyStore* store = nullptr) {
  DesignEvaluator evaluator = [](const ModelParams& p, const SectionState*) {
    DesignEvaluation e;
    const double x = p.finger.width, y = p.finger.thickness;
    e.metrics = {{"peak_power", (x - 0.3) * (x - 0.3) + (y - 0.5) * (y - 0.5)},
                 {"max_stress", x + y}};
    return e;
  };
  DesignSpace space({{"x", "model.finger.width", 0.0, 1.0, false, 0.9},
                     {"y", "model.finger.thickness", 0.0, 1.0, false, 0.1}},
                    ModelParams{});
  ObjectiveSpec spec;
  spec.terms = {{"peak_power", 1.0, 1.0, false}};
  MetricConstraint c;
  c.metric = "max_stress";
  c.upper = 0.6;
  spec.constraints = {c};
  return DesignProblem(ModelParams{}, evaluator, space, spec, {store});
}

TEST(Optimization, AnalyticOptimumIsFoundByEveryBackEndToOnePartPerMillion) {
  for (const char* backend : {"LN_COBYLA", "ipopt", "GN_DIRECT_L+LN_COBYLA"}) {
    DesignProblem problem = AnalyticProblem();
    OptimizerOptions options;
    options.backend = backend;
    options.max_evaluations = 2000;
    options.xtol_rel = 1e-10;
    options.ftol_rel = 1e-14;
    options.ipopt_tolerance = 1e-10;
    options.fd_step = 1e-6;  // analytic: truncation error only
    // The analytic problem's optimum (0.2, 0.4), f = 0.02, to 1e-6 (not derived).
    constexpr double kAnalyticOptimum = 1e-6;
    const OptimizationResult r = Optimize(problem, options, 1e-12);
    ASSERT_TRUE(r.feasible) << backend << ": " << r.message;
    EXPECT_NEAR(r.design[0], 0.2, kAnalyticOptimum) << backend;
    EXPECT_NEAR(r.design[1], 0.4, kAnalyticOptimum) << backend;
    EXPECT_NEAR(r.objective, 0.02, kAnalyticOptimum) << backend;
    ASSERT_EQ(r.constraints.size(), 1u);
    EXPECT_TRUE(r.constraints[0].active) << backend;
  }
}

TEST(Optimization, NloptAndIpoptReachTheSameOptimumOnThePaperStudy) {
  const testing::PaperOptimisation paper;
  OptimizerOptions cobyla;
  cobyla.xtol_rel = 1e-5;
  DesignProblem p1 = paper.Problem();
  const OptimizationResult a = Optimize(p1, cobyla, paper.settings.solver.rtol);
  OptimizerOptions ipopt;
  ipopt.backend = "ipopt";
  DesignProblem p2 = paper.Problem();
  const OptimizationResult b = Optimize(p2, ipopt, paper.settings.solver.rtol);
  ASSERT_TRUE(a.feasible) << a.message;
  ASSERT_TRUE(b.feasible) << b.message;
  // K = 3 E I / a^3 is all the dynamics see, so the optimum is a ridge of
  // (b, h) with equal I = b h^3 / 12: compare the objective and the identified
  // quantities (I and a), not b and h. The metrics carry the integrator's
  // noise (rtol 1e-8 on peaks and contact times): 1e-5 relative on f.
  // 1e3 rtol (the study's 1e-8) relative on f; I and a as identified by two
  // optimisers (bounds, not derived).
  constexpr double kObjectiveAgreement = 1e3 * testing::kStudyRtol;
  constexpr double kIdentifiedAreaMoment = 2e-3, kIdentifiedContactPosition_m = 1e-4;
  EXPECT_NEAR(a.objective, b.objective, kObjectiveAgreement * std::abs(a.objective));
  const double ia = StripAreaMoment(a.design[0], a.design[1]);
  const double ib = StripAreaMoment(b.design[0], b.design[1]);
  EXPECT_NEAR(ia, ib, kIdentifiedAreaMoment * ia);
  EXPECT_NEAR(a.design[2], b.design[2], kIdentifiedContactPosition_m);
}

TEST(Optimization, PaperOptimumIsNotImprovedByFeasibleOnePercentPerturbations) {
  const testing::PaperOptimisation paper;
  DesignProblem problem = paper.Problem();
  OptimizerOptions options;
  options.xtol_rel = 1e-6;
  const OptimizationResult r = Optimize(problem, options, paper.settings.solver.rtol);
  ASSERT_TRUE(r.feasible) << r.message;
  for (int i = 0; i < 3; ++i) {
    for (double sign : {-1.0, 1.0}) {
      std::vector<double> x = r.design;
      x[i] *= 1.0 + 0.01 * sign;
      const DesignVariable& v = paper.variables[i];
      if (x[i] < v.lower || x[i] > v.upper) continue;
      const ProblemEvaluation& e = problem.Evaluate(problem.space().ToScaled(x));
      if (!e.feasible) continue;
      // Allow the metrics' noise floor (1e-6 relative) below the optimum.
      EXPECT_GE(e.objective, r.objective - 1e-6 * std::abs(r.objective))
          << paper.variables[i].name << (sign > 0 ? " +1%" : " -1%");
    }
  }
}

std::string TempStore(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("dribble_opt_" + name + ".sqlite");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
  return path.string();
}

TEST(Optimization, ResumedRunRepeatsTheSequenceWithoutRecomputing) {
  const testing::PaperOptimisation paper;
  OptimizerOptions options;
  options.max_evaluations = 60;
  // Uninterrupted reference.
  DesignProblem reference = paper.Problem();
  const OptimizationResult full = Optimize(reference, options, paper.settings.solver.rtol);
  // Interrupted after 25 evaluations, then resumed on the same store.
  const std::string path = TempStore("resume");
  {
    StudyStore store(path, "hash-paper", "{}", "test");
    DesignProblem first = paper.Problem(&store);
    OptimizerOptions stop = options;
    stop.max_evaluations = 25;
    Optimize(first, stop, paper.settings.solver.rtol);
    EXPECT_EQ(store.Count(), 25);
  }
  StudyStore store(path, "hash-paper", "{}", "test");
  DesignProblem resumed = paper.Problem(&store);
  const OptimizationResult second = Optimize(resumed, options, paper.settings.solver.rtol);
  EXPECT_EQ(second.replayed, 25);
  EXPECT_EQ(store.Count(), full.evaluations);
  ASSERT_EQ(resumed.history().size(), reference.history().size());
  for (std::size_t k = 0; k < reference.history().size(); ++k) {
    EXPECT_EQ(resumed.history()[k].design, reference.history()[k].design) << "evaluation " << k;
    EXPECT_EQ(resumed.history()[k].replayed, k < 25) << "evaluation " << k;
  }
  EXPECT_EQ(second.design, full.design);
  EXPECT_EQ(second.objective, full.objective);
  // A store written for another study is refused.
  EXPECT_THROW(StudyStore(path, "another-study", "{}", "test"), StoreMismatch);
}

// Every start is its own run: a chain's second stage starts from the start's
// own first stage, so the starts can run on any number of threads and the
// result is the best of the starts run one by one.
TEST(Optimization, MultistartChainOnThreeThreadsIsTheBestOfItsIndependentStarts) {
  OptimizerOptions options;
  // A small budget leaves the local chain short of the optimum, where each
  // start has got to on its own.
  options.backend = "LN_SBPLX+LN_COBYLA";
  options.max_evaluations = 16;
  options.multistart = 3;
  options.seed = 5;
  std::vector<StartOutcome> alone;
  for (int s = 0; s < NumStarts(options); ++s) {
    DesignProblem problem = AnalyticProblem();
    alone.push_back(RunStart(problem, options, 1e-12, s));
  }
  DesignProblem serial_problem = AnalyticProblem(), parallel_problem = AnalyticProblem();
  const OptimizationResult serial = Optimize(serial_problem, options, 1e-12, 1);
  const OptimizationResult parallel = Optimize(parallel_problem, options, 1e-12, 3);
  long evaluations = 0;
  const StartOutcome* best = &alone[0];
  for (const StartOutcome& o : alone) {
    evaluations += o.evaluations;
    ASSERT_TRUE(o.has_best);
    const bool better = o.best.feasible != best->best.feasible
                            ? o.best.feasible
                            : (o.best.feasible ? o.best.objective < best->best.objective
                                               : o.best.max_violation < best->best.max_violation);
    if (better) best = &o;
  }
  // The random starts end at different points of the chain (else the test
  // would not tell a shared chain from independent ones).
  EXPECT_NE(alone[1].best.design, alone[2].best.design);
  for (const OptimizationResult* r : {&serial, &parallel}) {
    EXPECT_EQ(r->evaluations, evaluations);
    EXPECT_EQ(r->design, best->best.design);
    EXPECT_EQ(r->objective, best->best.objective);
    EXPECT_EQ(r->termination, serial.termination);
  }
  // Start 0 ran on the problem itself, the same sequence as alone.
  ASSERT_EQ(parallel_problem.history().size(), static_cast<std::size_t>(alone[0].evaluations));
  EXPECT_EQ(parallel_problem.history().back().design, serial_problem.history().back().design);
}

// COBYLA from the initial design and two seeded random starts.
OptimizerOptions ThreeStarts(int max_evaluations) {
  OptimizerOptions options;
  options.max_evaluations = max_evaluations;
  options.multistart = 2;
  options.seed = 3;
  return options;
}

TEST(Optimization, MultistartOnTwoThreadsGivesTheOneThreadResultBitForBit) {
  const testing::PaperOptimisation paper;
  const OptimizerOptions options = ThreeStarts(20);
  DesignProblem p1 = paper.Problem(), p2 = paper.Problem();
  const OptimizationResult one = Optimize(p1, options, paper.settings.solver.rtol, 1);
  const OptimizationResult two = Optimize(p2, options, paper.settings.solver.rtol, 2);
  ASSERT_GT(one.evaluations, 40);  // every start ran (3 starts of up to 20)
  EXPECT_EQ(two.evaluations, one.evaluations);
  EXPECT_EQ(two.failed, one.failed);
  EXPECT_EQ(two.design, one.design);
  EXPECT_EQ(two.objective, one.objective);
  EXPECT_EQ(two.feasible, one.feasible);
  EXPECT_EQ(two.termination, one.termination);
  EXPECT_EQ(two.evaluation.metrics, one.evaluation.metrics);
}

TEST(Optimization, ResumedMultistartRunReplaysEachStoredEvaluationOnceAndEndsAlike) {
  const testing::PaperOptimisation paper;
  const OptimizerOptions options = ThreeStarts(15);
  DesignProblem reference = paper.Problem();
  const OptimizationResult full = Optimize(reference, options, paper.settings.solver.rtol, 1);
  const std::string path = TempStore("resume_multistart");
  long stored = 0;
  {
    // Stopped (as by Ctrl-C) after 20 evaluations, two starts running at once.
    StudyStore store(path, "hash-paper", "{}", "test");
    DesignProblem first = paper.Problem(&store);
    std::atomic<long> done{0};
    first.on_evaluation = [&done](const DesignProblem&, const ProblemEvaluation&) { ++done; };
    first.stop_requested = [&done] { return done >= 20; };
    const OptimizationResult stopped = Optimize(first, options, paper.settings.solver.rtol, 2);
    EXPECT_TRUE(stopped.interrupted);
    stored = store.Count();
    EXPECT_GE(stored, 20);
    EXPECT_LT(stored, full.evaluations);
  }
  StudyStore store(path, "hash-paper", "{}", "test");
  DesignProblem resumed = paper.Problem(&store);
  const OptimizationResult second = Optimize(resumed, options, paper.settings.solver.rtol, 2);
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(second.replayed, stored);  // each stored evaluation replayed, none recomputed
  EXPECT_EQ(second.evaluations, full.evaluations);
  EXPECT_EQ(store.Count(), full.evaluations);  // and none stored twice
  EXPECT_EQ(second.design, full.design);
  EXPECT_EQ(second.objective, full.objective);
  // Start s is store run s (StartRun with one candidate), sequences from 0.
  std::vector<EvaluationRecord> start2 = store.Evaluations(2);
  ASSERT_FALSE(start2.empty());
  EXPECT_EQ(start2.front().sequence, 0);
}

TEST(Optimization, AStoreHoldingMoreEvaluationsOfARunThanTheRunMakesIsRefused) {
  const std::string path = TempStore("longer_run");
  StudyStore store(path, "hash-analytic", "{}", "test");
  OptimizerOptions options;
  options.max_evaluations = 30;
  options.xtol_rel = 1e-14;
  DesignProblem longer = AnalyticProblem(&store);
  const long stored = Optimize(longer, options, 1e-12).evaluations;
  ASSERT_GT(stored, 20);
  // Such a store is what an older dribble wrote for a multistart study (its
  // starts counted on in one run): the shorter run must not leave it mixed.
  options.max_evaluations = 20;
  DesignProblem shorter = AnalyticProblem(&store);
  try {
    Optimize(shorter, options, 1e-12);
    ADD_FAILURE() << "the longer journal was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("more evaluations of run 0"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(store.Count(), stored);
}

TEST(Optimization, InfeasibleBoundsEndWithTheViolatedConstraintsNamed) {
  testing::PaperOptimisation paper;
  paper.spec.constraints.front().lower = 50.0;  // safety factor 50: no strip is that safe
  DesignProblem problem = paper.Problem();
  OptimizerOptions options;
  options.max_evaluations = 40;
  const OptimizationResult r = Optimize(problem, options, paper.settings.solver.rtol);
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.termination, Termination::kInfeasible);
  EXPECT_NE(r.message.find("stress_safety_factor >= 50"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace dribble

namespace dribble {
namespace {

// min f1 = x^2 and f2 = (x - 1)^2 on x in [0, 1]: every x is Pareto-optimal
// and the front is sqrt(f1) + sqrt(f2) = 1.
TEST(Optimization, EpsilonConstraintFrontOfTwoParabolasLiesOnTheKnownCurve) {
  DesignEvaluator evaluator = [](const ModelParams& p, const SectionState*) {
    DesignEvaluation e;
    const double x = p.finger.width;
    e.metrics = {{"peak_power", x * x}, {"max_stress", (x - 1) * (x - 1)}};
    return e;
  };
  ProblemFactory factory = [&](const ObjectiveSpec& spec, int run) {
    DesignSpace space({{"x", "model.finger.width", 0.0, 1.0, false, 0.5}}, ModelParams{});
    return DesignProblem(ModelParams{}, evaluator, space, spec, {nullptr, run});
  };
  ParetoOptions options;
  options.metrics = {{"peak_power", false, 1.0}, {"max_stress", false, 1.0}};
  options.levels = 6;
  OptimizerOptions optimizer;
  optimizer.max_evaluations = 500;
  optimizer.xtol_rel = 1e-10;
  const ParetoFront front = ComputeParetoFront(factory, ObjectiveSpec{}, options, optimizer, 1e-12);
  int kept = 0;
  for (const ParetoPoint& p : front.points) {
    if (p.dominated) continue;
    ++kept;
    constexpr double kCobylaFront = 1e-5;  // ~1e-6 (below), with 10x margin
    // COBYLA's constraint tolerance and xtol leave ~1e-6 on the curve.
    EXPECT_NEAR(std::sqrt(p.values[0]) + std::sqrt(p.values[1]), 1.0, kCobylaFront)
        << "x = " << p.design[0];
  }
  EXPECT_GE(kept, options.levels);  // the two anchors plus levels - 1 interior points
}

}  // namespace
}  // namespace dribble

namespace dribble {
namespace {

TEST(Robustness, ZeroSpreadReproducesTheNominalMetricsExactly) {
  const ModelParams p = testing::PaperModel(1);
  const EvaluationSettings settings;
  RobustnessOptions options;
  options.spreads = {{"model.finger.youngs_modulus", 0.0}};
  options.samples = 3;
  const RobustnessReport r =
      EvaluateRobustness(p, OrbitSampleEvaluator(testing::PaperInitialState(), settings), options);
  const DesignEvaluation nominal = EvaluateDesign(p, testing::PaperInitialState(), settings);
  ASSERT_TRUE(r.aggregate.ok());
  for (const auto& [name, value] : nominal.metrics) {
    EXPECT_EQ(r.aggregate.Metric(name), value) << name;
  }
}

// Finger stiffness +-20 %, ball mass +-5 %.
RobustnessOptions StiffnessAndBallSpread(int samples, double quantile) {
  RobustnessOptions options;
  options.spreads = {{"model.finger.youngs_modulus", 0.2}, {"model.ball.mass", 0.05}};
  options.samples = samples;
  options.quantile = quantile;
  return options;
}

TEST(Robustness, SamplesOnTwoAndThreeThreadsAreBitIdenticalToOneThread) {
  const ModelParams p = testing::PaperModel(1);
  const EvaluationSettings settings;
  // Quantile 0.75: interpolated between two samples.
  const RobustnessOptions options = StiffnessAndBallSpread(5, 0.75);
  const RobustnessReport one = EvaluateRobustness(
      p, OrbitSampleEvaluator(testing::PaperInitialState(), settings), options, 1);
  ASSERT_TRUE(one.aggregate.ok()) << one.aggregate.message;
  EXPECT_NE(one.samples[0].Metric("peak_power"), one.samples[1].Metric("peak_power"));
  for (int threads : {2, 3}) {
    const RobustnessReport many = EvaluateRobustness(
        p, OrbitSampleEvaluator(testing::PaperInitialState(), settings), options, threads);
    ASSERT_EQ(many.samples.size(), one.samples.size());
    // Sample k in slot k, whichever thread solved it.
    for (std::size_t k = 0; k < one.samples.size(); ++k) {
      EXPECT_EQ(many.samples[k].metrics, one.samples[k].metrics) << threads << " threads, " << k;
    }
    EXPECT_EQ(many.aggregate.metrics, one.aggregate.metrics) << threads << " threads";
    EXPECT_EQ(many.failed, one.failed);
  }
}

TEST(Robustness, WorstCaseUnderAStiffnessSpreadBoundsEverySampleAndRepeatsWithTheSeed) {
  const ModelParams p = testing::PaperModel(1);
  const EvaluationSettings settings;
  const RobustnessOptions options = StiffnessAndBallSpread(8, 1.0);
  const RobustnessReport a =
      EvaluateRobustness(p, OrbitSampleEvaluator(testing::PaperInitialState(), settings), options);
  const RobustnessReport b =
      EvaluateRobustness(p, OrbitSampleEvaluator(testing::PaperInitialState(), settings), options);
  ASSERT_TRUE(a.aggregate.ok()) << a.aggregate.message;
  ASSERT_EQ(a.samples.size(), 8u);
  double max_rho = 0, min_sf = 1e9, max_power = 0;
  for (const auto& s : a.samples) {
    ASSERT_TRUE(s.ok());
    max_rho = std::max(max_rho, s.Metric("spectral_radius"));
    min_sf = std::min(min_sf, s.Metric("stress_safety_factor"));
    max_power = std::max(max_power, s.Metric("peak_power"));
  }
  // Worst case = the adverse extreme of the samples, metric by metric.
  EXPECT_EQ(a.aggregate.Metric("spectral_radius"), max_rho);
  EXPECT_EQ(a.aggregate.Metric("stress_safety_factor"), min_sf);
  EXPECT_EQ(a.aggregate.Metric("peak_power"), max_power);
  // The samples differ (the spread acts) and the seed makes them repeat.
  EXPECT_NE(a.samples[0].Metric("peak_power"), a.samples[1].Metric("peak_power"));
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k].Metric("peak_power"), b.samples[k].Metric("peak_power"));
  }
}

}  // namespace
}  // namespace dribble

namespace dribble {
namespace {

// A campaign over two catalogue materials with two starts each, on
// f(x) = (x - rho / 10^4)^2, x in [0, 1]: each candidate's optimum is its
// density over 10^4 (C75S 0.785, Ti6Al4V 0.443), a closed form.
struct TwoMaterialCampaign {
  OptimizerOptions optimizer;
  CandidateProblemFactory factory;
  std::vector<std::string> materials = {"C75S", "Ti6Al4V"};
  TwoMaterialCampaign(const TwoMaterialCampaign&) = delete;  // the factory keeps `this`
  TwoMaterialCampaign() {
    optimizer.multistart = 1;
    optimizer.max_evaluations = 200;
    optimizer.xtol_rel = 1e-8;
    factory = [this](int candidate, int store_run) {
      ModelParams base;
      base.finger.material = *FindMaterial(materials[static_cast<std::size_t>(candidate)]);
      DesignEvaluator evaluator = [](const ModelParams& p, const SectionState*) {
        DesignEvaluation e;
        const double d = p.finger.width - p.finger.material.density * 1e-4;
        e.metrics = {{"peak_power", d * d}};
        return e;
      };
      ObjectiveSpec spec;
      spec.terms = {{"peak_power", 1.0, 1.0, false}};
      DesignSpace space({{"x", "model.finger.width", 0.0, 1.0, false, 0.5}}, base);
      return DesignProblem(base, evaluator, space, spec, {nullptr, store_run});
    };
  }
  CampaignPlan Plan(ProcessShare share, int threads) const {
    return PlanCampaign(materials, "", optimizer, false, share, threads);
  }
};

void ExpectSameResults(const std::vector<OptimizationResult>& a,
                       const std::vector<OptimizationResult>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].design, b[k].design) << "candidate " << k;
    EXPECT_EQ(a[k].objective, b[k].objective) << "candidate " << k;
    EXPECT_EQ(a[k].evaluations, b[k].evaluations) << "candidate " << k;
  }
}

TEST(OptimizationCampaign, EachCandidateFindsItsOwnOptimumOnAnyThreadCount) {
  const TwoMaterialCampaign c;
  const CampaignPlan plan = c.Plan({0, 1}, 1);
  ASSERT_EQ(plan.mine.size(), 4u);  // 2 candidates x (1 + multistart) starts
  const std::vector<OptimizationResult> one = RunCampaign(plan, c.factory, c.optimizer, 1e-12);
  ASSERT_EQ(one.size(), 2u);
  for (std::size_t k = 0; k < one.size(); ++k) {
    const double optimum = FindMaterial(c.materials[k])->density * 1e-4;
    // COBYLA stops at xtol_rel 1e-8 of the scaled design; 1e-6 leaves 100x.
    EXPECT_NEAR(one[k].design.at(0), optimum, 1e-6) << c.materials[k];
    EXPECT_GT(one[k].evaluations, 4) << "both starts searched";
  }
  ExpectSameResults(one, RunCampaign(c.Plan({0, 1}, 2), c.factory, c.optimizer, 1e-12));
}

TEST(OptimizationCampaign, TwoProcessesSharingTheItemsCombineToTheSingleProcessResult) {
  const TwoMaterialCampaign c;
  const CampaignPlan rank0 = c.Plan({0, 2}, 1), rank1 = c.Plan({1, 2}, 1);
  EXPECT_EQ(rank0.mine.size() + rank1.mine.size(), 4u);
  IndexedStarts done = RunCampaignItems(rank0, c.factory, c.optimizer, 1e-12);
  for (auto& entry : RunCampaignItems(rank1, c.factory, c.optimizer, 1e-12)) {
    done.push_back(std::move(entry));
  }
  ExpectSameResults(CombineCandidates(rank0, c.factory, c.optimizer, std::move(done)),
                    RunCampaign(c.Plan({0, 1}, 1), c.factory, c.optimizer, 1e-12));
}

// The result's external name: the termination's own, except a back-end
// that stopped short names itself (what optimization_result.json records).
TEST(OptimizationResult, ItsTerminationIsNamedByItsTableOrByTheBackEndThatStopped) {
  OptimizationResult r;
  r.backend_status = "roundoff_limited";
  for (const auto& entry : kTerminationNames) {
    r.termination = entry.value;
    EXPECT_EQ(r.TerminationName(),
              entry.value == Termination::kStopped ? "roundoff_limited" : entry.name);
  }
}

}  // namespace
}  // namespace dribble
