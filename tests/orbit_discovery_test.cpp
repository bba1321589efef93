// Orbit discovery from the physics alone (model/analysis/orbit_discovery.h,
// `dribble orbit`): with the initial state removed, a shipped study's
// dribble is found again, an orbit that lost stability by period doubling is
// reported as such, and a study without a period-1 dribble says why.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/orbit_command.h"
#include "model/analysis/orbit_solver.h"
#include "tests/closed_loop_support.h"
#include "tests/result_fixtures.h"

namespace dribble {
namespace {

using nlohmann::json;

// The fixed points agree to this (the bound). Both are Newton
// solutions on the same section with the solver tightened to rtol 1e-11
// (below): the map is then accurate to ~1e-10 (tests/shipped_studies_test:
// back-ends agree to 6e-10 at rtol 1e-12), and Newton stops at the study's
// poincare.tolerance (<= 1e-9), a residual that 1/(1 - rho) <= 4 (rho <=
// 0.75 on these orbits) turns into a fixed-point error <= 4e-9.
constexpr double kSameFixedPoint = 1e-8;
constexpr double kTightRtol = 1e-11;

json StudyJson(const std::string& name) {
  std::ifstream in(testing::SourceDir() + "/studies/" + name);
  return json::parse(in);
}

Study Parse(const json& root) {
  StudyParseResult parsed = ParseStudy(root, testing::SourceDir() + "/studies");
  EXPECT_TRUE(parsed.report.ok()) << parsed.report.ToString();
  Study study = parsed.study;
  study.solver.rtol = kTightRtol;
  study.solver.atol = 1e-13;
  return study;
}

// The state on the orbit `f` at time `target` (>= its section time, within
// one period), from the step's interpolant: a start Newton polishes.
class StateAtTime : public SimulationObserver {
 public:
  explicit StateAtTime(double target) : target_(target) {}
  void OnStep(double t_begin, double t_end, const ContactMode&, const double* x_end,
              const StepInterpolant& interpolant, const double*) override {
    if (found_ || target_ < t_begin || target_ > t_end) return;
    state_.assign(x_end, x_end + size_);
    interpolant.StateAt(target_, state_.data());
    found_ = true;
  }
  void set_size(int n) { size_ = n; }
  bool found() const { return found_; }
  const std::vector<double>& state() const { return state_; }

