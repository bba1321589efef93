// Every shipped study's orbit, checked against what is known independently:
// its energy balance closes at the study's own tolerances, and the two
// integrator back-ends (ARKODE ERKStep and CVODES Adams) give the same
// orbit, multipliers and event times at tight ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "model/analysis/orbit_solver.h"
#include "model/system/dynamics.h"
#include "tests/closed_loop_support.h"
#include "tolerances.h"

namespace dribble {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> ShippedStudies() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(testing::SourceDir() + "/studies")) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".json" && name != "study.schema.json") names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

OrbitSolution Solve(const Study& study, const DribbleModel& model) {
  OrbitRequest request;
  request.settings = StudyOrbitSettings(study);
  request.initial = study.has_initial_state ? &study.initial_state : nullptr;
  return SolveOrbit(model, request);
}

// Energies and events of one period from the orbit's state.
struct PeriodRecord : public SimulationObserver {
  explicit PeriodRecord(const DribbleModel& m) : model(m) {}
  void OnPeriodStart(int index, const HybridState& s, const double* energy) override {
    if (index != 0) return;
    e_start = MechanicalEnergy(model, s.mode, s.t, s.x.data());
    if (energy) q_start.assign(energy, energy + kNumEnergyQuadratures);
  }
  void OnEvent(const EventRecord& e) override {
    if (e.mode_before != e.mode_after) event_times.push_back(e.t);
  }
  void OnFinish(const HybridState& s, const SimulationStatus&, const double* energy) override {
    e_end = MechanicalEnergy(model, s.mode, s.t, s.x.data());
    if (energy) q_end.assign(energy, energy + kNumEnergyQuadratures);
  }
  const DribbleModel& model;
  double e_start = 0.0, e_end = 0.0;
  std::vector<double> q_start, q_end, event_times;
};

PeriodRecord SimulatePeriod(const Study& study, const DribbleModel& model,
                            const OrbitSolution& orbit) {
  PeriodRecord record(model);
  std::unique_ptr<ClosedLoop> closed_loop;
  SimulationOptions one;
  one.periods = 1;
  HybridState start{orbit.on_orbit.time, orbit.on_orbit.state,
                    model.ModeAt(orbit.on_orbit.time, orbit.on_orbit.state)};
  if (model.params().controller.enabled) {
    closed_loop = std::make_unique<ClosedLoop>(model);
    closed_loop->Reset(start.t, start.x, start.mode);
  }
  RunWiring wiring = StartModeAsGiven(&record);
  wiring.sampled = closed_loop.get();  // nullptr in open loop
  HybridSimulator simulator(model, study.solver);
  const SimulationResult r = simulator.Run(start, one, wiring);
  EXPECT_TRUE(r.status.ok()) << study.name << ": " << r.status.message;
  return record;
}

TEST(ShippedStudies, TheEnergyBalanceOfEveryOrbitClosesToOnePartPerMillion) {
  // The hand's work equals the floor's and the finger's damping losses minus
  // the friction and non-conservative work, plus the change of mechanical
  // energy (zero over a period of the orbit, to the orbit's accuracy). The
  // quadratures are in the error test at the study's rtol (1e-8): 1e-6 of
  // the energy that flows leaves room for their accumulation over a period.
  constexpr double kRelTol = 1e-6;
  for (const std::string& name : ShippedStudies()) {
    const Study study = testing::LoadShippedStudy(name);
    const DribbleModel model(study.model, study.initial_state.position);
    const OrbitSolution orbit = Solve(study, model);
    ASSERT_TRUE(orbit.ok()) << name << ": " << orbit.orbit.message;
    const PeriodRecord r = SimulatePeriod(study, model, orbit);
    ASSERT_EQ(r.q_end.size(), static_cast<std::size_t>(kNumEnergyQuadratures)) << name;
    std::vector<double> q(kNumEnergyQuadratures);
    for (int i = 0; i < kNumEnergyQuadratures; ++i) q[i] = r.q_end[i] - r.q_start[i];
    const double residual = q[0] - q[1] - q[2] + q[3] + q[4] + q[5] - (r.e_end - r.e_start);
    const double scale = std::abs(q[0]) + q[1] + q[2] + std::abs(q[3]) + std::abs(q[4]);
    EXPECT_GT(scale, 0.1) << name;  // energy flows: the hand works every period
    EXPECT_LT(std::abs(residual), kRelTol * scale)
        << name << ": residual " << residual << " J of " << scale << " J";
  }
}

