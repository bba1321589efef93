#pragma once
/// A physical approximation of the dribble, to seed the full model's orbit
/// search without an initial state: ballistic flight between two contacts,
/// each contact a one-dimensional impact along the vertical, integrated in
/// closed time with the study's own contact law (Hunt-Crossley or
/// Kelvin-Voigt on the floor; the beam's stiffness 3EI/a^3 and foam damping
/// at the finger, in the hand's accelerating frame). The hand's motion
/// enters through the finger's touch height z_touch(t), its rate and its
/// acceleration at the impact.
///
/// For a touch at hand phase theta, the ball's incoming speed w_T(theta) is
/// the one whose cycle lasts one hand period (the cycle's duration falls
/// steadily with the speed, so this is well posed), and the period-1
/// dribbles are the roots over theta of the energy mismatch: the speed the
/// ball comes back with minus w_T (the finger injects what the floor takes).
/// The energy balance alone, at a fixed phase, is ill-conditioned: the
/// returning speed changes with the incoming one almost one for one.
#include <string>
#include <vector>

#include "model/system/dribble_model.h"

namespace dribble {

/// One contact of the approximation, from touch to release.
struct ImpactResult {
  double duration_s = 0.0;  ///< [s]
  double exit_speed = 0.0;  ///< speed away from the surface at release [m/s], >= 0
  bool released = false;    ///< false: the ball did not come off (it stays on the surface)
};

/// The approximate cycle from one finger touch at time theta with the
/// ball rising at `incoming` [m/s] to the next one.
struct ApproximateCycle {
  double theta = 0.0;         ///< finger touch time [s], in [0, T)
  double incoming = 0.0;      ///< ball's upward speed at the touch [m/s]
  double touch_height = 0.0;  ///< ball centre at the touch [m]
  double hand_rate = 0.0;     ///< dz_touch/dt at the touch [m/s]
  double finger_contact_s = 0.0, fall_s = 0.0, floor_contact_s = 0.0, rise_s = 0.0;
  double release_velocity = 0.0;  ///< ball's vertical velocity leaving the finger [m/s] (< 0 down)
  double floor_speed = 0.0;       ///< impact speed at the floor [m/s]
  double returning = 0.0;         ///< upward speed back at the touch height [m/s] (NaN: never)
  double duration() const { return finger_contact_s + fall_s + floor_contact_s + rise_s; }
};

/// Why an impact phase has no period-1 cycle of the approximation.
enum class ApproximationFailure {
  kNone,
  kNotUnderStrip,    ///< the ball's vertical line misses the strip at this phase
  kNoEnergyBalance,  ///< the finger cannot inject what the floor dissipates
  kApexBelowFinger,  ///< the ball leaves the floor too slowly to reach the finger
  kStaysOnFinger,    ///< the finger does not release the ball
};

/// A root of the 1-D search: an approximate period-1 dribble.
struct ApproximateOrbit {
  ApproximateCycle cycle;
  /// A state of it in flight (the middle of the fall from the finger) and
  /// its time, to start the full model from.
  double section_time = 0.0;
  double height = 0.0, velocity = 0.0;
};

struct ApproximationSurvey {
  double period = 0.0;  ///< the hand period [s]
  std::vector<ApproximateOrbit> orbits;
  /// Per phase of the scan grid, why it has no cycle (kNone: it has one).
  std::vector<double> phases;
  std::vector<ApproximationFailure> failures;
  std::vector<ApproximateCycle> cycles;  ///< per phase, where failures is kNone
  /// The physical reason no orbit exists, when `orbits` is empty.
  std::string Explain() const;
};

class ImpactApproximation {
 public:
  /// `model`: open or closed loop; the ball's lateral coordinates are the
  /// model's locked (set-point) position.
  explicit ImpactApproximation(const DribbleModel& model);
  ImpactApproximation(DribbleModel&&) = delete;  // keeps a reference

  /// Ball centre height at which it touches the finger at time t [m]
  /// (NaN where its vertical line misses the strip), from the model's
  /// contact geometry.
  double TouchHeight(double t) const;
  /// The same from the table of one period, with its rate and acceleration.
  struct Touch {
    double height = 0.0, rate = 0.0, acceleration = 0.0;
  };
  Touch TouchAt(double t) const;
  /// The floor contact for an impact at `speed` [m/s].
  ImpactResult FloorImpact(double speed) const;
  /// The finger's: a relative approach at `speed` at time `touch`, the hand's
  /// acceleration followed through the contact.
  ImpactResult FingerImpact(double speed, double touch) const;
  /// The cycle from a touch at theta with incoming speed w; `failure` why
  /// it does not close (nullable).
  ApproximateCycle Cycle(double theta, double incoming, ApproximationFailure* failure) const;
  /// The incoming speed at theta whose cycle lasts one hand period (NaN if
  /// none).
  double TimedIncoming(double theta, ApproximationFailure* failure) const;
  /// The 1-D search over `grid` phases of one period.
  ApproximationSurvey Survey(int grid = 48) const;

 private:
  const DribbleModel& model_;
  double period_ = 0.0;
  double gravity_ = 0.0, mass_ = 0.0, radius_ = 0.0;
  double finger_stiffness_ = 0.0;  ///< 3EI/a^3 at the study's contact position [N/m]
  /// TouchHeight and its derivatives at kTableSize instants of one period.
  std::vector<Touch> table_;
};

}  // namespace dribble
