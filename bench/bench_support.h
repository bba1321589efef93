#pragma once
/// Shared by the benchmarks: the shipped studies, loaded once per benchmark.
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "cli/study.h"

namespace dribble::bench {

inline Study LoadShippedStudy(const std::string& name) {
  const char* env = std::getenv("DRIBBLE_SOURCE_DIR");
  const std::string dir = env ? env : DRIBBLE_SOURCE_DIR_DEFAULT;
  StudyParseResult parsed = LoadStudy(dir + "/studies/" + name);
  if (!parsed.ok()) throw std::runtime_error(parsed.report.ToString());
  return parsed.study;
}

}  // namespace dribble::bench
