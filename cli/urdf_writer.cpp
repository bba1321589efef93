// PartToUrdf (cli/simulator_writers.h): the chain as a ROS robot description.
#include <sstream>

#include "cli/output_writers.h"
#include "cli/simulator_writers.h"

namespace dribble {

namespace {

std::string Box(const ChainLink& link, const PseudoRigidBodyChain& chain) {
  return "<origin xyz=\"" + FormatFull(0.5 * link.length) +
         " 0 0\" rpy=\"0 0 0\"/><geometry><box size=\"" + FormatFull(link.length) + " " +
         FormatFull(chain.width) + " " + FormatFull(chain.thickness) + "\"/></geometry>";
}

void Link(const std::string& name, const ChainLink& link, const PseudoRigidBodyChain& chain,
          std::ostream& out) {
  out << "  <link name=\"" << name << "\">\n"
      << "    <inertial>\n"
      << "      <origin xyz=\"" << FormatFull(0.5 * link.length) << " 0 0\" rpy=\"0 0 0\"/>\n"
      << "      <mass value=\"" << FormatFull(link.mass) << "\"/>\n"
      << "      <inertia ixx=\"" << FormatFull(link.inertia_xx) << "\" ixy=\"0\" ixz=\"0\" iyy=\""
      << FormatFull(link.inertia_yy) << "\" iyz=\"0\" izz=\"" << FormatFull(link.inertia_zz)
      << "\"/>\n"
      << "    </inertial>\n"
      << "    <visual>" << Box(link, chain) << "</visual>\n"
      << "    <collision>" << Box(link, chain) << "</collision>\n"
      << "  </link>\n";
}

void Fixed(const std::string& name, const std::string& parent, const std::string& child, double x,
           std::ostream& out) {
  out << "  <joint name=\"" << name << "\" type=\"fixed\">\n"
      << "    <parent link=\"" << parent << "\"/>\n    <child link=\"" << child << "\"/>\n"
      << "    <origin xyz=\"" << FormatFull(x) << " 0 0\" rpy=\"0 0 0\"/>\n  </joint>\n";
}

void Revolute(std::size_t i, const PseudoRigidBodyChain& chain, std::ostream& out) {
  const ChainJoint& j = chain.joints[i];
  const double offset = j.position - chain.links[i].start;
  out << "  <!-- joint_" << i + 1 << ": torsional spring k = " << FormatFull(j.stiffness)
      << " N m/rad at s = " << FormatFull(j.position) << " m (see its gazebo block) -->\n"
      << "  <joint name=\"joint_" << i + 1 << "\" type=\"revolute\">\n"
      << "    <parent link=\"link_" << i << "\"/>\n    <child link=\"link_" << i + 1 << "\"/>\n"
      << "    <origin xyz=\"" << FormatFull(offset) << " 0 0\" rpy=\"0 0 0\"/>\n"
      << "    <axis xyz=\"0 1 0\"/>\n"
      << "    <limit lower=\"" << FormatFull(-j.angle_limit) << "\" upper=\""
      << FormatFull(j.angle_limit) << "\" effort=\"" << FormatFull(chain.effort_limit)
      << "\" velocity=\"" << FormatFull(j.velocity_limit) << "\"/>\n"
      << "    <dynamics damping=\"" << FormatFull(j.damping) << "\" friction=\"0\"/>\n"
      << "  </joint>\n";
}

void Springs(const PseudoRigidBodyChain& chain, std::ostream& out) {
  for (std::size_t i = 0; i < chain.joints.size(); ++i) {
    out << "  <gazebo reference=\"joint_" << i + 1 << "\">\n"
        << "    <springStiffness>" << FormatFull(chain.joints[i].stiffness)
        << "</springStiffness>\n    <springReference>0</springReference>\n  </gazebo>\n";
  }
}

void Header(const FingerPart& part, const PseudoRigidBodyChain& chain, std::ostream& out) {
  out << "<?xml version=\"1.0\"?>\n<!-- " << ChainDescription(part, chain, "     ") << "\n"
      << "     URDF has no springs: each joint's stiffness is in its <gazebo> block. -->\n"
      << "<robot name=\"dribble_finger\">\n  <link name=\"mount\"/>\n";
}

}  // namespace

std::string PartToUrdf(const FingerPart& part, const PseudoRigidBodyChain& chain) {
  std::ostringstream out;
  Header(part, chain, out);
  Fixed("mount_joint", "mount", "link_0", 0.0, out);
  for (std::size_t i = 0; i < chain.links.size(); ++i) {
    Link("link_" + std::to_string(i), chain.links[i], chain, out);
    if (i < chain.joints.size()) Revolute(i, chain, out);
  }
  const auto k = static_cast<std::size_t>(chain.contact_link);
  Fixed("contact_joint", "link_" + std::to_string(k), "contact",
        chain.contact_position - chain.links[k].start, out);
  out << "  <link name=\"contact\"/>\n";
  Springs(chain, out);
  out << "</robot>\n";
  return out.str();
}

}  // namespace dribble