 private:
  double target_;
  int size_ = 0;
  bool found_ = false;
  std::vector<double> state_;
};

// The discovered orbit moved onto the shipped orbit's section (time
// `section` mod T) and solved there. `vertical_spin` (nullable): the member
// of the family of orbits along the neutral spin about the vertical (no
// torsional friction: the spin is conserved) to take.
PeriodicOrbit OnSection(const DribbleModel& model, const OrbitSettings& settings,
                        const FoundOrbit& f, double section, const double* vertical_spin) {
  const double period = model.period();
  double target = section;
  while (target < f.section_time) target += period;
  while (target >= f.section_time + period) target -= period;
  StateAtTime probe(target);
  probe.set_size(static_cast<int>(f.state.size()));
  HybridSimulator simulator(model, settings.solver);
  SimulationOptions options;
  options.periods = 1;
  const HybridState start{f.section_time, f.state, model.ModeAt(f.section_time, f.state)};
  simulator.Run(start, options, &probe);
  EXPECT_TRUE(probe.found());
  if (!probe.found()) return {};
  std::vector<double> state = probe.state();
  if (vertical_spin != nullptr) state[model.layout().angular_velocity[2]] = *vertical_spin;
  return SolveFromStart(model, settings, target, state);
}

// The shipped study `name`'s orbit, found again without its initial state.
// `same_vertical_spin`: the shipped start settles on a member of a neutral
// family of spins about the vertical; compare with the member of that spin.
void ExpectRediscovered(const std::string& name, bool same_vertical_spin = false) {
  SCOPED_TRACE(name);
  json root = StudyJson(name);
  const Study shipped = Parse(root);
  const DribbleModel model(shipped.model, shipped.initial_state.position);
  OrbitRequest request;
  request.settings = StudyOrbitSettings(shipped);
  request.initial = &shipped.initial_state;
  request.discover = false;
  const OrbitSolution reference = SolveOrbit(model, request);
  ASSERT_TRUE(reference.ok()) << reference.orbit.message;
  ASSERT_EQ(reference.source, OrbitSource::kInitialState);

  root.erase("initial_state");
  const Study bare = Parse(root);
  ASSERT_FALSE(bare.has_initial_state);
  const DribbleModel bare_model(bare.model, bare.initial_state.position);
  const OrbitSettings settings = StudyOrbitSettings(bare);
  const OrbitCatalogue catalogue = DiscoverOrbits(bare_model, settings);
  const FoundOrbit* preferred = catalogue.Preferred();
  ASSERT_NE(preferred, nullptr) << catalogue.Explain();
  EXPECT_TRUE(preferred->orbit.floquet.stable);
  // Only a 6-DoF state has the vertical spin (the 1- and 3-DoF layouts have
  // no such coordinate: its index is not in the state).
  double spin = 0.0;
  if (same_vertical_spin) spin = reference.on_orbit.state[model.layout().angular_velocity[2]];
  const PeriodicOrbit moved = OnSection(bare_model, settings, *preferred, reference.on_orbit.time,
                                        same_vertical_spin ? &spin : nullptr);
  ASSERT_TRUE(moved.ok()) << moved.message;
  ASSERT_EQ(moved.fixed_point.size(), reference.orbit.fixed_point.size());
  const double difference =
      (moved.fixed_point - reference.orbit.fixed_point).lpNorm<Eigen::Infinity>();
  EXPECT_LT(difference, kSameFixedPoint) << "discovered\n"
                                         << moved.fixed_point.transpose() << "\nshipped\n"
                                         << reference.orbit.fixed_point.transpose();
}

TEST(OrbitDiscovery, FindsTheDefaultStudysDribble) { ExpectRediscovered("default.json"); }
TEST(OrbitDiscovery, FindsTheYouthGfrpDribble) { ExpectRediscovered("youth_gfrp_1dof.json"); }
TEST(OrbitDiscovery, FindsThePaper3DofDribble) { ExpectRediscovered("paper_3dof.json"); }
TEST(OrbitDiscovery, FindsThePaper6DofDribble) { ExpectRediscovered("paper_6dof.json"); }
TEST(OrbitDiscovery, FindsTheGentleClosedLoopDribble) {
  // Its start 5 cm off the set-point leaves the ball spinning at 2.3 mrad/s
  // about the vertical once the controller has brought it back; discovery
  // starts on the set-point, without spin (the neutral direction
  // `poincare` names "spin about the vertical").
  ExpectRediscovered("paper_6dof_closed_loop_gentle.json", true);
}

// `dribble orbit` on the default study edited by `edit`, without its
// initial state.
testing::CommandRun OrbitOf(const std::string& dir_name, void (*edit)(json*)) {
  const std::string path =
      testing::EditedStudy(testing::FreshDir(dir_name), "default.json", [edit](json* s) {
        s->erase("initial_state");
        edit(s);
      });
  OrbitCommandOptions options;
  options.study_path = path;
  return testing::RunCommand(
      [&options](std::ostream& out, std::ostream& err) { return RunOrbit(options, out, err); });
}

TEST(OrbitDiscovery, AStiffFingerOrbitPastPeriodDoublingIsFoundAndNamedUnstable) {
  // A 3 mm strip (K 4.4x the default's) and a 0.14 m stroke: the period-1
  // orbit's critical multiplier has passed -1 (period doubling).
  const testing::CommandRun run = OrbitOf("orbit_period_doubling", [](json* s) {
    (*s)["model"]["finger"]["thickness"] = 0.003;
    (*s)["model"]["hand"]["trajectory"]["amplitude"] = 0.14;
  });
  EXPECT_EQ(run.code, kExitSuccess) << run.err;
  EXPECT_NE(run.out.find("UNSTABLE (period_doubling through multiplier -"), std::string::npos)
      << run.out;
  EXPECT_EQ(run.out.find(": stable, spectral radius"), std::string::npos) << run.out;
}

TEST(OrbitDiscovery, AHandTooWeakForTheFloorsLossesHasNoDribbleAndSaysWhy) {
  // A 2 mm stroke cannot put back the ~0.3 J a floor bounce takes.
  const testing::CommandRun run = OrbitOf(
      "orbit_none", [](json* s) { (*s)["model"]["hand"]["trajectory"]["amplitude"] = 0.002; });
  EXPECT_EQ(run.code, kExitComputationFailed) << run.out << run.err;
  EXPECT_NE(run.out.find("no period-1 dribble: the hand cannot inject what the floor dissipates "
                         "at this amplitude"),
            std::string::npos)
      << run.out;
}

}  // namespace
}  // namespace dribble
