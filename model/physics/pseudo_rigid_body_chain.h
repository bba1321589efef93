#pragma once
/// The finger as a pseudo-rigid-body chain, for rigid-body simulators
/// (URDF, MJCF; docs/simulator_export.md): n rigid links joined by n
/// torsional springs, the pseudo-rigid-body model of Howell (Compliant
/// Mechanisms, 2001, ch. 5) discretised as Hencky's bar chain (1920).
///
/// Strip frame: x along the strip from the clamp edge (x = 0) to the tip
/// (x = L), y across the width b, z through the thickness h. The strip bends
/// in the x-z plane; every joint turns about y.
///
/// Layout: the free length is cut into segments, m of equal length on
/// [0, a] and n - m of equal length on [a, L] (m = round(n a / L) within
/// [1, n - 1], so that a segment ends at the contact point a; one link has
/// the one segment [0, a]); each segment's compliance is
/// lumped into a joint at its midpoint s_i (the midpoint rule of the
/// beam's compliance integral, second-order accurate). The rigid links run
/// between consecutive joints; link 0, from the clamp to the first joint, is
/// welded to the mount. All joint stiffnesses are k_i = c E I / l_i with one
/// factor c chosen so that the chain's static stiffness at a,
/// 1 / sum_{s_i < a} (a - s_i)^2 / k_i, is 3 E I / a^3 exactly.
#include <vector>

#include "model/physics/finger.h"

namespace dribble {

/// The most links an export may ask for: past a few dozen links the first
/// frequency does not change in its fourth digit (docs/simulator_export.md),
/// the files grow by about 1.5 kB a link, and the MJCF's bodies nest one
/// level a link, far below XML parsers' depth limits (tinyxml2's 500).
constexpr int kMaxChainLinks = 200;

/// One rigid link: a box l x b x h of the strip.
struct ChainLink {
  double start = 0.0;       ///< [m] arc length of its proximal end (its joint, or the clamp)
  double length = 0.0;      ///< [m]
  double mass = 0.0;        ///< rho b h length [kg]
  double inertia_xx = 0.0;  ///< [kg m^2] about its centre, m (b^2 + h^2) / 12
  double inertia_yy = 0.0;  ///< m (l^2 + h^2) / 12, the bending axis
  double inertia_zz = 0.0;  ///< m (l^2 + b^2) / 12
};

/// One torsional spring-damper between link i and link i + 1.
struct ChainJoint {
  double position = 0.0;        ///< s_i [m] from the clamp edge
  double stiffness = 0.0;       ///< k_i [N m / rad]
  double damping = 0.0;         ///< c_i [N m s / rad]
  double angle_limit = 0.0;     ///< [rad] where the strip there reaches its allowable stress
  double velocity_limit = 0.0;  ///< [rad/s] 2 pi f1 angle_limit, the first mode at that amplitude
};

struct PseudoRigidBodyChain {
  std::vector<ChainLink> links;    ///< n + 1; links[0] is welded to the mount
  std::vector<ChainJoint> joints;  ///< n; joints[i] carries links[i + 1]
  int contact_link = 0;            ///< the link that holds the contact point
  double contact_position = 0.0;   ///< a [m]
  double width = 0.0;              ///< b [m]
  double thickness = 0.0;          ///< h [m]
  double flexural_rigidity = 0.0;  ///< E I [N m^2]
  double stiffness_factor = 0.0;   ///< c of k_i = c E I / l_i [-]
  double effort_limit = 0.0;       ///< allowable bending moment sigma_allow b h^2 / 6 [N m]
  double contact_damping = 0.0;    ///< linear damping at a the joints reproduce [N s/m]
  double first_frequency = 0.0;    ///< the chain's first natural frequency [Hz]
  double highest_frequency = 0.0;  ///< its highest [Hz] (bounds an explicit time step)
};

/// The chain of `finger` with `links` moving links (1..kMaxChainLinks).
/// Damping: the finger's Hunt-Crossley term lambda d d_dot, linearised at
/// `reference_deflection` [m] (>= 0), is the contact damping
/// c_a = lambda d_ref; the joints get the stiffness-proportional
/// c_i = k_i c_a / K, which gives c_a at the contact point. Throws
/// std::invalid_argument for a finger that fails Validate or an
/// out-of-range count or deflection.
PseudoRigidBodyChain MakePseudoRigidBodyChain(const FingerParams& finger, int links,
                                              double reference_deflection);

/// The chain's static compliance at arc length x: sum_{s_i < x} (x - s_i)^2 / k_i [m/N].
double ChainCompliance(const PseudoRigidBodyChain& chain, double x);

/// The chain's natural frequencies [Hz], ascending: the small-angle
/// eigenproblem K q = w^2 M q in the joint angles, with each link's mass
/// and its inertia about y (what a simulator integrates).
std::vector<double> ChainNaturalFrequencies(const PseudoRigidBodyChain& chain);

}  // namespace dribble
