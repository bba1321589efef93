#pragma once
/// The guards of the hybrid system as a table of named root functions
/// (CVODES root finding). Each guard has a value and, in every mode, a
/// direction of crossing that matters; inactive guards return a constant.
#include <array>
#include <string>

#include "model/contact_mode.h"
#include "model/dribble_model.h"
#include "model/scalar.h"

namespace dribble {

enum class Guard : int {
  kFloorPenetration = 0,  ///< d = r - z: touch-down (rising, in flight), lift-off (falling, in contact)
  kFloorForce,            ///< normal force factor vanishes: lift-off by tension (contact)
  kFingerDeflection,      ///< d_H: touch-down (rising), lift-off (falling)
  kFingerForce,           ///< finger force factor K + lambda d_H' vanishes (foam damping)
  kFingerTip,             ///< L - a: ball runs off the tip (falling, contact) or comes under it (rising)
  kFingerClamp,           ///< a - clamp_margin: ball reaches the clamp (falling, contact)
  kApex,                  ///< v_z falls through zero: apex (recorded, no mode change)
  kBallEscape,            ///< lost_radius^2 - lateral distance^2 (falling): ball lost
  kCount
};
inline constexpr int kNumGuards = static_cast<int>(Guard::kCount);

std::string ToString(Guard guard);

/// Values of all guards at (t, x) in `mode`.
template <class T>
void EvaluateGuards(const DribbleModel& model, const ContactMode& mode, const T& t, const T* x,
                    T* values);

/// CVODES root directions (+1 rising only, -1 falling only, 0 both) in `mode`.
std::array<int, kNumGuards> GuardDirections(const DribbleModel& model, const ContactMode& mode);

#define DRIBBLE_GUARDS_INSTANTIATE(PREFIX, T)                                          \
  PREFIX template void EvaluateGuards(const DribbleModel&, const ContactMode&, const T&, \
                                      const T*, T*);
DRIBBLE_GUARDS_INSTANTIATE(extern, double)
DRIBBLE_GUARDS_INSTANTIATE(extern, SmallAutoDiff)
DRIBBLE_GUARDS_INSTANTIATE(extern, AutoDiff)

}  // namespace dribble
