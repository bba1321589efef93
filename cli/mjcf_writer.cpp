// PartToMjcf (cli/simulator_writers.h): the chain as a MuJoCo model.
#include <algorithm>
#include <sstream>

#include "cli/output_writers.h"
#include "cli/simulator_writers.h"

namespace dribble {

namespace {

// Nested bodies are indented by depth, up to a cap, so that a long chain's
// file grows linearly with its links.
std::string Indent(std::size_t depth) {
  return std::string(2 * std::min<std::size_t>(depth, 8), ' ');
}

std::string Vec(double x, double y, double z) {
  return FormatFull(x) + " " + FormatFull(y) + " " + FormatFull(z);
}

void Body(std::size_t i, const PseudoRigidBodyChain& chain, std::ostream& out) {
  const ChainLink& link = chain.links[i];
  const std::string pad = Indent(i + 2);
  const double offset = i == 0 ? 0.0 : link.start - chain.links[i - 1].start;
  out << pad << "<body name=\"link_" << i << "\" pos=\"" << Vec(offset, 0, 0) << "\">\n";
  if (i > 0) {
    const ChainJoint& j = chain.joints[i - 1];
    out << pad << "  <joint name=\"joint_" << i << "\" type=\"hinge\" pos=\"0 0 0\" axis=\"0 1 0\""
        << " stiffness=\"" << FormatFull(j.stiffness) << "\" damping=\"" << FormatFull(j.damping)
        << "\" springref=\"0\" limited=\"true\" range=\"" << FormatFull(-j.angle_limit) << " "
        << FormatFull(j.angle_limit) << "\"/>\n";
  }
  out << pad << "  <inertial pos=\"" << Vec(0.5 * link.length, 0, 0) << "\" mass=\""
      << FormatFull(link.mass) << "\" diaginertia=\""
      << Vec(link.inertia_xx, link.inertia_yy, link.inertia_zz) << "\"/>\n"
      << pad << "  <geom name=\"link_" << i << "\" type=\"box\" pos=\""
      << Vec(0.5 * link.length, 0, 0) << "\" size=\""
      << Vec(0.5 * link.length, 0.5 * chain.width, 0.5 * chain.thickness) << "\"/>\n";
  if (i == 0) out << pad << "  <site name=\"mount\" pos=\"0 0 0\" size=\"0.002\"/>\n";
  if (static_cast<int>(i) == chain.contact_link) {
    out << pad << "  <site name=\"contact\" pos=\""
        << Vec(chain.contact_position - link.start, 0, 0) << "\" size=\"0.002\"/>\n";
  }
}

void Header(const FingerPart& part, const PseudoRigidBodyChain& chain, std::ostream& out) {
  out << "<mujoco model=\"dribble_finger\">\n"
      << "  <!-- " << ChainDescription(part, chain, "       ") << " -->\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      << "  <option timestep=\"" << FormatFull(0.1 / chain.highest_frequency) << "\"/>\n"
      << "  <worldbody>\n";
}

}  // namespace

std::string PartToMjcf(const FingerPart& part, const PseudoRigidBodyChain& chain) {
  std::ostringstream out;
  Header(part, chain, out);
  for (std::size_t i = 0; i < chain.links.size(); ++i) Body(i, chain, out);
  for (std::size_t i = chain.links.size(); i-- > 0;) out << Indent(i + 2) << "</body>\n";
  out << "  </worldbody>\n</mujoco>\n";
  return out.str();
}

}  // namespace dribble
