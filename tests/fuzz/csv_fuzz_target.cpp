#include "tests/fuzz/csv_fuzz_target.h"

#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/trajectory_csv.h"
#include "model/physics/hand.h"

namespace dribble::fuzz {

CsvFuzzResult RunCsvFuzzInput(const std::string& bytes) {
  std::istringstream in(bytes);
  const TrajectoryCsvResult csv = ParseTrajectoryCsv(in, "fuzz.csv");
  // Messages are printed as JSON by `validate --json`: dump() throws on
  // text that is not UTF-8.
  nlohmann::json(csv.errors).dump();
  CsvFuzzResult result;
  result.read = csv.ok();
  if (!csv.ok()) return result;
  HandParams hand;
  hand.trajectory.type = TrajectoryType::kCsv;
  hand.trajectory.csv = csv.trajectory;
  result.accepted = Validate(hand).ok();
  if (result.accepted) HandTrajectory trajectory(hand.trajectory, {0.0, 0.0});
  return result;
}

}  // namespace dribble::fuzz
