#pragma once
/// Writing the finger for rigid-body simulators (docs/simulator_export.md):
/// its pseudo-rigid-body chain (model/physics/pseudo_rigid_body_chain.h) as
/// URDF for ROS and Gazebo and as MJCF for MuJoCo, in the strip frame of
/// that header (x along the strip from the clamp edge, y across the width,
/// z through the thickness; SI units). Link i (0..n) is "link_<i>", joint
/// i (1..n) "joint_<i>" carries link i; the clamp edge is the frame
/// "mount" and the contact point a the frame "contact", on the centre line.
#include <string>

#include "model/physics/pseudo_rigid_body_chain.h"
#include "optim/finger_part.h"

namespace dribble {

/// The comment both files open with: the part, the frame and the chain's
/// contact stiffness, damping and f1; lines after the first start with `indent`.
std::string ChainDescription(const FingerPart& part, const PseudoRigidBodyChain& chain,
                             const std::string& indent);

/// URDF: link "mount" (the root, no mass), fixed to link_0 (the clamped
/// stub); revolute joints about y with <limit> (effort: the allowable
/// moment, lower/upper: the angle at which the strip reaches its
/// allowable stress, velocity: the first mode at that amplitude) and
/// <dynamics damping friction="0">; links with <inertial>, <visual> and
/// <collision> boxes; link "contact" fixed at a. URDF has no spring: each
/// joint's stiffness is in a <gazebo reference="joint_i"> block
/// (springStiffness, springReference 0, read by Gazebo's URDF-to-SDF
/// converter) and repeated in a comment before the joint.
std::string PartToUrdf(const FingerPart& part, const PseudoRigidBodyChain& chain);

/// MJCF: nested bodies link_0 (welded to the world at the clamp, site
/// "mount") ... link_n, each hinge joint about y with stiffness, damping,
/// springref 0 and range; each body with <inertial> and a box geom; site
/// "contact" at a; angles in radians, the timestep a tenth of the chain's
/// highest period.
std::string PartToMjcf(const FingerPart& part, const PseudoRigidBodyChain& chain);

}  // namespace dribble
