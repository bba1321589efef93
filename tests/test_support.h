#pragma once
/// Shared sample models and helpers for the tests.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "model/simulation/period_metrics.h"
#include "model/simulation/simulator.h"
#include "model/system/dribble_model.h"
#include "tolerances.h"

namespace dribble::testing {

/// The paper-like 1-DoF model of studies/paper_1dof.json (docs/theory.md section 8):
/// hand centre 0.85 m, phase pi, so t = 0 is in flight, ball falling.
inline ModelParams PaperModel(int dof = 1) {
  ModelParams p;
  p.dof = dof;
  p.hand.trajectory.sine.center = 0.85;
  p.hand.trajectory.sine.phase = M_PI;
  return p;
}

/// A state near the stable period-1 orbit of PaperModel() at t = 0.
inline InitialState PaperInitialState() {
  InitialState s;
  s.position = {0.0, 0.0, kPaperOrbitHeight_m};
  s.velocity = {0.0, 0.0, kPaperOrbitVelocity_mps};
  return s;
}

// 1-DoF ball under a hand that also slides the finger sideways, so that the
// strip's tip passes under the ball in mid-contact: the contact ends at
// a = L with the strip bent (force jump), on a guard L - a(t) that moves with
// the hand, where the dg/dt term of the saltation matrix is essential.
inline ModelParams TipExitModel() {
  ModelParams p = PaperModel(1);
  TrajectoryParams& tr = p.hand.trajectory;
  tr.type = TrajectoryType::kCsv;
  const double period = 0.45, w = 2 * M_PI / period;
  const int n = 360;
  for (int k = 0; k <= n; ++k) {
    const double t = period * k / n;
    tr.csv.time.push_back(t);
    // a(t) = 0.15 + 0.025 sin(w t + 1.5): crosses L = 0.17 near the end of
    // the hand contact (t = 0.40 s of the default orbit).
    tr.csv.position.emplace_back(0.0, -0.15 - 0.025 * std::sin(w * t + 1.5),
                                 0.85 + 0.10 * std::sin(w * t + M_PI));
  }
  tr.csv.position.back() = tr.csv.position.front();
  return p;
}

/// Moves the hand out of reach, for floor-only experiments.
inline void RemoveHand(ModelParams* p) { p->hand.trajectory.sine.center = 100.0; }

/// Options for runs that never touch the hand.
inline SimulationOptions FloorOnlyOptions(int periods) {
  SimulationOptions o;
  o.periods = periods;
  o.max_periods_without_hand_contact = periods + 1;
  return o;
}

inline SolverParams TightSolver(double rtol = kTightSolverRtol) {
  SolverParams s;
  s.rtol = rtol;
  s.atol = rtol * 1e-2;
  s.atol_bristle = rtol * 1e-3;
  s.energy_error_control = true;
  return s;
}

inline std::string SourceDir() {
  const char* env = std::getenv("DRIBBLE_SOURCE_DIR");
  return env ? env : DRIBBLE_SOURCE_DIR_DEFAULT;
}

/// One source file of the libraries: its path on disk and its project name
/// ("model/system/guards.h").
struct LibrarySource {
  std::filesystem::path path;
  std::string name;
};

/// Every .h and .cpp under model/, optim/ and cli/ of SourceDir().
inline std::vector<LibrarySource> LibrarySources() {
  namespace fs = std::filesystem;
  std::vector<LibrarySource> sources;
  const fs::path root = SourceDir();
  for (const char* top : {"model", "optim", "cli"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".h" && ext != ".cpp") continue;
      sources.push_back({entry.path(), fs::relative(entry.path(), root).generic_string()});
    }
  }
  return sources;
}

/// Records every event (for event-time checks).
class EventLog : public SimulationObserver {
 public:
  void OnEvent(const EventRecord& e) override { events.push_back(e); }
  std::vector<EventRecord> events;
};

}  // namespace dribble::testing
