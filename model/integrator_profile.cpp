#include "model/integrator_profile.h"

#include <algorithm>
#include <array>

namespace dribble {

namespace {
void Add(TimedCategory* a, const TimedCategory& b) {
  a->seconds += b.seconds;
  a->calls += b.calls;
}
}  // namespace

IntegratorProfile& IntegratorProfile::operator+=(const IntegratorProfile& o) {
  Add(&rhs, o.rhs);
  Add(&jacobian, o.jacobian);
  Add(&sensitivity_rhs, o.sensitivity_rhs);
  Add(&linear_setup, o.linear_setup);
  Add(&linear_solve, o.linear_solve);
  Add(&guards, o.guards);
  Add(&quadratures, o.quadratures);
  Add(&cvode, o.cvode);
  return *this;
}

double CalibrateClockOverhead() {
  // 15 batches of 64 empty timings; the median batch mean is robust to a
  // preemption in one batch.
  std::array<double, 15> means{};
  for (double& mean : means) {
    TimedCategory probe;
    for (int i = 0; i < 64; ++i) ScopedTimer timer(&probe, 0.0);
    mean = probe.seconds / probe.calls;
  }
  std::nth_element(means.begin(), means.begin() + means.size() / 2, means.end());
  return means[means.size() / 2];
}

}  // namespace dribble
