// Spread over two MPI ranks (mpirun on this machine), sweep and optimize
// give what one process gives (docs/parallel.md): the sweep's files and
// summary byte for byte; the optimisation's result but for wall times, a
// merged store with the same evaluations, which a single-process rerun
// replays without computing any.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/python_runner.h"
#include "optim/study_store.h"
#include "test_support.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)  // clang's spelling of __SANITIZE_ADDRESS__
#define DRIBBLE_TEST_ASAN 1
#endif
#endif

namespace dribble {
namespace {

namespace fs = std::filesystem;

std::string FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("dribble_mpi_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json DefaultStudy() {
  std::ifstream in(testing::SourceDir() + "/studies/default.json");
  return nlohmann::json::parse(in);
}

// `dribble args...`, alone (ranks 0) or under mpirun with `ranks` ranks.
// CI runs as root, which mpirun refuses unless told; --oversubscribe lets
// two ranks start whatever number of cores the runner has.
ProcessResult Dribble(int ranks, const std::vector<std::string>& args, std::string* out,
                      std::string* err) {
  std::vector<std::string> argv;
  if (ranks > 0) {
    argv = {DRIBBLE_MPIEXEC, DRIBBLE_MPIEXEC_NUMPROC_FLAG, std::to_string(ranks), "--oversubscribe",
            "--allow-run-as-root"};
#if defined(__SANITIZE_ADDRESS__) || defined(DRIBBLE_TEST_ASAN)
    // OpenMPI's plugins leak at MPI_Finalize and are unloaded before
    // LeakSanitizer reports ("unknown module"), so no suppression by library
    // name catches them; the ranks run without leak detection (the same
    // code is leak-checked in-process by the other tests).
    argv.insert(argv.end(), {"-x", "ASAN_OPTIONS=detect_leaks=0"});
#endif
  }
  argv.push_back(DRIBBLE_EXECUTABLE);
  argv.insert(argv.end(), args.begin(), args.end());
  std::ostringstream o, e;
  const ProcessResult r = RunProcess(argv, o, e);
  *out = o.str();
  *err = e.str();
  return r;
}

// The result without what differs between any two runs (wall times) or
// names the run's own files.
nlohmann::json Comparable(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json kept = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() != "wall_time_s") kept[it.key()] = Comparable(it.value());
    }
    return kept;
  }
  if (j.is_array()) {
    for (auto& v : j) v = Comparable(v);
  }
  return j;
}

