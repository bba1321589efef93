#include "model/simulation/integrator_profile.h"

#include <algorithm>
#include <array>

namespace dribble {

IntegratorProfile& IntegratorProfile::operator+=(const IntegratorProfile& o) {
  for (auto member :
       {&IntegratorProfile::rhs, &IntegratorProfile::jacobian, &IntegratorProfile::sensitivity_rhs,
        &IntegratorProfile::linear_setup, &IntegratorProfile::linear_solve,
        &IntegratorProfile::guards, &IntegratorProfile::quadratures, &IntegratorProfile::cvode}) {
    this->*member += o.*member;
  }
  clock_overhead_s = o.clock_overhead_s;  // the same clock for every run
  return *this;
}

double CalibrateClockOverhead() {
  // 7 batches of 16 empty timings (about 2 us in all, once per integrator);
  // the median batch mean is robust to a preemption in one batch.
  std::array<double, 7> means{};
  for (double& mean : means) {
    TimedCategory probe;
    for (int i = 0; i < 16; ++i) ScopedTimer timer(&probe, 0.0);
    mean = probe.seconds / probe.calls;
  }
  std::nth_element(means.begin(), means.begin() + means.size() / 2, means.end());
  return means[means.size() / 2];
}

}  // namespace dribble
