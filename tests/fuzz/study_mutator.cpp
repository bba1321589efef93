// Structure-aware mutations for the study fuzzer. Byte mutations of a study
// mostly break its JSON syntax, so they test the JSON parser and rarely reach
// the validators behind it. Half the time, an input that parses is instead
// changed as a document: one value replaced by an edge-case number, another
// type or a value from elsewhere in the study, a key removed or added, an
// array grown or emptied. The result is valid JSON that reaches every rule.
// The other half, and for inputs that do not parse, libFuzzer's own byte
// mutations run.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

using nlohmann::json;

// Every value of the document, as JSON pointers ("/model/finger/width").
void CollectPointers(const json& value, const json::json_pointer& at,
                     std::vector<json::json_pointer>* out) {
  out->push_back(at);
  if (value.is_object()) {
    for (const auto& item : value.items()) CollectPointers(item.value(), at / item.key(), out);
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) CollectPointers(value[i], at / i, out);
  }
}

// Numbers where rules and conversions break: zero and its sign, the ends of
// int, long and double, the smallest subnormal, integers past 2^53.
json EdgeNumber(std::mt19937& rng) {
  static const std::vector<json> numbers = {json(0),
                                            json(-0.0),
                                            json(1),
                                            json(-1),
                                            json(0.5),
                                            json(1e-12),
                                            json(-1e-12),
                                            json(1e300),
                                            json(-1e300),
                                            json(std::numeric_limits<double>::max()),
                                            json(std::numeric_limits<double>::lowest()),
                                            json(std::numeric_limits<double>::denorm_min()),
                                            json(2147483647),
                                            json(2147483648LL),
                                            json(-2147483649LL),
                                            json(9007199254740993LL),
                                            json(std::numeric_limits<std::int64_t>::max()),
                                            json(std::numeric_limits<std::uint64_t>::max()),
                                            json(1e20),
                                            json(3.0),
                                            json(200000),
                                            json(1e-300)};
  return numbers[rng() % numbers.size()];
}

json OtherType(std::mt19937& rng) {
  switch (rng() % 6) {
    case 0:
      return json(nullptr);
    case 1:
      return json(rng() % 2 == 0);
    case 2:
      return json("");
    case 3:
      return json::array();
    case 4:
      return json::object();
    default:
      return json("C75S");
  }
}

// Keys that the study format reads in some section; added where they may
// not belong, they test the unknown-key checks and the sections' rules.
const std::vector<std::string>& KnownKeys() {
  static const std::vector<std::string> keys = {
      "model",     "initial_state", "solver",       "simulate",     "poincare",
      "sweep",     "optimize",      "export",       "controller",   "variables",
      "objective", "constraints",   "pareto",       "robustness",   "spreads",
      "metrics",   "second",        "param",        "from",         "to",
      "steps",     "log",           "path",         "lower",        "upper",
      "initial",   "metric",        "goal",         "scale",        "weight",
      "type",      "file",          "restitution",  "material",     "impedance",
      "friction",  "mount",         "perturbation", "section_time", "dof"};
  return keys;
}

void MutateDocument(json* doc, std::mt19937& rng) {
  std::vector<json::json_pointer> pointers;
  CollectPointers(*doc, json::json_pointer(), &pointers);
  const json::json_pointer target = pointers[rng() % pointers.size()];
  json& value = (*doc)[target];
  switch (rng() % 8) {
    case 0:
      value = EdgeNumber(rng);
      break;
    case 1:
      value = OtherType(rng);
      break;
    case 2:
      value = (*doc)[pointers[rng() % pointers.size()]];
      break;  // copy from elsewhere
    case 3:
      if (value.is_number()) {
        const double factors[] = {-1.0, 10.0, 0.1, 1e6, 1e-6, 1.0 + 1e-15};
        value = value.get<double>() * factors[rng() % 6];
      } else {
        value = EdgeNumber(rng);
      }
      break;
    case 4:  // remove the value from its parent (or empty the root)
      if (target.empty()) {
        value = json::object();
      } else {
        json& parent = (*doc)[target.parent_pointer()];
        if (parent.is_object())
          parent.erase(target.back());
        else if (parent.is_array())
          parent.erase(parent.begin() + std::stol(target.back()));
      }
      break;
    case 5:  // add a known key with a value from elsewhere
      if (value.is_object()) {
        value[KnownKeys()[rng() % KnownKeys().size()]] = (*doc)[pointers[rng() % pointers.size()]];
      } else {
        value = json::object();
      }
      break;
    case 6:  // grow or empty an array
      if (value.is_array() && !value.empty() && rng() % 2 == 0) {
        value.push_back(value[rng() % value.size()]);
      } else if (value.is_array()) {
        value = json::array();
      } else {
        value = json::array({value});
      }
      break;
    default:
      if (value.is_string()) {
        const std::string texts[] = {"",
                                     "x",
                                     "ipopt",
                                     "LN_COBYLA",
                                     "GN_ISRES+LN_COBYLA",
                                     "finger.thickness",
                                     "finger.area_moment",
                                     "apex_height",
                                     "hand.trajectory.period",
                                     "csv",
                                     "impedance",
                                     "../x.csv",
                                     std::string(300, 'a')};
        value = texts[rng() % 13];
      } else {
        value = OtherType(rng);
      }
      break;
  }
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned int seed) {
  std::mt19937 rng(seed);
  if (rng() % 2 == 0) return LLVMFuzzerMutate(data, size, max_size);
  json doc = json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return LLVMFuzzerMutate(data, size, max_size);
  const int mutations = 1 + static_cast<int>(rng() % 3);
  for (int i = 0; i < mutations; ++i) MutateDocument(&doc, rng);
  // dump() of a non-finite double writes null: still JSON.
  const std::string text = doc.dump(rng() % 2 == 0 ? -1 : 2);
  if (text.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, text.data(), text.size());
  return text.size();
}