TEST(Mpi, TwoRankSweepWritesTheSingleProcessFilesByteForByte) {
  const std::string dir = FreshDir("sweep");
  nlohmann::json study = DefaultStudy();
  // 8 points in chunks of 2: rank 0 solves chunks 0 and 2, rank 1 chunks 1
  // and 3; the period doubling near 0.133 lies between two ranks' chunks,
  // so its bisection needs points from both.
  study["sweep"] = {{"param", "model.hand.trajectory.amplitude"},
                    {"from", 0.10},
                    {"to", 0.16},
                    {"steps", 8},
                    {"chunk_size", 2}};
  std::ofstream(dir + "/sweep.json") << study.dump(2);
  std::string out1, err1, out2, err2;
  ProcessResult one =
      Dribble(0, {"sweep", dir + "/sweep.json", "--out", dir + "/one", "--json"}, &out1, &err1);
  ASSERT_TRUE(one.exited()) << err1;
  ASSERT_EQ(one.exit_code, kExitSuccess) << err1;
  ProcessResult two =
      Dribble(2, {"sweep", dir + "/sweep.json", "--out", dir + "/two", "--json"}, &out2, &err2);
  ASSERT_TRUE(two.exited()) << err2;
  ASSERT_EQ(two.exit_code, kExitSuccess) << err2;
  const nlohmann::json summary = nlohmann::json::parse(out1);
  ASSERT_EQ(summary["bifurcations"].size(), 1u) << out1;
  EXPECT_EQ(summary["converged"], 8);
  EXPECT_EQ(out2, out1);  // the summary once, from rank 0
  for (const char* file : {"/sweep.csv", "/sweep_summary.json"}) {
    const std::string a = Slurp(dir + "/one" + file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_EQ(Slurp(dir + "/two" + file), a) << file;
  }
}

// Optimises `study` in one process and on two ranks, each with its own
// store, and checks that the results (but for wall times) and the stores'
// records agree, that the rank journals are gone, and that a single process
// replays the merged store without computing anything. Returns the
// single-process result and both runs' stderr (progress lines).
struct OptimizeRuns {
  nlohmann::json single;
  std::string single_err, spread_err, single_store;
};

OptimizeRuns ExpectTwoRanksMatchOneProcess(const nlohmann::json& study, const std::string& name) {
  const std::string dir = FreshDir(name);
  std::ofstream(dir + "/optimize.json") << study.dump(2);
  const std::string single_store = dir + "/single.sqlite", spread_store = dir + "/spread.sqlite";
  std::string out1, err1, out2, err2;
  ProcessResult one = Dribble(
      0, {"optimize", dir + "/optimize.json", "--store", single_store, "--json"}, &out1, &err1);
  EXPECT_TRUE(one.exited()) << err1;
  ProcessResult two = Dribble(
      2, {"optimize", dir + "/optimize.json", "--store", spread_store, "--json"}, &out2, &err2);
  EXPECT_TRUE(two.exited()) << err2;
  EXPECT_EQ(two.exit_code, one.exit_code) << err2;
  const nlohmann::json a = nlohmann::json::parse(out1), b = nlohmann::json::parse(out2);
  EXPECT_EQ(Comparable(b), Comparable(a));  // every run's design, metrics and the best

  // The ranks' own journals are merged into the one store and removed.
  for (int rank = 0; rank < 2; ++rank) {
    EXPECT_FALSE(fs::exists(spread_store + ".rank" + std::to_string(rank))) << rank;
  }
  auto records = [&](const std::string& path) {
    const StudyStore store(path, a["study_hash"].get<std::string>(), "", "test");
    return store.Evaluations();
  };
  const std::vector<EvaluationRecord> r1 = records(single_store), r2 = records(spread_store);
  EXPECT_EQ(r2.size(), r1.size());
  for (std::size_t i = 0; i < r1.size() && i < r2.size(); ++i) {
    EXPECT_EQ(r2[i].run, r1[i].run);
    EXPECT_EQ(r2[i].sequence, r1[i].sequence);
    EXPECT_EQ(r2[i].design, r1[i].design);
    EXPECT_EQ(r2[i].metrics, r1[i].metrics);
  }

  // A single process on the merged store replays every evaluation.
  std::string out3, err3;
  ProcessResult resumed = Dribble(
      0, {"optimize", dir + "/optimize.json", "--store", spread_store, "--json"}, &out3, &err3);
  EXPECT_TRUE(resumed.exited()) << err3;
  const nlohmann::json c = nlohmann::json::parse(out3);
  long evaluations = 0, replayed = 0;
  for (const auto& run : c.contains("candidates") ? c["candidates"] : nlohmann::json::array({c})) {
    evaluations += run["evaluations"].get<long>();
    replayed += run["replayed"].get<long>();
  }
  EXPECT_GT(evaluations, 0);
  EXPECT_EQ(replayed, evaluations);
  EXPECT_EQ(static_cast<long>(records(spread_store).size()), static_cast<long>(r1.size()));
  EXPECT_EQ(Comparable(c)["design"], Comparable(a)["design"]);
  return {a, err1, err2, single_store};
}

TEST(Mpi, TwoRankOptimizeMatchesTheSingleProcessRunAndItsMergedStoreResumes) {
  nlohmann::json study = DefaultStudy();
  // Three candidates: rank 0 optimises runs 0 and 2, rank 1 run 1.
  study["optimize"]["materials"] = {"C75S", "Ti6Al4V", "301_full_hard"};
  study["optimize"]["max_evaluations"] = 15;
  const nlohmann::json a = ExpectTwoRanksMatchOneProcess(study, "optimize").single;
  EXPECT_EQ(a["candidates"].size(), 3u);
}

TEST(Mpi, TwoRankMultistartOfOneCandidateMatchesTheSingleProcessRun) {
  nlohmann::json study = DefaultStudy();
  // One candidate, four starts: rank 0 runs starts 0 and 2, rank 1 starts 1
  // and 3, each start its own store run.
  study["optimize"]["multistart"] = 3;
  study["optimize"]["seed"] = 3;
  study["optimize"]["max_evaluations"] = 12;
  const OptimizeRuns runs = ExpectTwoRanksMatchOneProcess(study, "multistart");
  const nlohmann::json& a = runs.single;
  EXPECT_FALSE(a.contains("candidates"));
  EXPECT_GT(a["evaluations"].get<long>(), 3 * 12);  // the four starts all ran
  // Rank 0's progress counts its own share, two starts of 12 evaluations:
  // the starts were split, not all run on rank 0.
  EXPECT_NE(runs.single_err.find("/48 "), std::string::npos) << runs.single_err;
  EXPECT_NE(runs.spread_err.find("/24 "), std::string::npos) << runs.spread_err;
  // Each start is its own store run, its sequence from 0.
  const StudyStore store(runs.single_store, a["study_hash"].get<std::string>(), "", "test");
  for (int start = 0; start < 4; ++start) {
    const std::vector<EvaluationRecord> records = store.Evaluations(start);
    ASSERT_FALSE(records.empty()) << start;
    EXPECT_EQ(records.front().sequence, 0) << start;
    EXPECT_EQ(records.back().sequence, static_cast<long>(records.size()) - 1) << start;
  }
  // Two threads in one process: the same result too.
  const std::string dir = FreshDir("multistart_threads");
  std::ofstream(dir + "/optimize.json") << study.dump(2);
  std::string out, err;
  const ProcessResult threaded =
      Dribble(0, {"optimize", dir + "/optimize.json", "--threads", "2", "--json"}, &out, &err);
  ASSERT_TRUE(threaded.exited()) << err;
  nlohmann::json b = nlohmann::json::parse(out), expected = a;
  b.erase("study_path");  // the study file's own folder
  expected.erase("study_path");
  EXPECT_EQ(Comparable(b), Comparable(expected));
}

TEST(Mpi, TwoRankRobustOptimizeOfOneStartSpreadsItsSamplesAndMatchesTheSingleProcessRun) {
  nlohmann::json study = DefaultStudy();
  // One candidate, one start: the two ranks run it in lock-step and split
  // each design's five samples (rank 0 samples 0, 2, 4; rank 1 samples 1, 3).
  // A sample lost or solved twice in the exchange would change the worst
  // case or the failure count, and so the designs the optimiser visits.
  study["optimize"]["max_evaluations"] = 8;
  study["optimize"]["robustness"] = {{"spreads",
                                      {{{"path", "model.finger.youngs_modulus"}, {"relative", 0.1}},
                                       {{"path", "model.floor.damping"}, {"relative", 0.2}}}},
                                     {"samples", 5},
                                     {"seed", 3},
                                     {"quantile", 1.0}};
  const OptimizeRuns runs = ExpectTwoRanksMatchOneProcess(study, "robust");
  EXPECT_EQ(runs.single["evaluations"].get<long>(), 8);
  EXPECT_TRUE(runs.single["feasible"].get<bool>()) << runs.single.dump();
  // Every rank journalled the evaluations; the merged store holds each once
  // (checked against the single-process store by the helper).
  const StudyStore store(runs.single_store, runs.single["study_hash"].get<std::string>(), "",
                         "test");
  EXPECT_EQ(store.Count(), 8);
}

}  // namespace
}  // namespace dribble
