// What the URDF and the MJCF writers share (cli/simulator_writers.h).
#include "cli/simulator_writers.h"

#include <sstream>

#include "cli/output_writers.h"

namespace dribble {

std::string ChainDescription(const FingerPart& part, const PseudoRigidBodyChain& chain,
                             const std::string& indent) {
  std::ostringstream out;
  out << "dribble export: the finger (" << part.material << ", b = " << FormatFull(part.width)
      << " m, h = " << FormatFull(part.thickness) << " m, L = " << FormatFull(part.free_length)
      << " m) as a pseudo-rigid-body chain of " << chain.joints.size()
      << " links (docs/simulator_export.md).\n"
      << indent
      << "Strip frame: x along the strip from the clamp edge (frame mount), y across the\n"
      << indent << "width, z through the thickness; bending about y. Contact point a = "
      << FormatFull(chain.contact_position) << " m (frame contact):\n"
      << indent << "static stiffness 3 E I / a^3 = "
      << FormatFull(CantileverStiffness(chain.flexural_rigidity, chain.contact_position))
      << " N/m, damping " << FormatFull(chain.contact_damping) << " N s/m, first frequency "
      << FormatFull(chain.first_frequency) << " Hz.";
  return out.str();
}

}  // namespace dribble
