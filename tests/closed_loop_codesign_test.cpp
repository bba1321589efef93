// The co-design machinery: closed-loop metrics against values computed here
// from controller.csv, the sensor-noise robustness aggregate, and the
// shipped co-design study's journal and resume.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/optimize_command.h"
#include "cli/simulate_command.h"
#include "cli/study.h"
#include "cli/study_evaluation.h"
#include "closed_loop_support.h"
#include "optim/robustness.h"
#include "optim/study_store.h"
#include "tolerances.h"

namespace dribble {
namespace {

using testing::LoadShippedStudy;

std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("dribble_codesign_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// controller.csv as columns by header name.
std::map<std::string, std::vector<double>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) names.push_back(cell);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::size_t k = 0;
    for (std::string cell; std::getline(row, cell, ',') && k < names.size(); ++k) {
      columns[names[k]].push_back(std::stod(cell));
    }
  }
  return columns;
}

// The closed-loop metrics from the controller log alone, written apart from
// model/control/closed_loop_metrics.cpp: per cycle c (samples with
// floor((t - t0)/T) = c) the lateral error at its first sample, the largest
// and last |estimate - true|, the largest true normal force -F_x.
struct CsvCycles {
  std::vector<double> lateral_start, observer_max, observer_end, peak_force;
};

CsvCycles CyclesFromCsv(const std::map<std::string, std::vector<double>>& c, double period,
                        const Eigen::Vector2d& setpoint) {
  CsvCycles out;
  const std::vector<double>& t = c.at("time_s");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const std::size_t cycle = static_cast<std::size_t>(std::floor((t[i] - t[0]) / period + 1e-6));
    const Eigen::Vector3d truth(c.at("true_ball_x_m")[i], c.at("true_ball_y_m")[i],
                                c.at("true_ball_z_m")[i]);
    const Eigen::Vector3d estimate(c.at("est_ball_x_m")[i], c.at("est_ball_y_m")[i],
                                   c.at("est_ball_z_m")[i]);
    const double error = (estimate - truth).norm();
    if (cycle == out.lateral_start.size()) {
      out.lateral_start.push_back((truth.head<2>() - setpoint).norm());
      out.observer_max.push_back(0.0);
      out.peak_force.push_back(0.0);
      out.observer_end.push_back(0.0);
    }
    out.observer_max[cycle] = std::max(out.observer_max[cycle], error);
    out.observer_end[cycle] = error;
    out.peak_force[cycle] = std::max(out.peak_force[cycle], -c.at("true_force_x_N")[i]);
  }
  return out;
}

// The rate by a least-squares solve of [1 k] [a b]^T = ln e_k (Eigen's QR),
// over the cycles before the error first reaches twice its steady level
// (and at least the first two).
double FittedRate(const std::vector<double>& e, double steady) {
  int n = 0;
  while (n < static_cast<int>(e.size()) && e[static_cast<std::size_t>(n)] > 2.0 * steady) ++n;
  n = std::max(n, 2);
  Eigen::MatrixXd a(n, 2);
  Eigen::VectorXd y(n);
  for (int k = 0; k < n; ++k) {
    a(k, 0) = 1.0;
    a(k, 1) = k;
    y(k) = std::log(e[static_cast<std::size_t>(k)]);
  }
  return std::exp(a.colPivHouseholderQr().solve(y)(1));
}

