#include "model/system/guards.h"

#include "model/physics/normal_contact.h"
#include "model/system/dynamics.h"

namespace dribble {

template <class T>
void EvaluateGuards(const DribbleModel& model, const ContactMode& mode, const T& t, const T* x,
                    T* g) {
  const ModelParams& p = model.params();
  const StateLayout& L = model.layout();
  const ContactState<T> c = ContactsAt(model, ContactMode{}, t, x);
  const T inactive(1.0);
  auto at = [g](Guard id) -> T& { return g[static_cast<int>(id)]; };

  at(Guard::kFloorPenetration) = c.floor_penetration;
  // In flight the force guards watch a ball that left by tension but is still
  // inside the surface (d > 0): it may press in again before d passes zero.
  at(Guard::kFloorForce) =
      (mode.floor || Value(c.floor_penetration) > 0.0)
          ? NormalForceSignFactor(p.floor.contact, c.floor_penetration, c.floor_penetration_rate)
          : inactive;
  at(Guard::kFingerDeflection) = c.deflection;
  // Finger normal force d (K + lambda d'): only the bracket can vanish in contact.
  at(Guard::kFingerForce) =
      (p.finger.damping > 0.0 && (mode.finger || Value(c.deflection) > 0.0))
          ? T(FingerContactStiffness(p.finger, model.flexural_rigidity(), c.arc_length) +
              p.finger.damping * c.deflection_rate)
          : inactive;
  at(Guard::kFingerTip) = p.finger.length - c.arc_length;
  at(Guard::kFingerClamp) = mode.finger ? T(c.arc_length - p.finger.clamp_margin) : inactive;
  const T half_width(0.5 * p.finger.width);
  at(Guard::kFingerSide) =
      p.dof == 6 ? T(half_width * half_width - c.ball_in_hand.y() * c.ball_in_hand.y()) : inactive;
  at(Guard::kApex) = x[L.velocity[2]];
  if (p.dof == 1) {
    at(Guard::kBallEscape) = inactive;
  } else {
    const Eigen::Vector3d& centre = model.locked_position();
    const T dx = (L.position[0] >= 0 ? x[L.position[0]] : T(centre.x())) - centre.x();
    const T dy = x[L.position[1]] - centre.y();
    at(Guard::kBallEscape) = p.lost_radius * p.lost_radius - (dx * dx + dy * dy);
  }
}

std::array<int, kNumGuards> GuardDirections(const DribbleModel& model, const ContactMode& mode) {
  std::array<int, kNumGuards> dir{};
  auto at = [&dir](Guard id) -> int& { return dir[static_cast<int>(id)]; };
  at(Guard::kFloorPenetration) = mode.floor ? -1 : +1;
  at(Guard::kFloorForce) = mode.floor ? -1 : +1;
  at(Guard::kFingerDeflection) = mode.finger ? -1 : +1;
  at(Guard::kFingerForce) = mode.finger ? -1 : +1;
  // In contact the ball leaves past the tip (L - a falls through zero); in
  // flight a ball beside the tip may come back under the finger (rises).
  at(Guard::kFingerTip) = mode.finger ? -1 : +1;
  at(Guard::kFingerClamp) = -1;
  at(Guard::kFingerSide) = mode.finger ? -1 : +1;
  at(Guard::kApex) = -1;
  at(Guard::kBallEscape) = model.params().dof == 1 ? 0 : -1;
  return dir;
}

namespace {

// The handlers of ApplyGuard, one per guard, over one crossing's (mode, x).
class GuardHandlers {
 public:
  GuardHandlers(const DribbleModel& model, double t, ContactMode* mode, std::vector<double>* x)
      : model_(model), finger_(model.params().finger), t_(t), mode_(*mode), x_(*x) {}

