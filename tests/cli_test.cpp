// The command layer: exit codes and the files `dribble simulate` writes.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/export_command.h"
#include "cli/optimize_command.h"
#include "cli/poincare_command.h"
#include "cli/process_group.h"
#include "cli/progress_reporter.h"
#include "cli/simulate_command.h"
#include "cli/sweep_command.h"
#include "cli/validate_command.h"
#include "optim/study_store.h"
#include "test_support.h"

namespace dribble {
namespace {

std::string Study(const std::string& name) { return testing::SourceDir() + "/studies/" + name; }

std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("dribble_cli_test_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

TEST(Cli, ValidateAcceptsEveryShippedStudy) {
  for (const char* name : {"default.json", "paper_1dof.json", "paper_3dof.json", "paper_6dof.json",
                           "csv_trajectory_1dof.json"}) {
    std::ostringstream out, err;
    EXPECT_EQ(RunValidate(Study(name), false, out, err), kExitSuccess) << name << err.str();
  }
}

TEST(Cli, ValidateRejectsABadStudyWithExitCodeTwoNamingThePath) {
  const std::string dir = TempDir("bad");
  std::filesystem::create_directories(dir);
  std::ifstream in(Study("default.json"));
  nlohmann::json study = nlohmann::json::parse(in);
  study["model"]["finger"]["thickness"] = -0.001;
  std::ofstream(dir + "/bad.json") << study.dump();
  std::ostringstream out, err;
  EXPECT_EQ(RunValidate(dir + "/bad.json", false, out, err), kExitBadInput);
  EXPECT_NE(err.str().find("model.finger.thickness: must be in (0, 1] m, got -0.001"),
            std::string::npos)
      << err.str();
  SimulateOptions sim;
  sim.study_path = dir + "/bad.json";
  EXPECT_EQ(RunSimulate(sim, out, err), kExitBadInput);
}

TEST(Cli, SimulateWritesTrajectoryEventsAndAPerCycleSummary) {
  SimulateOptions sim;
  sim.study_path = Study("default.json");
  sim.cycles = 3;
  sim.out_dir = TempDir("simulate");
  sim.json = true;
  std::ostringstream out, err;
  ASSERT_EQ(RunSimulate(sim, out, err), kExitSuccess) << err.str();
  const nlohmann::json summary = nlohmann::json::parse(out.str());
  EXPECT_EQ(summary["outcome"], "completed");
  ASSERT_EQ(summary["cycles"].size(), 3u);
  // Rough sizes of the default orbit's contacts, not derived bounds: the
  // hand contact within ~20 % of 28 ms, the floor's within ~20 % of 12 ms.
  constexpr double kHandContactSpread_s = 0.005, kFloorContactSpread_s = 0.002;
  for (const auto& cycle : summary["cycles"]) {
    // One hand contact of roughly 28 ms (pi sqrt(m / K_eff)) and one floor
    // contact of ~12 ms per period on the default orbit.
    EXPECT_EQ(cycle["hand_contacts"], 1);
    EXPECT_EQ(cycle["floor_contacts"], 1);
    EXPECT_NEAR(cycle["contact_time_hand"].get<double>(), 0.028, kHandContactSpread_s);
    EXPECT_NEAR(cycle["contact_time_floor"].get<double>(), 0.012, kFloorContactSpread_s);
  }
  std::ifstream csv(sim.out_dir + "/trajectory.csv");
  std::string header, row;
  ASSERT_TRUE(std::getline(csv, header));
  EXPECT_EQ(header.rfind("time_s,mode,", 0), 0u);
  int rows = 0;
  while (std::getline(csv, row)) ++rows;
  EXPECT_GE(rows, 3 * 200);  // 200 samples a period, plus the events
  std::ifstream events(sim.out_dir + "/events.csv");
  int event_rows = -1;
  while (std::getline(events, row)) ++event_rows;
  EXPECT_GE(event_rows, 3 * 4);  // touch-down and lift-off at floor and finger
}

TEST(Cli, SimulateReportsAComputationFailureWithExitCodeOne) {
  const std::string dir = TempDir("lost");
  std::filesystem::create_directories(dir);
  std::ifstream in(Study("default.json"));
  nlohmann::json study = nlohmann::json::parse(in);
  study["model"]["hand"]["trajectory"]["center"] = 3.0;  // out of reach
  std::ofstream(dir + "/lost.json") << study.dump();
  SimulateOptions sim;
  sim.study_path = dir + "/lost.json";
  sim.json = true;
  std::ostringstream out, err;
  EXPECT_EQ(RunSimulate(sim, out, err), kExitComputationFailed);
  EXPECT_EQ(nlohmann::json::parse(out.str())["outcome"], "ball_lost");
}

TEST(Cli, PoincarePrintsTheOrbitMultipliersAndMetricsAsJson) {
  PoincareCommandOptions options;
  options.study_path = Study("default.json");
  options.json = true;
  options.perturb = {"ball_z=0.002"};
  std::ostringstream out, err;
  ASSERT_EQ(RunPoincare(options, out, err), kExitSuccess) << err.str();
  const nlohmann::json r = nlohmann::json::parse(out.str());
  for (const char* key :
       {"fixed_point", "multipliers", "spectral_radius", "stable", "neutral", "newton_iterations",
        "residual", "monodromy", "contact_time_hand", "contact_time_floor", "peak_power",
        "energy_per_cycle", "apex_height", "peak_hand_force", "peak_floor_force", "peak_deflection",
        "max_stress", "error_evolution"}) {
    EXPECT_TRUE(r.contains(key)) << key;
  }
  EXPECT_EQ(r["status"], "converged");
  EXPECT_TRUE(r["stable"].get<bool>());
  ASSERT_EQ(r["multipliers"].size(), 2u);
  // |multiplier| of the pair = spectral radius.
  const double re = r["multipliers"][0][0], im = r["multipliers"][0][1];
  EXPECT_NEAR(std::hypot(re, im), r["spectral_radius"].get<double>(), testing::kRoundOff);
  EXPECT_NEAR(r["error_evolution"]["errors"][0].get<double>(), 0.002, testing::kSeventeenDigitText);
}

TEST(Cli, PoincareOnTheApexSectionSaysSoAndFindsTheStroboscopicMultipliers) {
  const std::string dir = TempDir("apex");
  std::filesystem::create_directories(dir);
  std::ifstream in(Study("paper_1dof.json"));
  nlohmann::json study = nlohmann::json::parse(in);
  auto run = [&](const std::string& section, const std::string& jacobian = "") {
    study["poincare"] = {{"section", section}};
    std::ofstream(dir + "/" + section + ".json") << study.dump();
    PoincareCommandOptions options;
    options.study_path = dir + "/" + section + ".json";
    options.json = true;
    options.jacobian = jacobian;
    std::ostringstream out, err;
    EXPECT_EQ(RunPoincare(options, out, err), kExitSuccess) << err.str();
    return nlohmann::json::parse(out.str());
  };
  const nlohmann::json time = run("time"), apex = run("apex"), apex_fd = run("apex", "fd");
  EXPECT_EQ(time["section"], "time");
  EXPECT_EQ(apex["section"], "apex");
  EXPECT_EQ(apex["coordinates"], nlohmann::json({"ball_z", "hand_phase_time"}));
  EXPECT_EQ(apex["status"], "converged");
  // Largest distance from a multiplier of `a` to the nearest of `b` (the
  // conjugates may come in either order).
  auto mismatch = [](const nlohmann::json& a, const nlohmann::json& b) {
    double worst = 0.0;
    for (const auto& m : a) {
      double nearest = 1e300;
      for (const auto& n : b) {
        nearest = std::min(nearest, std::hypot(m[0].get<double>() - n[0].get<double>(),
                                               m[1].get<double>() - n[1].get<double>()));
      }
      worst = std::max(worst, nearest);
    }
    return worst;
  };
  // The same pair at the study's rtol 1e-8 (measured: 2e-7 apart).
  ASSERT_EQ(apex["multipliers"].size(), 2u);
  EXPECT_LT(mismatch(apex["multipliers"], time["multipliers"]), 1e-5);
  // Central differences with the event sections' derived step rtol^(1/3)/100
  // (measured 3e-6 from the sensitivities; the stroboscopic step rtol^(1/3)
  // would be 5e-2 off on this map).
  EXPECT_EQ(apex_fd["jacobian"], "fd");
  ASSERT_EQ(apex_fd["multipliers"].size(), 2u);
  EXPECT_LT(mismatch(apex_fd["multipliers"], apex["multipliers"]), 2e-5);
  // The apex section's fixed point and the stroboscopic orbit's apex_height
  // at the study's rtol: within 10 rtol (docs/model.md: ~1e-7 at most).
  EXPECT_NEAR(apex["fixed_point"]["ball_z"].get<double>(), time["apex_height"].get<double>(),
              10.0 * testing::kStudyRtol);
}

TEST(Cli, PoincareRejectsAnUnknownPerturbationCoordinate) {
  PoincareCommandOptions options;
  options.study_path = Study("default.json");
  options.perturb = {"ball_q=1"};
  std::ostringstream out, err;
  EXPECT_EQ(RunPoincare(options, out, err), kExitBadInput);
  EXPECT_NE(err.str().find("ball_z"), std::string::npos) << err.str();
}

TEST(Cli, SweepWritesOneCsvRowPerPointAndASummary) {
  SweepCommandOptions options;
  options.study_path = Study("default.json");
  options.param = "model.hand.trajectory.amplitude";
  options.from = 0.09;
  options.to = 0.15;
  options.steps = 4;
  options.out_dir = TempDir("sweep");
  std::ostringstream out, err;
  ASSERT_EQ(RunSweepCommand(options, out, err), kExitSuccess) << err.str();
  std::ifstream csv(options.out_dir + "/sweep.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 4);
  std::ifstream summary_file(options.out_dir + "/sweep_summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  ASSERT_EQ(summary["bifurcations"].size(), 1u);
  EXPECT_EQ(summary["bifurcations"][0]["kind"], "period_doubling");
  EXPECT_EQ(summary["stable_intervals"].size(), 1u);
}

TEST(Cli, SweepWithAnUnknownParameterIsBadInput) {
  SweepCommandOptions options;
  options.study_path = Study("default.json");
  options.param = "model.finger.stiffnes";
  options.from = 1;
  options.to = 2;
  std::ostringstream out, err;
  EXPECT_EQ(RunSweepCommand(options, out, err), kExitBadInput);
  EXPECT_NE(err.str().find("sweep.param"), std::string::npos) << err.str();
}

TEST(Cli, MaterialCandidatesOptimisedInParallelGiveTheSerialResult) {
  const std::string dir = TempDir("materials");
  std::filesystem::create_directories(dir);
  std::ifstream in(Study("default.json"));
  nlohmann::json study = nlohmann::json::parse(in);
  study["optimize"]["materials"] = {"C75S", "Ti6Al4V", "301_full_hard"};
  study["optimize"]["max_evaluations"] = 60;
  std::ofstream(dir + "/materials.json") << study.dump();
  std::string serial, parallel;
  for (int threads : {1, 2}) {
    OptimizeCommandOptions options;
    options.study_path = dir + "/materials.json";
    options.json = true;
    options.progress = false;
    options.threads = threads;
    std::ostringstream out, err;
    RunOptimize(options, out, err);
    nlohmann::json r = nlohmann::json::parse(out.str());
    ASSERT_EQ(r["candidates"].size(), 3u) << err.str();
    for (auto& c : r["candidates"]) c.erase("wall_time_s");
    (threads == 1 ? serial : parallel) = r["candidates"].dump();
  }
  EXPECT_EQ(serial, parallel);
}

TEST(Cli, OptimizeWithIpoptReportsItsGradientAndRejectsAnUnknownOne) {
  const std::string dir = TempDir("gradient");
  std::filesystem::create_directories(dir);
  std::ifstream in(Study("default.json"));
  nlohmann::json study = nlohmann::json::parse(in);
  study["optimize"]["backend"] = "ipopt";
  study["optimize"].erase("pareto");
  for (const char* gradient : {"sensitivity", "exact"}) {
    study["optimize"]["gradient"] = gradient;
    std::ofstream(dir + "/study.json") << study.dump();
    OptimizeCommandOptions options;
    options.study_path = dir + "/study.json";
    options.json = true;
    options.progress = false;
    std::ostringstream out, err;
    const int code = RunOptimize(options, out, err);
    if (std::string(gradient) == "exact") {
      EXPECT_NE(code, kExitSuccess);
      EXPECT_NE(err.str().find("optimize.gradient"), std::string::npos) << err.str();
      EXPECT_NE(err.str().find("exact"), std::string::npos) << err.str();
    } else {
      ASSERT_EQ(code, kExitSuccess) << err.str();
      const nlohmann::json r = nlohmann::json::parse(out.str());
      EXPECT_EQ(r["gradient"], "sensitivity");
      EXPECT_TRUE(r["feasible"].get<bool>());
    }
  }
}

// Two "ranks" on two threads of this process: every collective waits for
// both, as MPI's do, and one that waits 10 s fails instead of hanging.
class TwoThreadRanks {
 public:
  class Rank final : public ProcessGroup {
   public:
    Rank(TwoThreadRanks& hub, int rank) : hub_(hub), rank_(rank) {}
    int rank() const override { return rank_; }
    int size() const override { return 2; }
    std::vector<std::string> GatherToRoot(const std::string& bytes) const override {
      std::vector<std::string> all = hub_.Meet(rank_, bytes);
      return rank_ == 0 ? all : std::vector<std::string>{};
    }
    std::string Broadcast(const std::string& bytes) const override {
      return hub_.Meet(rank_, bytes)[0];
    }

   private:
    TwoThreadRanks& hub_;
    int rank_;
  };

  // Both ranks' bytes, once both have arrived.
  std::vector<std::string> Meet(int rank, const std::string& bytes) {
    std::unique_lock<std::mutex> lock(mutex_);
    const long generation = generation_;
    arriving_[static_cast<std::size_t>(rank)] = bytes;
    if (++arrived_ == 2) {
      met_ = arriving_;
      arrived_ = 0;
      ++generation_;
      changed_.notify_all();
    } else if (!changed_.wait_for(lock, std::chrono::seconds(10),
                                  [&] { return generation_ != generation; })) {
      throw std::runtime_error("deadlock: rank " + std::to_string(rank) +
                               " waited 10 s in a collective alone");
    }
    return met_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::string> arriving_ = {"", ""}, met_;
  int arrived_ = 0;
  long generation_ = 0;
};

// A robust study with one start: the ranks share each design's samples and
// run the optimisation in lock-step (docs/parallel.md). Ctrl-C reaches rank
// 0 right after an evaluation, while rank 1 races on to its next poll: the
// stop is rank 0's, broadcast, so both stop at the same evaluation instead
// of rank 1 waiting alone in the next sample exchange.
TEST(Cli, LockStepRanksStopTogetherOnRankZerosInterruptAndTheirStoreResumes) {
  const std::string dir = TempDir("lock_step");
  std::filesystem::create_directories(dir);
  std::ifstream in(Study("default.json"));
  nlohmann::json study = nlohmann::json::parse(in);
  study["optimize"]["max_evaluations"] = 10;
  study["optimize"]["robustness"] = {
      {"spreads", {{{"path", "model.finger.youngs_modulus"}, {"relative", 0.1}}}},
      {"samples", 3},
      {"seed", 3}};
  std::ofstream(dir + "/robust.json") << study.dump();
  TwoThreadRanks hub;
  const TwoThreadRanks::Rank rank0(hub, 0), rank1(hub, 1);
  OptimizeCommandOptions options;
  options.study_path = dir + "/robust.json";
  options.json = true;
  options.progress = false;
  options.store_path = dir + "/store.sqlite";
  OptimizeCommandOptions first = options, second = options;
  first.group = &rank0;
  first.on_evaluation = [](long done) {
    if (done == 4) RequestInterrupt();
  };
  second.group = &rank1;
  std::ostringstream out0, err0, out1, err1;
  // An exception (a deadlock found, a garbled exchange) is a failed rank.
  auto run = [](const OptimizeCommandOptions& o, std::ostream& out, std::ostream& err) {
    try {
      return RunOptimize(o, out, err);
    } catch (const std::exception& e) {
      err << e.what();
      return -1;
    }
  };
  int code1 = -1;
  std::thread other([&] { code1 = run(second, out1, err1); });
  const int code0 = run(first, out0, err0);
  other.join();
  EXPECT_EQ(code0, kExitInterrupted) << err0.str();
  EXPECT_EQ(code1, kExitInterrupted) << err1.str();
  EXPECT_NE(err0.str().find("interrupted after 4 evaluations"), std::string::npos) << err0.str();
  ClearInterrupt();
  std::ostringstream out, err;
  ASSERT_EQ(RunOptimize(options, out, err), kExitSuccess) << err.str();
  const nlohmann::json r = nlohmann::json::parse(out.str());
  // Both ranks journalled the 4 evaluations, the merge kept each once, and
  // a single process replays them and goes on.
  EXPECT_EQ(r["replayed"].get<long>(), 4);
  EXPECT_EQ(r["evaluations"].get<long>(), 10);
  const StudyStore store(options.store_path, r["study_hash"].get<std::string>(), "", "test");
  EXPECT_EQ(store.Count(), 10);
}

// A killed MPI job leaves its ranks' journals FILE.rank<k> beside the store
// (docs/parallel.md): the next run on FILE, a single process too, merges
// them first and replays their evaluations.
TEST(Cli, OptimizeMergesRankJournalsLeftBesideTheStoreAndReplaysThem) {
  const std::string dir = TempDir("rank_journals");
  std::filesystem::create_directories(dir);
  std::ifstream in(Study("default.json"));
  nlohmann::json study = nlohmann::json::parse(in);
  study["optimize"]["materials"] = {"C75S", "Ti6Al4V"};
  study["optimize"]["max_evaluations"] = 12;
  std::ofstream(dir + "/study.json") << study.dump();
  OptimizeCommandOptions options;
  options.study_path = dir + "/study.json";
  options.json = true;
  options.progress = false;
  options.store_path = dir + "/journal.sqlite";
  std::ostringstream out, err;
  ASSERT_EQ(RunOptimize(options, out, err), kExitSuccess) << err.str();
  const long evaluations = nlohmann::json::parse(out.str())["evaluations"].get<long>();
  // The whole journal stands in for what rank 1 of a killed job had written.
  std::filesystem::rename(dir + "/journal.sqlite", dir + "/store.sqlite.rank1");
  options.store_path = dir + "/store.sqlite";
  std::ostringstream again, again_err;
  ASSERT_EQ(RunOptimize(options, again, again_err), kExitSuccess) << again_err.str();
  const nlohmann::json r = nlohmann::json::parse(again.str());
  for (const auto& c : r["candidates"]) EXPECT_EQ(c["replayed"], c["evaluations"]);
  EXPECT_EQ(r["evaluations"].get<long>(), evaluations);
  EXPECT_FALSE(std::filesystem::exists(dir + "/store.sqlite.rank1"));
}

TEST(Cli, OptimizeThenExportWritesTheStockPartInEveryFormat) {
  OptimizeCommandOptions optimize;
  optimize.study_path = Study("default.json");
  optimize.out_dir = TempDir("optimize");
  optimize.progress = false;
  std::ostringstream out, err;
  ASSERT_EQ(RunOptimize(optimize, out, err), kExitSuccess) << err.str();
  const std::string result_path = optimize.out_dir + "/optimization_result.json";
  std::ifstream result_file(result_path);
  const nlohmann::json result = nlohmann::json::parse(result_file);
  EXPECT_TRUE(result["feasible"].get<bool>());
  for (const char* key : {"design", "metrics", "constraints", "termination", "evaluations",
                          "wall_time_s", "optimized_study", "failures"}) {
    EXPECT_TRUE(result.contains(key)) << key;
  }
  ExportCommandOptions options;
  options.result_path = result_path;
  options.gauges_mm = "1.0,1.5,2.0,2.5,3.0";
  ASSERT_EQ(RunExport(options, out, err), kExitSuccess) << err.str();
  for (const char* ext : {"json", "csv", "svg", "dxf", "stl"}) {
    EXPECT_GT(std::filesystem::file_size(optimize.out_dir + "/finger." + ext), 100u) << ext;
  }
  std::ifstream part_file(optimize.out_dir + "/finger.json");
  const nlohmann::json part = nlohmann::json::parse(part_file);
  EXPECT_NEAR(part["designed"]["thickness"].get<double>(),
              result["design"]["thickness"].get<double>(), testing::kSeventeenDigitText);
  // One of the given gauges, and the chosen part has its own orbit.
  const double chosen = part["chosen"]["thickness"];
  double nearest = 1e9;
  for (double g : {1.0e-3, 1.5e-3, 2.0e-3, 2.5e-3, 3.0e-3}) {
    if (std::abs(g - chosen) < std::abs(nearest - chosen)) nearest = g;
  }
  EXPECT_NEAR(chosen, nearest, testing::kSeventeenDigitText);
  EXPECT_NE(part["chosen"]["max_stress"], part["designed"]["max_stress"]);
}

// A design variable on one element of an array the study leaves out
// (finger.mount[1]) is written into the optimised study with the whole
// array, [dx, dz], which the study reader accepts.
TEST(Cli, AnArrayElementDesignVariableWritesItsWholeArrayIntoTheOptimizedStudy) {
  std::ifstream in(Study("default.json"));
  nlohmann::json study = nlohmann::json::parse(in);
  study["model"]["finger"].erase("mount");
  study["optimize"]["variables"] = {{{"name", "mount_dz"},
                                     {"path", "model.finger.mount[1]"},
                                     {"lower", -0.002},
                                     {"upper", 0.002}}};
  study["optimize"]["max_evaluations"] = 4;
  const std::string dir = TempDir("optimize_array_element");
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/study.json";
  std::ofstream(path) << study.dump(2);
  OptimizeCommandOptions optimize;
  optimize.study_path = path;
  optimize.out_dir = dir;
  optimize.progress = false;
  std::ostringstream out, err;
  const int code = RunOptimize(optimize, out, err);
  ASSERT_TRUE(code == kExitSuccess || code == kExitComputationFailed) << err.str();
  EXPECT_EQ(err.str().find("not written"), std::string::npos) << err.str();
  std::ifstream written(dir + "/optimized_study.json");
  ASSERT_TRUE(written.good()) << err.str();
  const nlohmann::json optimized = nlohmann::json::parse(written);
  const nlohmann::json& mount = optimized["model"]["finger"]["mount"];
  ASSERT_TRUE(mount.is_array() && mount.size() == 2) << mount.dump();
  EXPECT_EQ(mount[0].get<double>(), 0.0);  // the default mount_dx, kept
  std::ifstream result_file(dir + "/optimization_result.json");
  const nlohmann::json result = nlohmann::json::parse(result_file);
  EXPECT_EQ(mount[1].get<double>(), result["design"]["mount_dz"].get<double>());
}

}  // namespace
}  // namespace dribble