void ExpectMetricsMatchTheControllerLog(const std::string& name) {
  SCOPED_TRACE(name);
  const Study study = LoadShippedStudy(name);
  const std::string dir = TempDir(name.substr(0, name.size() - 5));
  SimulateOptions sim;
  sim.study_path = testing::SourceDir() + "/studies/" + name;
  sim.out_dir = dir;
  std::ostringstream out, err;
  ASSERT_EQ(RunSimulate(sim, out, err), kExitSuccess) << err.str();
  std::ifstream summary_file(dir + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  const int cycles = summary["periods_completed"].get<int>();
  const CsvCycles log =
      CyclesFromCsv(ReadCsv(dir + "/controller.csv"), summary["period"].get<double>(),
                    study.model.controller.setpoint);
  ASSERT_GE(log.lateral_start.size(), static_cast<std::size_t>(cycles));

  DesignScoring scoring;
  scoring.kind = EvaluationKind::kClosedLoopTrial;
  scoring.cycles = cycles;
  const DesignEvaluation e = EvaluateStudyDesign(study, scoring, {}, study.model);
  ASSERT_TRUE(e.ok()) << e.message;
  // The same run: the CSV's 17 significant digits carry every double
  // exactly, so the only difference is the last bit of a log/exp.
  const double round_off = testing::kRelativeRoundOff;
  std::vector<double> e_k(
      log.lateral_start.begin(),
      log.lateral_start.begin() + std::min<std::size_t>(cycles + 1, log.lateral_start.size()));
  const std::size_t window = std::max(1, cycles / 4);
  double steady = 0.0;
  for (std::size_t k = e_k.size() - window; k < e_k.size(); ++k) steady = std::max(steady, e_k[k]);
  EXPECT_NEAR(e.Metric("steady_lateral_error"), steady, round_off * steady);
  const double rate = FittedRate(e_k, steady);
  // Normal equations (the code) against QR (here) on an ill-conditioned
  // k-ln e fit of <= 20 points: cond ~ 1e3, so ~1e-13 relative in the slope;
  // exp() keeps that; 1e-9 leaves four orders of margin.
  const double fit_tolerance = 1e-9;
  EXPECT_NEAR(e.Metric("lateral_convergence_rate"), rate, fit_tolerance * rate);
  double observer_max = 0, observer_end = 0, peak = 0;
  for (int k = 0; k < cycles; ++k) {
    peak = std::max(peak, log.peak_force[static_cast<std::size_t>(k)]);
    if (k == 0 && cycles > 1) continue;
    observer_max = std::max(observer_max, log.observer_max[static_cast<std::size_t>(k)]);
    observer_end = std::max(observer_end, log.observer_end[static_cast<std::size_t>(k)]);
  }
  EXPECT_NEAR(e.Metric("observer_max_error"), observer_max, round_off * observer_max);
  EXPECT_NEAR(e.Metric("observer_end_error"), observer_end, round_off * observer_end);
  EXPECT_NEAR(e.Metric("peak_finger_force"), peak, round_off * peak);
  EXPECT_EQ(e.Metric("ball_lost"), 0.0);
  // Cycles to 1 mm: the last crossing of 1 mm, interpolated on ln e.
  std::size_t last_above = 0;
  for (std::size_t k = 0; k < e_k.size(); ++k) {
    if (e_k[k] >= kConvergedLateralError) last_above = k;
  }
  ASSERT_LT(last_above + 1, e_k.size()) << "the shipped study converges below 1 mm";
  const double x =
      std::log(e_k[last_above] / 1e-3) / std::log(e_k[last_above] / e_k[last_above + 1]);
  // Two logs and a division of values read exactly: round-off only (the
  // same fit_tolerance of margin).
  EXPECT_NEAR(e.Metric("cycles_to_1mm"), static_cast<double>(last_above) + x,
              fit_tolerance * static_cast<double>(last_above + 1));
  EXPECT_GT(x, 0.0);
  EXPECT_LE(x, 1.0);
}

TEST(ClosedLoopMetrics, MatchTheControllerLogOfTheGentleSixDofStudy) {
  ExpectMetricsMatchTheControllerLog("paper_6dof_closed_loop_gentle.json");
}

TEST(ClosedLoopMetrics, MatchTheControllerLogOfTheThreeDofStudy) {
  ExpectMetricsMatchTheControllerLog("paper_3dof_closed_loop.json");
}

// The gentle study at half the 3-DoF noise test's levels (0.05 N, 2.5 mN m),
// 12 cycles: noise seed 4 loses the ball in cycle 5 and seed 1 keeps it
// (measured with dribble simulate; the study's notes report the loss at
// this level for seed 7 in cycle 9).
DesignEvaluation GentleTrialWithNoiseSeed(std::uint64_t seed) {
  Study study = LoadShippedStudy("paper_6dof_closed_loop_gentle.json");
  WristSensorParams& sensor = study.model.controller.sensor;
  sensor.force_noise = 0.05;
  sensor.torque_noise = 0.0025;
  sensor.seed = seed;
  ClosedLoopTrialSettings trial{study.solver, study.simulate};
  trial.simulate.periods = 12;
  return EvaluateClosedLoopDesign(study.model, study.initial_state, trial);
}

TEST(NoiseRobustness, OneSeedLostAndOneKeptGiveABallLostFractionOfOneHalf) {
  const DesignEvaluation lost = GentleTrialWithNoiseSeed(4);
  const DesignEvaluation kept = GentleTrialWithNoiseSeed(1);
  ASSERT_TRUE(lost.ok()) << lost.message;
  ASSERT_TRUE(kept.ok()) << kept.message;
  EXPECT_EQ(lost.Metric("ball_lost"), 1.0);
  EXPECT_EQ(kept.Metric("ball_lost"), 0.0);
  // A lost run has no steady state: the metric is absent, not made up.
  EXPECT_TRUE(std::isnan(lost.Metric("steady_lateral_error")));
  EXPECT_TRUE(std::isfinite(kept.Metric("steady_lateral_error")));
  RobustnessOptions options;
  options.samples = 2;
  options.quantile = 1.0;
  const RobustnessReport r = AggregateRobustness({lost, kept}, options);
  ASSERT_TRUE(r.aggregate.ok()) << r.aggregate.message;
  EXPECT_EQ(r.aggregate.Metric("ball_lost_fraction"), 0.5);
  // The worst case of a steady metric is the lost seed's: no finite value.
  EXPECT_TRUE(std::isnan(r.aggregate.Metric("steady_lateral_error")));
  EXPECT_EQ(r.aggregate.Metric("peak_finger_force"),
            std::max(lost.Metric("peak_finger_force"), kept.Metric("peak_finger_force")));
  // The median (quantile 0.5) of two: halfway between the kept value and
  // the lost seed's infinity, the adverse one.
  options.quantile = 0.5;
  EXPECT_TRUE(std::isnan(
      AggregateRobustness({lost, kept}, options).aggregate.Metric("steady_lateral_error")));
  // The kept seed ends above 1 mm in these 12 cycles: it has no
  // cycles_to_1mm, which counts as the worst value too.
  EXPECT_TRUE(std::isnan(kept.Metric("cycles_to_1mm")));
  EXPECT_TRUE(
      std::isnan(AggregateRobustness({kept, kept}, options).aggregate.Metric("cycles_to_1mm")));
}

TEST(NoiseRobustness, SamplesDrawTheirOwnSeedAtTheGivenLevels) {
  const Study study = LoadShippedStudy("paper_6dof_closed_loop_gentle.json");
  RobustnessOptions options;
  options.samples = 5;
  options.sensor_noise.enabled = true;
  options.sensor_noise.force = 0.1;
  options.sensor_noise.torque = 0.005;
  ASSERT_TRUE(Validate(options, study.model).ok());
  const std::vector<ModelParams> samples = RobustnessSamples(study.model, options);
  ASSERT_EQ(samples.size(), 5u);
  std::set<std::uint64_t> seeds;
  for (const ModelParams& p : samples) {
    seeds.insert(p.controller.sensor.seed);
    EXPECT_EQ(p.controller.sensor.force_noise, 0.1);
    EXPECT_EQ(p.controller.sensor.torque_noise, 0.005);
  }
  EXPECT_EQ(seeds.size(), 5u);
  EXPECT_EQ(RobustnessSamples(study.model, options)[3].controller.sensor.seed,
            samples[3].controller.sensor.seed);
  // Noise needs the closed loop.
  ModelParams open_loop = study.model;
  open_loop.controller.enabled = false;
  EXPECT_FALSE(Validate(options, open_loop).ok());
}

// The shipped co-design study with a reduced budget (6 evaluations of 3
// noise seeds, 12 cycles): it runs, journals every evaluation, and a second
// run on the same store replays all of them into the same result.
TEST(CoDesign, ReducedStudyJournalsEveryEvaluationAndResumesBitForBit) {
  const std::string dir = TempDir("resume");
  std::ifstream in(testing::SourceDir() + "/studies/codesign_6dof.json");
  nlohmann::json study = nlohmann::json::parse(in);
  study["optimize"]["max_evaluations"] = 6;
  study["optimize"]["robustness"]["samples"] = 3;
  study["optimize"]["evaluation"]["cycles"] = 12;
  std::ofstream(dir + "/codesign.json") << study.dump();
  OptimizeCommandOptions options;
  options.study_path = dir + "/codesign.json";
  options.json = true;
  options.progress = false;
  options.threads = 2;
  options.store_path = dir + "/store.sqlite";
  std::ostringstream out, err;
  ASSERT_EQ(RunOptimize(options, out, err), kExitSuccess) << err.str();
  const nlohmann::json first = nlohmann::json::parse(out.str());
  EXPECT_EQ(first["evaluations"].get<long>(), 6);
  EXPECT_EQ(first["replayed"].get<long>(), 0);
  ASSERT_TRUE(first["metrics"].contains("ball_lost_fraction")) << first.dump(2);
  EXPECT_TRUE(first["metrics"].contains("lateral_convergence_rate"));
  const StudyStore store(options.store_path, first["study_hash"].get<std::string>(), "", "test");
  EXPECT_EQ(store.Count(), 6);
  std::ostringstream again, again_err;
  ASSERT_EQ(RunOptimize(options, again, again_err), kExitSuccess) << again_err.str();
  const nlohmann::json second = nlohmann::json::parse(again.str());
  EXPECT_EQ(second["replayed"].get<long>(), 6);
  EXPECT_EQ(second["design"], first["design"]);
  EXPECT_EQ(second["metrics"], first["metrics"]);
  EXPECT_EQ(second["objective"], first["objective"]);
}

TEST(CoDesign, ClosedLoopTrialNeedsTheClosedLoopAndAnInitialState) {
  std::ifstream in(testing::SourceDir() + "/studies/codesign_6dof.json");
  nlohmann::json study = nlohmann::json::parse(in);
  study["model"]["controller"]["enabled"] = false;
  study.erase("initial_state");
  const StudyParseResult r = ParseStudy(study, "");
  ASSERT_FALSE(r.ok());
  const std::string text = r.report.ToString();
  EXPECT_NE(text.find("optimize.evaluation.kind"), std::string::npos) << text;
  EXPECT_NE(text.find("needs the closed loop"), std::string::npos) << text;
  EXPECT_NE(text.find("needs the study's initial_state"), std::string::npos) << text;
}

// A sweep axis on the force noise with a force level in sensor_noise would
// run every point at the one level: refused, naming the field.
TEST(CoDesign, ASweptNoiseLevelCannotAlsoBeFixedBySensorNoise) {
  std::ifstream in(testing::SourceDir() + "/studies/closed_loop_stiffness_sweep.json");
  nlohmann::json study = nlohmann::json::parse(in);
  ASSERT_TRUE(ParseStudy(study, "").ok());
  study["sweep"]["robustness"]["sensor_noise"]["force"] = 0.1;
  const StudyParseResult r = ParseStudy(study, "");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.report.ToString().find("sweep.robustness.sensor_noise.force"), std::string::npos)
      << r.report.ToString();
}

}  // namespace
}  // namespace dribble