  EventOutcome FloorPenetration(bool rising) {
    if (!mode_.floor && rising) return SetContact(false, true, EventAction::kTouchdown);
    if (mode_.floor && !rising) return SetContact(false, false, EventAction::kLiftoff);
    return {};
  }
  EventOutcome FloorForce(bool rising) {
    if (mode_.floor && !rising) return SetContact(false, false, EventAction::kLiftoffByForce);
    if (!mode_.floor && rising && Geometry().floor_penetration > 0.0) {
      return SetContact(false, true, EventAction::kTouchdown);  // presses in again
    }
    return {};
  }
  EventOutcome FingerDeflection(bool rising) {
    if (mode_.finger && !rising) return SetContact(true, false, EventAction::kLiftoff);
    if (mode_.finger || !rising) return {};
    const ContactState<double> c = Geometry();
    const double a = c.arc_length;
    if (a > finger_.length || std::abs(c.ball_in_hand.y()) > 0.5 * finger_.width) {
      return {true, EventAction::kMiss, true, false, ""};  // beside the strip
    }
    if (a <= finger_.clamp_margin) {
      return Terminate(EventAction::kClampReached, true,
                       "ball struck the hand at the finger clamp (a = " + FormatNumber(a) + " m)");
    }
    return SetContact(true, true, EventAction::kTouchdown);
  }
  // Leaving by tension, past the tip or off the side, and the matching
  // entries: a contact that starts with the ball already inside the strip's
  // surface (a finite deflection, a force jump like a Kelvin-Voigt touch-down).
  EventOutcome FingerBoundary(bool rising, EventAction exit, EventAction entry) {
    if (mode_.finger && !rising) return SetContact(true, false, exit);
    if (!mode_.finger && rising) return CloseFingerIfAdmissible(entry);
    return {};
  }
  EventOutcome FingerClamp(bool rising) {
    if (!mode_.finger || rising) return {};
    return Terminate(EventAction::kClampReached, true,
                     "ball slid to the finger clamp (a = " + FormatNumber(finger_.clamp_margin) +
                         " m), where the beam model ends");
  }
  EventOutcome Apex(bool rising) {
    if (rising) return {};
    return {true, EventAction::kApex, false, false, ""};
  }
  EventOutcome Escape(bool rising) {
    if (rising) return {};
    return Terminate(EventAction::kEscape, false,
                     "ball rolled more than lost_radius = " +
                         FormatNumber(model_.params().lost_radius) + " m away laterally");
  }

 private:
  ContactState<double> Geometry() const {
    return EvaluateContacts(model_, ContactMode{}, Unpack(model_, t_, x_.data()));
  }
  // Opening or closing a contact resets its bristle state.
  EventOutcome SetContact(bool finger, bool closed, EventAction action) {
    (finger ? mode_.finger : mode_.floor) = closed;
    const StateLayout& L = model_.layout();
    for (int i : finger ? L.finger_bristle : L.floor_bristle) {
      if (i >= 0) x_[i] = 0.0;
    }
    return {true, action, finger, false, ""};
  }
  EventOutcome CloseFingerIfAdmissible(EventAction action) {
    const ContactState<double> c = Geometry();
    if (FingerContactAdmissible(finger_, model_.params().ball.radius, c.arc_length,
                                c.ball_in_hand.y(), c.deflection)) {
      return SetContact(true, true, action);
    }
    return {};
  }
  static EventOutcome Terminate(EventAction action, bool finger, const std::string& message) {
    return {true, action, finger, true, message};
  }

  const DribbleModel& model_;
  const FingerParams& finger_;
  double t_;
  ContactMode& mode_;
  std::vector<double>& x_;
};

}  // namespace

EventOutcome ApplyGuard(const DribbleModel& model, Guard guard, int direction, double t,
                        ContactMode* mode, std::vector<double>* x) {
  GuardHandlers h(model, t, mode, x);
  const bool rising = direction > 0;
  switch (guard) {
    case Guard::kFloorPenetration:
      return h.FloorPenetration(rising);
    case Guard::kFloorForce:
      return h.FloorForce(rising);
    case Guard::kFingerDeflection:
      return h.FingerDeflection(rising);
    case Guard::kFingerForce:
      return h.FingerBoundary(rising, EventAction::kLiftoffByForce, EventAction::kTouchdown);
    case Guard::kFingerTip:
      return h.FingerBoundary(rising, EventAction::kTipExit, EventAction::kTipEntry);
    case Guard::kFingerSide:
      return h.FingerBoundary(rising, EventAction::kSideExit, EventAction::kSideEntry);
    case Guard::kFingerClamp:
      return h.FingerClamp(rising);
    case Guard::kApex:
      return h.Apex(rising);
    case Guard::kBallEscape:
      return h.Escape(rising);
    case Guard::kCount:
      break;
  }
  return {};
}

void GuardValueAndRate(const DribbleModel& model, const ContactMode& mode, Guard guard, double t,
                       const double* x, const double* xdot, double* value, double* rate) {
  using Rate = Dual<1>;
  std::array<Rate, kMaxStateSize> xa;
  std::array<Rate, kNumGuards> g;
  const int n = model.layout().size;
  for (int i = 0; i < n; ++i) xa[i] = Rate(x[i], Rate::Derivatives::Constant(xdot[i]));
  EvaluateGuards(model, mode, Rate(t, Rate::Derivatives::Constant(1.0)), xa.data(), g.data());
  *value = g[static_cast<int>(guard)].v;
  *rate = g[static_cast<int>(guard)].d[0];
}

DRIBBLE_GUARDS_INSTANTIATE(, double)
DRIBBLE_GUARDS_INSTANTIATE(, Dual<1>)
DRIBBLE_GUARDS_INSTANTIATE(, SmallAutoDiff)
DRIBBLE_GUARDS_INSTANTIATE(, MediumAutoDiff)
DRIBBLE_GUARDS_INSTANTIATE(, AutoDiff)

}  // namespace dribble
