#pragma once
/// `dribble validate STUDY`: checks a study and prints every problem.
#include <ostream>
#include <string>

namespace dribble {

int RunValidate(const std::string& study_path, bool json, std::ostream& out, std::ostream& err);

}  // namespace dribble