// The non-neutral multipliers, largest modulus first.
std::vector<std::complex<double>> Multipliers(const PeriodicOrbit& o) {
  std::vector<std::complex<double>> m;
  for (const auto& v : o.floquet.multipliers) {
    if (std::abs(v - 1.0) > 1e-6) m.push_back(v);
  }
  return m;
}

TEST(ShippedStudies, ErkAndCvodesGiveTheSameOrbitOfEveryOpenLoopStudy) {
  // At rtol 1e-12 each back-end's orbit is within ~1e-11 of the exact one,
  // its multipliers within ~1e-10 and its event times within ~1e-12 s, so
  // the two agree to the bounds (1e-9, 1e-8, 1e-10 s) with margin;
  // a difference in what they integrate (a missed or misplaced event, a
  // wrong sensitivity) would not.
  int compared = 0;
  for (const std::string& name : ShippedStudies()) {
    Study study = testing::LoadShippedStudy(name);
    if (study.model.controller.enabled) continue;  // its monodromy is by finite differences
    ++compared;
    study.solver.rtol = 1e-12;
    study.solver.atol = 1e-14;
    study.solver.atol_bristle = 1e-15;
    const DribbleModel model(study.model, study.initial_state.position);
    // Both from the study's own start, on its section, Newton to the
    // integration accuracy (10 rtol |y|, AccuracyFloor).
    study.poincare_settings.orbit.tolerance = 1e-13;
    study.solver.method = IntegrationMethod::kErk;
    const OrbitSolution erk = Solve(study, model);
    const PeriodRecord erk_period = SimulatePeriod(study, model, erk);
    study.solver.method = IntegrationMethod::kAdams;
    const OrbitSolution adams = Solve(study, model);
    ASSERT_TRUE(erk.ok() && adams.ok())
        << name << ": " << erk.orbit.message << " / " << adams.orbit.message;
    EXPECT_LT((erk.orbit.fixed_point - adams.orbit.fixed_point).lpNorm<Eigen::Infinity>(), 1e-9)
        << name;
    const auto me = Multipliers(erk.orbit), ma = Multipliers(adams.orbit);
    ASSERT_EQ(me.size(), ma.size()) << name;
    for (std::size_t k = 0; k < me.size(); ++k) EXPECT_LT(std::abs(me[k] - ma[k]), 1e-8) << name;
    const PeriodRecord adams_period = SimulatePeriod(study, model, adams);
    ASSERT_EQ(erk_period.event_times.size(), adams_period.event_times.size()) << name;
    for (std::size_t k = 0; k < erk_period.event_times.size(); ++k) {
      EXPECT_NEAR(erk_period.event_times[k], adams_period.event_times[k],
                  testing::IntegrationTolerance(study.solver.rtol))
          << name;
    }
    double event_gap = 0.0;
    for (std::size_t k = 0; k < erk_period.event_times.size(); ++k) {
      event_gap =
          std::max(event_gap, std::abs(erk_period.event_times[k] - adams_period.event_times[k]));
    }
    std::printf("[ measured ] %s: fixed points %.2g apart, events %.2g s\n", name.c_str(),
                (erk.orbit.fixed_point - adams.orbit.fixed_point).lpNorm<Eigen::Infinity>(),
                event_gap);
  }
  EXPECT_GE(compared, 6);  // default, paper 1/3/6-DoF, the CSV hand, the youth study
}

}  // namespace
}  // namespace dribble
