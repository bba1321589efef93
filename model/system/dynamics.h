#pragma once
/// The right-hand side of the hybrid system, written once and templated on the
/// scalar type (double, or Dual numbers for exact Jacobians, saltation matrices
/// and sensitivities). Explicitly instantiated in dynamics.cpp.
#include "model/core/scalar.h"
#include "model/system/contact_mode.h"
#include "model/system/dribble_model.h"

namespace dribble {

/// Full physical state reconstructed from a (possibly reduced) state vector.
template <class T>
struct PhysicalState {
  Vec3<T> position, velocity, angular_velocity;  ///< ball, world frame
  Eigen::Matrix<T, 4, 1> quaternion;             ///< w, x, y, z (dof 6; else from angle_x)
  Vec2<T> floor_bristle, finger_bristle;
  HandPose<T> hand;  ///< actual hand pose (command, or impedance state)
  HandPose<T> hand_command;
};

/// Contact kinematics and forces at one instant. Forces act on the ball.
template <class T>
struct ContactState {
  // Floor
  T floor_penetration{0}, floor_penetration_rate{0};
  T floor_normal_force{0};
  Vec3<T> floor_tangential_force = Vec3<T>::Zero();
  Vec2<T> floor_bristle_rate = Vec2<T>::Zero();
  // Finger: ball centre in the hand frame, arc length a, deflection d_H
  Vec3<T> ball_in_hand = Vec3<T>::Zero();
  T arc_length{0}, arc_length_rate{0};
  T deflection{0}, deflection_rate{0};
  T finger_stiffness{0};
  T finger_normal_force{0};
  Vec3<T> finger_force = Vec3<T>::Zero();             ///< total finger force on the ball, world
  Vec3<T> finger_normal_world = Vec3<T>::Zero();      ///< x_H in the world
  Vec3<T> finger_tangential_force = Vec3<T>::Zero();  ///< friction at the contact point, world
  Vec2<T> finger_bristle_rate = Vec2<T>::Zero();
  // Power [W]
  T hand_power{0};                    ///< finger force . hand material-point velocity
  T floor_damping_power{0};           ///< dissipated by the floor's damping term (>= 0)
  T finger_damping_power{0};          ///< dissipated by the finger's foam damping (>= 0)
  T floor_friction_power{0};          ///< work rate of floor friction on the ball (<= 0 mostly)
  T finger_friction_power{0};         ///< work rate of finger friction on the ball
  T finger_nonconservative_power{0};  ///< 1/2 K'(a) a' d^2 + slope-force residual
  T finger_elastic_energy{0};         ///< 1/2 K(a) d^2 while in contact
  T floor_elastic_energy{0};
};

/// Reconstructs the physical state from state vector x at time t.
template <class T>
PhysicalState<T> Unpack(const DribbleModel& model, const T& t, const T* x);

/// Contact kinematics, forces and powers for the given mode.
template <class T>
ContactState<T> EvaluateContacts(const DribbleModel& model, const ContactMode& mode,
                                 const PhysicalState<T>& s);

/// Whether the contacts of `model` reduce to the vertical line: 1-DoF, an
/// ideal hand of fixed (nominal) orientation. ContactsAt and
/// EvaluateDynamics then take the vertical fast path (dynamics.cpp), which
/// gives EvaluateContacts' values without its 3-D geometry.
bool HasVerticalContacts(const DribbleModel& model);

/// EvaluateContacts(model, mode, Unpack(model, t, x)), by the vertical fast
/// path where HasVerticalContacts.
template <class T>
ContactState<T> ContactsAt(const DribbleModel& model, const ContactMode& mode, const T& t,
                           const T* x);

/// dx/dt for the given mode. `contacts` (nullable) receives the contact state.
template <class T>
void EvaluateDynamics(const DribbleModel& model, const ContactMode& mode, const T& t, const T* x,
                      T* xdot, ContactState<T>* contacts = nullptr);

/// Mechanical energy of ball + contacts: kinetic + gravity + floor and finger
/// elastic energy [J] (the balance closes with the integrated powers).
double MechanicalEnergy(const DribbleModel& model, const ContactMode& mode, double t,
                        const double* x);

/// Number of energy quadratures and their meaning, in order.
inline constexpr int kNumEnergyQuadratures = 6;
/// hand work, floor damping loss, finger damping loss, floor friction work,
/// finger friction work, finger non-conservative work.
template <class T>
void EnergyRates(const ContactState<T>& c, T* qdot) {
  qdot[0] = c.hand_power;
  qdot[1] = c.floor_damping_power;
  qdot[2] = c.finger_damping_power;
  qdot[3] = c.floor_friction_power;
  qdot[4] = c.finger_friction_power;
  qdot[5] = c.finger_nonconservative_power;
}

// Explicit instantiations (dynamics.cpp) for every scalar type in use.
#define DRIBBLE_DYNAMICS_INSTANTIATE(PREFIX, T)                                                 \
  PREFIX template PhysicalState<T> Unpack(const DribbleModel&, const T&, const T*);             \
  PREFIX template ContactState<T> EvaluateContacts(const DribbleModel&, const ContactMode&,     \
                                                   const PhysicalState<T>&);                    \
  PREFIX template ContactState<T> ContactsAt(const DribbleModel&, const ContactMode&, const T&, \
                                             const T*);                                         \
  PREFIX template void EvaluateDynamics(const DribbleModel&, const ContactMode&, const T&,      \
                                        const T*, T*, ContactState<T>*);
DRIBBLE_DYNAMICS_INSTANTIATE(extern, double)
DRIBBLE_DYNAMICS_INSTANTIATE(extern, Dual<1>)
DRIBBLE_DYNAMICS_INSTANTIATE(extern, SmallAutoDiff)
DRIBBLE_DYNAMICS_INSTANTIATE(extern, MediumAutoDiff)
DRIBBLE_DYNAMICS_INSTANTIATE(extern, AutoDiff)

}  // namespace dribble
