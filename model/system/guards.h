#pragma once
/// The guards of the hybrid system, in the spirit of a Drake witness
/// function and its handler: each guard has a value (EvaluateGuards), in
/// every mode a direction of crossing that matters (GuardDirections), and
/// an action when it is crossed that way (ApplyGuard): the new contact mode
/// with its reset, or the end of the run. Inactive guards return a constant.
/// The simulation loop watches the values (model/simulation/guard_watch.h).
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "model/core/enum_names.h"
#include "model/core/scalar.h"
#include "model/system/contact_mode.h"
#include "model/system/dribble_model.h"

namespace dribble {

enum class Guard : int {
  kFloorPenetration =
      0,              ///< d = r - z: touch-down (rising, in flight), lift-off (falling, in contact)
  kFloorForce,        ///< force factor: falls through 0 = lift-off by tension (contact);
                      ///< rises through 0 while d > 0 = the ball presses in again (flight)
  kFingerDeflection,  ///< d_H: touch-down (rising), lift-off (falling)
  kFingerForce,       ///< finger force factor K + lambda d_H' (foam damping), as kFloorForce
  kFingerTip,    ///< L - a: ball runs off the tip (falling, contact) or comes under it (rising)
  kFingerClamp,  ///< a - clamp_margin: ball reaches the clamp (falling, contact)
  kFingerSide,   ///< (b/2)^2 - y_H^2: ball slides off the strip's side (falling, contact)
                 ///< or comes under it from the side (rising)
  kApex,         ///< v_z falls through zero: apex (recorded, no mode change)
  kBallEscape,   ///< lost_radius^2 - lateral distance^2 (falling): ball lost
  kCount
};
inline constexpr int kNumGuards = static_cast<int>(Guard::kCount);

inline constexpr EnumName<Guard> kGuardNames[] = {{Guard::kFloorPenetration, "floor_penetration"},
                                                  {Guard::kFloorForce, "floor_force"},
                                                  {Guard::kFingerDeflection, "finger_deflection"},
                                                  {Guard::kFingerForce, "finger_force"},
                                                  {Guard::kFingerTip, "finger_tip"},
                                                  {Guard::kFingerClamp, "finger_clamp"},
                                                  {Guard::kFingerSide, "finger_side"},
                                                  {Guard::kApex, "apex"},
                                                  {Guard::kBallEscape, "ball_escape"}};
inline std::string ToString(Guard guard) { return NameOf(kGuardNames, guard); }

/// The guards that depend on the hand's pose (the finger's contact geometry):
/// they move with the hand, so one of them can change sign twice inside a
/// step of a ballistic flight, and the loop checks them at a bounded interval.
inline bool IsFingerGuard(Guard guard) {
  return guard == Guard::kFingerDeflection || guard == Guard::kFingerForce ||
         guard == Guard::kFingerTip || guard == Guard::kFingerClamp || guard == Guard::kFingerSide;
}

/// Whether a ball with this contact geometry can be in contact with the
/// strip: clamp_margin < a <= L, |y_H| <= b/2 and 0 < d_H < r (the ball's
/// centre in front of the strip's plane).
template <class T>
bool FingerContactAdmissible(const FingerParams& f, double ball_radius, const T& arc_length,
                             const T& lateral, const T& deflection) {
  const double a = Value(arc_length), y = Value(lateral), d = Value(deflection);
  return a > f.clamp_margin && a <= f.length && std::abs(y) <= 0.5 * f.width && d > 0.0 &&
         d < ball_radius;
}

/// Values of all guards at (t, x) in `mode`.
template <class T>
void EvaluateGuards(const DribbleModel& model, const ContactMode& mode, const T& t, const T* x,
                    T* values);

/// Guard `guard`'s value at (t, x) and its rate along the flow xdot:
/// dg/dt + grad_x g . xdot (one forward pass with one derivative).
void GuardValueAndRate(const DribbleModel& model, const ContactMode& mode, Guard guard, double t,
                       const double* x, const double* xdot, double* value, double* rate);

/// Root directions (+1 rising only, -1 falling only, 0 both) in `mode`.
std::array<int, kNumGuards> GuardDirections(const DribbleModel& model, const ContactMode& mode);

/// What happened at an event.
enum class EventAction {
  kTouchdown,
  kLiftoff,
  kLiftoffByForce,
  kTipExit,
  kTipEntry,
  kSideExit,
  kSideEntry,
  kMiss,
  kApex,
  kClampReached,
  kEscape
};
inline constexpr EnumName<EventAction> kEventActionNames[] = {
    {EventAction::kTouchdown, "touchdown"},
    {EventAction::kLiftoff, "liftoff"},
    {EventAction::kLiftoffByForce, "liftoff_by_force"},
    {EventAction::kTipExit, "tip_exit"},
    {EventAction::kTipEntry, "tip_entry"},
    {EventAction::kSideExit, "side_exit"},
    {EventAction::kSideEntry, "side_entry"},
    {EventAction::kMiss, "miss"},
    {EventAction::kApex, "apex"},
    {EventAction::kClampReached, "clamp_reached"},
    {EventAction::kEscape, "escape"}};
inline std::string ToString(EventAction action) { return NameOf(kEventActionNames, action); }

/// The outcome of one guard crossing: the new mode (with its resets applied
/// to the state) or the end of the run.
struct EventOutcome {
  bool applies = false;  ///< the crossing matters in the current mode
  EventAction action = EventAction::kApex;
  bool at_finger = false;  ///< the contact concerned is the finger (else the floor)
  bool terminate = false;  ///< the ball left the model's reach (message says how)
  std::string message;
};

/// Applies a crossing of `guard` in `direction` (+1 rising, -1 falling) at
/// time t to (mode, x). Resets: the bristle state of a contact is zeroed
/// when it opens and when it closes (frozen in flight).
EventOutcome ApplyGuard(const DribbleModel& model, Guard guard, int direction, double t,
                        ContactMode* mode, std::vector<double>* x);

#define DRIBBLE_GUARDS_INSTANTIATE(PREFIX, T)                                                      \
  PREFIX template void EvaluateGuards(const DribbleModel&, const ContactMode&, const T&, const T*, \
                                      T*);
DRIBBLE_GUARDS_INSTANTIATE(extern, double)
DRIBBLE_GUARDS_INSTANTIATE(extern, Dual<1>)
DRIBBLE_GUARDS_INSTANTIATE(extern, SmallAutoDiff)
DRIBBLE_GUARDS_INSTANTIATE(extern, MediumAutoDiff)
DRIBBLE_GUARDS_INSTANTIATE(extern, AutoDiff)

}  // namespace dribble
