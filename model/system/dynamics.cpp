#include "model/system/dynamics.h"

#include <cmath>

#include "model/physics/finger.h"
#include "model/physics/lugre.h"
#include "model/physics/normal_contact.h"

namespace dribble {

template <class T>
PhysicalState<T> Unpack(const DribbleModel& model, const T& t, const T* x) {
  const StateLayout& L = model.layout();
  const Eigen::Vector3d& locked = model.locked_position();
  PhysicalState<T> s;
  for (int i = 0; i < 3; ++i) {
    s.position[i] = L.position[i] >= 0 ? x[L.position[i]] : T(locked[i]);
    s.velocity[i] = L.velocity[i] >= 0 ? x[L.velocity[i]] : T(0);
    s.angular_velocity[i] = L.angular_velocity[i] >= 0 ? x[L.angular_velocity[i]] : T(0);
  }
  if (L.quaternion[0] >= 0) {
    for (int i = 0; i < 4; ++i) s.quaternion[i] = x[L.quaternion[i]];
  } else if (L.angle_x >= 0) {
    using std::cos;
    using std::sin;
    const T half = 0.5 * x[L.angle_x];
    s.quaternion << cos(half), sin(half), T(0), T(0);
  } else {
    s.quaternion << T(1), T(0), T(0), T(0);
  }
  for (int i = 0; i < 2; ++i) {
    s.floor_bristle[i] = L.floor_bristle[i] >= 0 ? x[L.floor_bristle[i]] : T(0);
    s.finger_bristle[i] = L.finger_bristle[i] >= 0 ? x[L.finger_bristle[i]] : T(0);
  }
  s.hand_command = model.trajectory().Evaluate(t);
  if (L.HasCommandedHand()) {
    // Closed loop: the servo output replaces the lateral position and the
    // orientation of the trajectory (z stays the sine, seed Fig. 6).
    const ServoParams& servo = model.params().hand.servo;
    Vec3<T> angles = Vec3<T>::Zero(), rates = Vec3<T>::Zero();
    for (int k = 0; k < kNumHandCoordinates; ++k) {
      if (L.setpoint[k] < 0) continue;
      const T& q = x[L.servo_position[k]];
      const T& q_dot = x[L.servo_rate[k]];
      if (k == kHandX || k == kHandY) {
        s.hand_command.position[k] = q;
        s.hand_command.velocity[k] = q_dot;
        s.hand_command.acceleration[k] = ServoAcceleration(servo, x[L.setpoint[k]], q, q_dot);
      } else {
        angles[k - kHandPhi] = q;
        rates[k - kHandPhi] = q_dot;
      }
    }
    s.hand_command.rotation = HandRotation(angles);
    s.hand_command.angular_velocity = HandAngularVelocity(angles, rates);
  }
  s.hand = s.hand_command;
  for (int i = 0; i < 3; ++i) {
    if (L.hand_position[i] >= 0) {
      s.hand.position[i] = x[L.hand_position[i]];
      s.hand.velocity[i] = x[L.hand_velocity[i]];
    }
  }
  return s;
}

namespace {

// The floor's normal contact at ball height z and vertical velocity vz
// (seed eqs. 3-4, damping sign corrected).
template <class T>
void FloorNormalContact(const ModelParams& p, const ContactMode& mode, const T& z, const T& vz,
                        ContactState<T>* c) {
  c->floor_penetration = p.ball.radius - z;
  c->floor_penetration_rate = -vz;
  if (!mode.floor) return;
  const NormalContactParams& fc = p.floor.contact;
  c->floor_normal_force = UnclippedNormalForce(fc, c->floor_penetration, c->floor_penetration_rate);
  c->floor_damping_power =
      NormalContactDampingPower(fc, c->floor_penetration, c->floor_penetration_rate);
  c->floor_elastic_energy = NormalContactElasticEnergy(fc, c->floor_penetration);
}

// The finger's force on the ball in contact (seed eqs. 9-13 with the
// corrections of docs/model.md section 4), from the contact geometry already in c (arc
// length, deflection and their rates), the hand frame's axes in the world,
// the velocity of the hand's material point under the contact, the slip of
// the ball's contact point against it and that of the ball's centre.
template <class T>
void FingerContactForces(const DribbleModel& model, const Vec2<T>& bristle, const Vec3<T>& x_h,
                         const Vec3<T>& y_h, const Vec3<T>& z_h, const Vec3<T>& v_surface,
                         const Vec3<T>& slip, const Vec3<T>& centre_slip, ContactState<T>* c) {
  const FingerParams& f = model.params().finger;
  const T& a = c->arc_length;
  const T& d = c->deflection;
  const T& d_dot = c->deflection_rate;
  c->finger_stiffness = FingerContactStiffness(f, model.flexural_rigidity(), a);
  const T& K = c->finger_stiffness;
  c->finger_normal_force = K * d + f.damping * d * d_dot;
  c->finger_damping_power = f.damping * d * d_dot * d_dot;
  c->finger_elastic_energy = 0.5 * K * d * d;
  // dK/da: -3 K / a for the strip; in series with the ball, scaled by
  // (K_eff / K_strip)^2.
  const T k_strip = CantileverStiffness(model.flexural_rigidity(), a);
  const T ratio = K / k_strip;
  const T stiffness_slope = -3.0 * k_strip / a * ratio * ratio;
  // The slope force is the tilt of the deflected strip's normal: like the
  // normal force it passes through the ball's centre and exerts no torque.
  const T slope_force = f.slope_force ? T(-0.5 * stiffness_slope * d * d) : T(0);
  Vec3<T> tangential = Vec3<T>::Zero();
  if (model.layout().HasFingerBristle()) {
    const Vec2<T> v_r(y_h.dot(slip), z_h.dot(slip));
    c->finger_bristle_rate = BristleRate(f.friction, bristle, v_r);
    const Vec2<T> mu = FrictionCoefficient(f.friction, bristle, c->finger_bristle_rate, v_r);
    const Vec3<T> friction = (mu.x() * y_h + mu.y() * z_h) * c->finger_normal_force;
    c->finger_friction_power = friction.dot(slip);
    tangential += friction;
  }
  c->finger_tangential_force = tangential;
  c->finger_force = c->finger_normal_force * x_h + slope_force * z_h + tangential;
  c->hand_power = c->finger_force.dot(v_surface);
  // Without the slope force, K(a) d^2/2 changes with a at no force's
  // expense; this term closes the energy balance. It vanishes when a is
  // constant (1-DoF with a hand that neither rotates nor moves sideways).
  c->finger_nonconservative_power =
      slope_force * z_h.dot(centre_slip) + 0.5 * stiffness_slope * c->arc_length_rate * d * d;
}

// The vertical fast path (HasVerticalContacts): EvaluateContacts for the
// 1-DoF ball (x, y locked, no rotation, no friction states) under an ideal
// hand in the nominal orientation, whose axes in the world are x_H = -e_z,
// y_H = -e_x, z_H = +e_y (euler_sequence.h), so the hand-frame coordinates
// are components of the world ones. The contact laws are the same
// functions as the general path's; tests/vertical_contacts_test.cpp checks
// that every field agrees with EvaluateContacts. It is 5x cheaper per
// right-hand side in Dual<3> (no 3x3 rotation, no Unpack, no hand pose of
// Dual numbers beyond the trajectory's own).
template <class T>
ContactState<T> VerticalContacts(const DribbleModel& model, const ContactMode& mode, const T& t,
                                 const T* x) {
  const ModelParams& p = model.params();
  const StateLayout& L = model.layout();
  const FingerParams& f = p.finger;
  const double r = p.ball.radius;
  const Eigen::Vector3d& locked = model.locked_position();
  const T& z = x[L.position[2]];
  const T& vz = x[L.velocity[2]];
  ContactState<T> c;
  FloorNormalContact(p, mode, z, vz, &c);
  const HandPose<T> hand = model.trajectory().Evaluate(t);
  // rel = p - p_hand and its rate (the hand does not rotate); the ball's
  // coordinates in H are (x_H, y_H, z_H) . rel = (-rel_z, -rel_x, rel_y).
  const T rel_x = locked.x() - hand.position.x(), rel_y = locked.y() - hand.position.y();
  const T rel_z = z - hand.position.z();
  const T rate_x = -hand.velocity.x(), rate_y = -hand.velocity.y();
  const T rate_z = vz - hand.velocity.z();
  c.ball_in_hand = Vec3<T>(-rel_z, -rel_x, rel_y);
  c.arc_length = rel_y - f.mount_dz;
  c.arc_length_rate = rate_y;
  c.deflection = f.mount_dx + r + rel_z;
  c.deflection_rate = rate_z;
  const Vec3<T> x_h(T(0), T(0), T(-1)), y_h(T(-1), T(0), T(0)), z_h(T(0), T(1), T(0));
  c.finger_normal_world = x_h;
  if (mode.finger) {
    // The ball does not spin: its contact point slips as its centre does.
    const Vec3<T> slip(rate_x, rate_y, rate_z);
    FingerContactForces(model, Vec2<T>(Vec2<T>::Zero()), x_h, y_h, z_h, hand.velocity, slip, slip,
                        &c);
  }
  return c;
}

}  // namespace

bool HasVerticalContacts(const DribbleModel& model) {
  const StateLayout& L = model.layout();
  return L.dof == 1 && !L.HasImpedanceHand() && !L.HasCommandedHand() &&
         model.trajectory().fixed_orientation();
}

template <class T>
ContactState<T> EvaluateContacts(const DribbleModel& model, const ContactMode& mode,
                                 const PhysicalState<T>& s) {
  const ModelParams& p = model.params();
  const StateLayout& L = model.layout();
  const double r = p.ball.radius;
  ContactState<T> c;

  // Floor (seed eqs. 3-4, damping sign corrected; eqs. 5-8 for friction).
  FloorNormalContact(p, mode, s.position.z(), s.velocity.z(), &c);
  if (mode.floor && L.HasFloorBristle()) {
    const Vec3<T> r_c(T(0), T(0), T(-r));
    const Vec3<T> v_c = s.velocity + s.angular_velocity.cross(r_c);
    const Vec2<T> v_r(v_c.x(), v_c.y());  // the floor does not move
    c.floor_bristle_rate = BristleRate(p.floor.friction, s.floor_bristle, v_r);
    const Vec2<T> mu =
        FrictionCoefficient(p.floor.friction, s.floor_bristle, c.floor_bristle_rate, v_r);
    c.floor_tangential_force =
        Vec3<T>(mu.x() * c.floor_normal_force, mu.y() * c.floor_normal_force, T(0));
    c.floor_friction_power = c.floor_tangential_force.dot(v_c);
  }

  // Finger (seed eqs. 9-13 with the corrections of docs/model.md section 4).
  const FingerParams& f = p.finger;
  const Mat3<T>& R = s.hand.rotation;
  const Vec3<T> x_h = R.col(0), y_h = R.col(1), z_h = R.col(2);
  const Vec3<T> rel = s.position - s.hand.position;
  const Vec3<T> rel_velocity = s.velocity - s.hand.velocity - s.hand.angular_velocity.cross(rel);
  c.ball_in_hand = R.transpose() * rel;
  const Vec3<T> ball_in_hand_rate = R.transpose() * rel_velocity;
  c.arc_length = c.ball_in_hand.z() - f.mount_dz;
  c.arc_length_rate = ball_in_hand_rate.z();
  c.deflection = f.mount_dx + r - c.ball_in_hand.x();
  c.deflection_rate = -ball_in_hand_rate.x();
  c.finger_normal_world = x_h;
  if (mode.finger) {
    // The hand's material point under the contact (rigid hand, undeflected
    // strip surface) and the slip of the ball's contact point against it.
    const Vec3<T> surface_in_hand(T(f.mount_dx), c.ball_in_hand.y(), c.ball_in_hand.z());
    const Vec3<T> surface_offset = R * surface_in_hand;
    const Vec3<T> v_surface = s.hand.velocity + s.hand.angular_velocity.cross(surface_offset);
    const Vec3<T> r_c = -r * x_h;
    const Vec3<T> slip = s.velocity + s.angular_velocity.cross(r_c) - v_surface;
    FingerContactForces(model, s.finger_bristle, x_h, y_h, z_h, v_surface, slip,
                        Vec3<T>(s.velocity - v_surface), &c);
  }
  return c;
}

template <class T>
ContactState<T> ContactsAt(const DribbleModel& model, const ContactMode& mode, const T& t,
                           const T* x) {
  if (HasVerticalContacts(model)) return VerticalContacts(model, mode, t, x);
  return EvaluateContacts(model, mode, Unpack(model, t, x));
}

template <class T>
void EvaluateDynamics(const DribbleModel& model, const ContactMode& mode, const T& t, const T* x,
                      T* xdot, ContactState<T>* contacts) {
  const ModelParams& p = model.params();
  const StateLayout& L = model.layout();
  if (HasVerticalContacts(model)) {
    // z and v_z alone; the same sums as below, whose other terms are zero.
    const ContactState<T> c = VerticalContacts(model, mode, t, x);
    T force_z = c.finger_force.z() + c.floor_tangential_force.z();
    force_z += c.floor_normal_force;
    xdot[L.position[2]] = x[L.velocity[2]];
    xdot[L.velocity[2]] = force_z / p.ball.mass - p.gravity;
    if (contacts != nullptr) *contacts = c;
    return;
  }
  const PhysicalState<T> s = Unpack(model, t, x);
  const ContactState<T> c = EvaluateContacts(model, mode, s);
  const double r = p.ball.radius;

  // Seed eq. (1): translational and rotational dynamics of the sphere.
  Vec3<T> force = c.finger_force + c.floor_tangential_force;
  force.z() += c.floor_normal_force;
  const Vec3<T> floor_lever(T(0), T(0), T(-r));
  const Vec3<T> finger_lever = -r * c.finger_normal_world;
  // Normal forces pass through the centre; only tangential forces turn the ball.
  const Vec3<T> torque =
      floor_lever.cross(c.floor_tangential_force) + finger_lever.cross(c.finger_tangential_force);
  Vec3<T> acceleration = force / p.ball.mass;
  acceleration.z() -= p.gravity;
  const Vec3<T> angular_acceleration = torque / p.ball.inertia;

  for (int i = 0; i < 3; ++i) {
    if (L.position[i] >= 0) xdot[L.position[i]] = s.velocity[i];
    if (L.velocity[i] >= 0) xdot[L.velocity[i]] = acceleration[i];
    if (L.angular_velocity[i] >= 0) xdot[L.angular_velocity[i]] = angular_acceleration[i];
  }
  if (L.quaternion[0] >= 0) {
    // dq/dt = 1/2 [0, w] (x) q, with w in world axes (left multiplication).
    const Vec3<T>& w = s.angular_velocity;
    const T qw = s.quaternion[0];
    const Vec3<T> qv(s.quaternion[1], s.quaternion[2], s.quaternion[3]);
    const Vec3<T> dqv = 0.5 * (qw * w + w.cross(qv));
    xdot[L.quaternion[0]] = -0.5 * w.dot(qv);
    for (int i = 0; i < 3; ++i) xdot[L.quaternion[i + 1]] = dqv[i];
  }
  if (L.angle_x >= 0) xdot[L.angle_x] = s.angular_velocity.x();
  // Bristle states evolve in contact and are frozen in flight.
  for (int i = 0; i < 2; ++i) {
    if (L.floor_bristle[i] >= 0) {
      xdot[L.floor_bristle[i]] = mode.floor ? c.floor_bristle_rate[i] : T(0);
    }
    if (L.finger_bristle[i] >= 0) {
      xdot[L.finger_bristle[i]] = mode.finger ? c.finger_bristle_rate[i] : T(0);
    }
  }
  if (L.HasImpedanceHand()) {
    // Cartesian impedance on the hand mass; the ball pushes back through the
    // massless finger with -finger_force.
    const ImpedanceParams& imp = p.hand.impedance;
    const HandPose<T>& cmd = s.hand_command;
    for (int i = 0; i < 3; ++i) {
      if (L.hand_position[i] < 0) continue;
      xdot[L.hand_position[i]] = s.hand.velocity[i];
      xdot[L.hand_velocity[i]] =
          ImpedanceAcceleration(imp, cmd.position[i], cmd.velocity[i], cmd.acceleration[i],
                                s.hand.position[i], s.hand.velocity[i]) -
          c.finger_force[i] / imp.mass;
    }
  }
  if (L.HasCommandedHand()) {
    const ServoParams& servo = p.hand.servo;
    for (int k = 0; k < kNumHandCoordinates; ++k) {
      if (L.setpoint[k] < 0) continue;
      const T& q = x[L.servo_position[k]];
      const T& q_dot = x[L.servo_rate[k]];
      xdot[L.servo_position[k]] = q_dot;
      xdot[L.servo_rate[k]] = ServoAcceleration(servo, x[L.setpoint[k]], q, q_dot);
      xdot[L.setpoint[k]] = T(0);  // held between samples (zero-order hold)
    }
  }
  if (contacts != nullptr) *contacts = c;
}

double MechanicalEnergy(const DribbleModel& model, const ContactMode& mode, double t,
                        const double* x) {
  const ModelParams& p = model.params();
  const PhysicalState<double> s = Unpack(model, t, x);
  const ContactState<double> c = EvaluateContacts(model, mode, s);
  return 0.5 * p.ball.mass * s.velocity.squaredNorm() +
         0.5 * p.ball.inertia * s.angular_velocity.squaredNorm() +
         p.ball.mass * p.gravity * s.position.z() + c.floor_elastic_energy +
         c.finger_elastic_energy;
}

DRIBBLE_DYNAMICS_INSTANTIATE(, double)
DRIBBLE_DYNAMICS_INSTANTIATE(, Dual<1>)
DRIBBLE_DYNAMICS_INSTANTIATE(, SmallAutoDiff)
DRIBBLE_DYNAMICS_INSTANTIATE(, MediumAutoDiff)
DRIBBLE_DYNAMICS_INSTANTIATE(, AutoDiff)

}  // namespace dribble
