#pragma once
/// The robot's position loop between two controller samples, solved
/// exactly. Every commanded hand coordinate follows its zero-order-held
/// set-point u as q'' = w^2 (u - q) - 2 zeta w q' (ServoParams), a linear
/// ODE with constant input over a hold interval, so q(t) and q'(t) are
/// closed-form from (q, q') at the interval's start.
///
/// Why: integrated by CVODES, the servo's acceleration jumps by w^2 (u+ - u)
/// at every sample, which forces a restart at order 1 there (12 steps a 1 ms
/// sample, docs/performance.md). Solved here, the servo entries of the state
/// are held constant inside CVODES (HybridOde overwrites them with this
/// solution wherever the model is evaluated), the hand pose the ball sees is
/// C1 across samples, and CVODES keeps its history.
#include <array>

#include "model/physics/hand.h"
#include "model/system/state_layout.h"

namespace dribble {

class ServoTrack {
 public:
  ServoTrack(const ServoParams& servo, const StateLayout& layout);

  /// Starts a hold interval at t0 from the servo positions, rates and
  /// set-points stored in the plant state x.
  void Reset(double t0, const double* x);
  /// Writes the servo positions and rates at t and the held set-points
  /// into x. Exact for t at or after the Reset instant; earlier t extrapolates backwards
  /// with the current set-point (not the previous interval's).
  void Fill(double t, double* x) const;
  /// Whether state entry i is a servo position, rate or set-point.
  bool IsServoEntry(int i) const;

 private:
  struct Axis {
    int position = -1, rate = -1, setpoint = -1;  ///< state indices
    double error = 0.0;                           ///< q - u at t0
    double error_rate = 0.0;                      ///< q' at t0
    double setpoint_value = 0.0;
  };
  double omega_;  ///< w [rad/s]
  double zeta_;
  int num_axes_ = 0;
  std::array<Axis, kNumHandCoordinates> axes_{};
  double t0_ = 0.0;
};

}  // namespace dribble
