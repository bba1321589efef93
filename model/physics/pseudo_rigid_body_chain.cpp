#include "model/physics/pseudo_rigid_body_chain.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace dribble {

namespace {

// Segment ends: m equal segments on [0, a] and n - m on [a, L], so that one
// ends at the contact point (m = n for a contact at the tip). One link
// has the one segment [0, a]: its joint at a / 2 is before the contact
// point wherever that is, and its link runs on to the tip.
std::vector<double> SegmentEnds(int n, double a, double length) {
  int m = n;
  if (n > 1 && a < length) {
    m = std::clamp(static_cast<int>(std::lround(n * a / length)), 1, n - 1);
  }
  std::vector<double> ends;
  for (int i = 0; i <= m; ++i) ends.push_back(a * i / m);
  for (int i = 1; i <= n - m; ++i) ends.push_back(a + (length - a) * i / (n - m));
  return ends;
}

ChainLink Box(double start, double end, const FingerParams& f) {
  ChainLink link;
  link.start = start;
  link.length = end - start;
  link.mass = f.material.density * f.width * f.thickness * link.length;
  const double b2 = f.width * f.width, h2 = f.thickness * f.thickness;
  const double l2 = link.length * link.length;
  link.inertia_xx = link.mass * (b2 + h2) / 12.0;
  link.inertia_yy = link.mass * (l2 + h2) / 12.0;
  link.inertia_zz = link.mass * (l2 + b2) / 12.0;
  return link;
}

void CheckInput(const FingerParams& finger, int links, double reference_deflection) {
  const ValidationReport report = Validate(finger);
  if (!report.ok()) {
    throw std::invalid_argument("pseudo-rigid-body chain: invalid finger: " +
                                report.problems().front().ToString());
  }
  if (links < 1 || links > kMaxChainLinks) {
    throw std::invalid_argument("pseudo-rigid-body chain: links must be in [1, " +
                                std::to_string(kMaxChainLinks) + "], got " + std::to_string(links));
  }
  if (!(reference_deflection >= 0.0) || !std::isfinite(reference_deflection)) {
    throw std::invalid_argument("pseudo-rigid-body chain: reference deflection must be >= 0");
  }
}

// Joints at the segment midpoints with k_i = E I / l_i, and the links between them.
void Lay(const FingerParams& f, int n, PseudoRigidBodyChain* chain) {
  const std::vector<double> ends = SegmentEnds(n, f.contact_position, f.length);
  for (int i = 0; i < n; ++i) {
    ChainJoint joint;
    joint.position = 0.5 * (ends[i] + ends[i + 1]);
    joint.stiffness = chain->flexural_rigidity / (ends[i + 1] - ends[i]);
    chain->joints.push_back(joint);
  }
  double start = 0.0;
  for (const ChainJoint& joint : chain->joints) {
    chain->links.push_back(Box(start, joint.position, f));
    if (joint.position < f.contact_position) ++chain->contact_link;
    start = joint.position;
  }
  chain->links.push_back(Box(start, f.length, f));
}

// Stiffness factor, damping and limits, once the joints are laid.
void Tune(const FingerParams& f, double reference_deflection, PseudoRigidBodyChain* chain) {
  const double a = f.contact_position;
  const double exact = a * a * a / (3.0 * chain->flexural_rigidity);
  chain->stiffness_factor = ChainCompliance(*chain, a) / exact;
  const double contact_stiffness = 1.0 / exact;
  chain->contact_damping = f.damping * reference_deflection;
  const double tau = chain->contact_damping / contact_stiffness;
  chain->effort_limit = f.material.yield_strength * f.width * f.thickness * f.thickness / 6.0;
  for (ChainJoint& joint : chain->joints) {
    joint.stiffness *= chain->stiffness_factor;
    joint.damping = tau * joint.stiffness;
    joint.angle_limit = chain->effort_limit / joint.stiffness;
  }
  const std::vector<double> frequencies = ChainNaturalFrequencies(*chain);
  chain->first_frequency = frequencies.front();
  chain->highest_frequency = frequencies.back();
  for (ChainJoint& joint : chain->joints) {
    joint.velocity_limit = 2.0 * M_PI * chain->first_frequency * joint.angle_limit;
  }
}

// The small-angle mass matrix in the joint angles q: link l turns with every
// joint before it, so its centre moves by sum_j q_j (x_c - s_j) and it
// rotates by sum_j q_j.
Eigen::MatrixXd MassMatrix(const PseudoRigidBodyChain& chain) {
  const auto n = static_cast<Eigen::Index>(chain.joints.size());
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index l = 1; l <= n; ++l) {
    const ChainLink& link = chain.links[static_cast<std::size_t>(l)];
    Eigen::VectorXd arm = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd rotation = Eigen::VectorXd::Zero(n);
    for (Eigen::Index j = 0; j < l; ++j) {
      arm(j) = link.start + 0.5 * link.length - chain.joints[static_cast<std::size_t>(j)].position;
      rotation(j) = 1.0;
    }
    mass += link.mass * arm * arm.transpose() + link.inertia_yy * rotation * rotation.transpose();
  }
  return mass;
}

}  // namespace

PseudoRigidBodyChain MakePseudoRigidBodyChain(const FingerParams& finger, int links,
                                              double reference_deflection) {
  CheckInput(finger, links, reference_deflection);
  PseudoRigidBodyChain chain;
  chain.contact_position = finger.contact_position;
  chain.width = finger.width;
  chain.thickness = finger.thickness;
  chain.flexural_rigidity = FlexuralRigidity(finger);
  Lay(finger, links, &chain);
  Tune(finger, reference_deflection, &chain);
  return chain;
}

double ChainCompliance(const PseudoRigidBodyChain& chain, double x) {
  double compliance = 0.0;
  for (const ChainJoint& joint : chain.joints) {
    if (joint.position < x) {
      compliance += (x - joint.position) * (x - joint.position) / joint.stiffness;
    }
  }
  return compliance;
}

std::vector<double> ChainNaturalFrequencies(const PseudoRigidBodyChain& chain) {
  const auto n = static_cast<Eigen::Index>(chain.joints.size());
  Eigen::MatrixXd stiffness = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    stiffness(j, j) = chain.joints[static_cast<std::size_t>(j)].stiffness;
  }
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(stiffness,
                                                                         MassMatrix(chain));
  std::vector<double> frequencies;
  for (Eigen::Index i = 0; i < n; ++i) {
    frequencies.push_back(std::sqrt(std::max(solver.eigenvalues()(i), 0.0)) / (2.0 * M_PI));
  }
  return frequencies;
}

}  // namespace dribble
