// The study schema (studies/study.schema.json, for editors), the study
// reader (cli/study.cpp) and the format's documentation
// (docs/study_format.md) describe the same keys: every key the schema lists
// with a default is read (not refused as unknown), its default is a valid
// value, and the documentation names it.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/study.h"
#include "test_support.h"

namespace dribble {
namespace {

using nlohmann::json;

struct SchemaLeaf {
  std::string path;  ///< dotted, e.g. "solver.rtol"
  json default_value;
};

// Every property of the schema with a default, below `node`; alternatives
// (oneOf: the material by name or object, the hand trajectory by type) and
// the members of optional groups with required members that the default
// study leaves out (the floor's restitution instead of its damping) are
// left to study_test, which reads each of them. `in_study`: the default
// study's value at `path` (nullptr: absent).
void CollectLeaves(const json& node, const std::string& path, const json* in_study,
                   std::vector<SchemaLeaf>* out) {
  if (node.contains("properties")) {
    if (in_study == nullptr && node.contains("required")) return;
    for (const auto& [key, child] : node["properties"].items()) {
      const json* below = in_study != nullptr && in_study->is_object() && in_study->contains(key)
                              ? &(*in_study)[key]
                              : nullptr;
      CollectLeaves(child, path.empty() ? key : path + "." + key, below, out);
    }
    return;
  }
  if (node.contains("default") && !node.contains("oneOf")) out->push_back({path, node["default"]});
}

json ReadJson(const std::string& relative) {
  std::ifstream in(testing::SourceDir() + "/" + relative);
  return json::parse(in);
}

std::vector<SchemaLeaf> Leaves() {
  std::vector<SchemaLeaf> leaves;
  const json study = ReadJson("studies/default.json");
  CollectLeaves(ReadJson("studies/study.schema.json"), "", &study, &leaves);
  return leaves;
}

// The default study with `leaf` set to its schema default.
StudyParseResult ParseWithDefault(const SchemaLeaf& leaf) {
  json study = ReadJson("studies/default.json");
  std::string slashed = leaf.path;
  for (char& c : slashed) {
    if (c == '.') c = '/';
  }
  study[json::json_pointer("/" + slashed)] = leaf.default_value;
  return ParseStudy(study, testing::SourceDir() + "/studies");
}

TEST(SchemaConsistency, TheSchemaListsTheSolverKeysOfThisVersion) {
  // The keys added with the ERK back-end, the error control and the guard
  // watch (the drift this test was written for).
  std::vector<std::string> paths;
  for (const SchemaLeaf& leaf : Leaves()) paths.push_back(leaf.path);
  for (const char* key :
       {"solver.method", "solver.sensitivity_error_control", "solver.sensitivity_rtol",
        "solver.sensitivity_atol", "solver.energy_error_control", "solver.energy_rtol",
        "solver.energy_atol", "solver.guard_watch_fraction"}) {
    EXPECT_NE(std::find(paths.begin(), paths.end(), key), paths.end()) << key;
  }
  const json method =
      ReadJson("studies/study.schema.json")["properties"]["solver"]["properties"]["method"];
  EXPECT_EQ(method["enum"], json({"auto", "erk", "adams", "bdf"}));
}

template <class Enum, std::size_t N>
json NamesOf(const EnumName<Enum> (&table)[N]) {
  json names = json::array();
  for (const EnumName<Enum>& entry : table) names.push_back(entry.name);
  return names;
}

// Each enum's name table is what the reader accepts and ToString writes;
// the schema's list of a key's values must be that table, in its order.
TEST(SchemaConsistency, EachSchemaEnumIsItsNameTable) {
  const json schema = ReadJson("studies/study.schema.json")["properties"];
  const auto values = [&](const std::string& pointer) {
    return schema[json::json_pointer(pointer)]["enum"];
  };
  EXPECT_EQ(values("/model/properties/floor/properties/law"), NamesOf(kNormalContactLawNames));
  EXPECT_EQ(values("/model/properties/hand/properties/model"), NamesOf(kHandModelTypeNames));
  EXPECT_EQ(values("/solver/properties/method"), NamesOf(kIntegrationMethodNames));
  EXPECT_EQ(values("/poincare/properties/section"), NamesOf(kPoincareSectionNames));
  EXPECT_EQ(values("/poincare/properties/jacobian"), NamesOf(kMonodromyMethodNames));
  // And each table's names round-trip through ToString and the reader's lookup.
  for (const auto& entry : kPoincareSectionNames) {
    EXPECT_EQ(PoincareSectionFromString(ToString(entry.value)), entry.value) << entry.name;
  }
  for (const auto& entry : kMonodromyMethodNames) {
    EXPECT_EQ(MonodromyMethodFromString(ToString(entry.value)), entry.value) << entry.name;
  }
}

TEST(SchemaConsistency, EveryKeyWithADefaultIsReadAndItsDefaultIsValid) {
  const std::vector<SchemaLeaf> leaves = Leaves();
  ASSERT_GT(leaves.size(), 80u);  // the schema has about a hundred such keys
  for (const SchemaLeaf& leaf : leaves) {
    if (leaf.path == "$schema") continue;
    const StudyParseResult parsed = ParseWithDefault(leaf);
    EXPECT_TRUE(parsed.report.ok()) << leaf.path << " = " << leaf.default_value.dump() << ":\n"
                                    << parsed.report.ToString();
  }
}

TEST(SchemaConsistency, TheFormatDocumentationNamesEveryKey) {
  std::ifstream in(testing::SourceDir() + "/docs/study_format.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string docs = text.str();
  for (const SchemaLeaf& leaf : Leaves()) {
    const std::string key = leaf.path.substr(leaf.path.rfind('.') + 1);
    EXPECT_NE(docs.find("`" + key + "`"), std::string::npos)
        << leaf.path << " is not in docs/study_format.md";
  }
}

}  // namespace
}  // namespace dribble
