// dribble.Study and dribble.StudyError.
#include "python/py_study.h"

#include <filesystem>
#include <sstream>
#include <utility>

#include "cli/input_file.h"
#include "cli/json_reader.h"
#include "cli/optimized_study.h"
#include "cli/output_writers.h"
#include "model/system/parameter_path.h"
#include "model/system/plausibility.h"
#include "python/bindings.h"

namespace dribble::python {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// "initial_state.position[2]" -> the JSON value there, creating objects and
// array slots on the way (nlohmann fills a longer array with nulls, which
// the parser then reports under their paths).
json* JsonAt(json* root, const std::string& path) {
  json* node = root;
  std::stringstream in(path);
  for (std::string part; std::getline(in, part, '.');) {
    const std::size_t bracket = part.find('[');
    node = &(*node)[part.substr(0, bracket)];
    if (bracket != std::string::npos) node = &(*node)[std::stoul(part.substr(bracket + 1))];
  }
  return node;
}

// A number at a model parameter path goes through SetJsonParameter, the
// writer of the optimum's design, so aliases (finger.youngs_modulus) and
// catalogue materials are handled as there; anything else is set as given.
void ApplyEdit(json* root, const std::string& path, const json& value) {
  ModelParams scratch;  // FindParameter only tells whether the path names a number
  if (value.is_number() && FindParameter(&scratch, path) != nullptr) {
    SetJsonParameter(&(*root)["model"], path, value.get<double>());
    return;
  }
  *JsonAt(root, path) = value;
}

// The parse problems as one message: "3 problem(s) in STUDY:\n  path: rule".
std::string ProblemsMessage(const std::string& what, const ValidationReport& report) {
  std::string text = std::to_string(report.problems().size()) + " problem(s) in " + what;
  for (const ValidationProblem& p : report.problems()) text += "\n  " + p.ToString();
  return text;
}

std::string Describe(const PyStudy& s) {
  if (!s.origin().empty()) return s.origin();
  return "study '" + s.root().value("name", std::string("?")) + "'";
}

py::list Warnings(const PyStudy& s) {
  const Study& study = s.Checked();
  py::list out;
  for (const PlausibilityWarning& w : CheckPlausibility(study.model, study.initial_state)) {
    py::dict d;
    d["rule"] = w.rule;
    d["path"] = w.path;
    d["message"] = w.message;
    out.append(d);
  }
  return out;
}

std::string Repr(const PyStudy& s) {
  const Study& study = s.parsed().study;
  return "<dribble.Study '" + study.name + "' hash " + study.content_hash +
         (s.parsed().ok()
              ? ""
              : ", " + std::to_string(s.parsed().report.problems().size()) + " problem(s)") +
         ">";
}

}  // namespace

PyStudy::PyStudy(json root, std::string base_dir, std::string file, std::string origin,
                 StudyParseResult parsed)
    : root_(std::move(root)),
      base_dir_(std::move(base_dir)),
      file_(std::move(file)),
      origin_(std::move(origin)),
      parsed_(std::make_shared<const StudyParseResult>(std::move(parsed))) {}

PyStudy PyStudy::Load(const std::string& path) {
  StudyParseResult parsed = LoadStudy(path);
  // The document itself, for to_dict() and with_values(): read with the
  // limits LoadStudy applied, so it is the text LoadStudy parsed.
  std::string text, error;
  json root;
  ValidationReport syntax;
  if (!ReadInputFile(path, kMaxStudyFileBytes, &text, &error) ||
      !ParseJsonText(text, path, &root, &syntax) || !root.is_object()) {
    RaiseStudyError(ProblemsMessage(path, parsed.report), parsed.report);
  }
  const std::string dir = fs::path(path).parent_path().string();
  return PyStudy(std::move(root), dir, path, path, std::move(parsed));
}

PyStudy PyStudy::FromJson(json root, const std::string& base_dir) {
  StudyParseResult parsed = ParseStudy(root, base_dir);
  return PyStudy(std::move(root), base_dir, "", "", std::move(parsed));
}

PyStudy PyStudy::WithValues(const json& edits) const {
  json root = root_;
  for (const auto& item : edits.items()) ApplyEdit(&root, item.key(), item.value());
  StudyParseResult parsed = ParseStudy(root, base_dir_);
  parsed.study.source_path = origin_;
  return PyStudy(std::move(root), base_dir_, "", origin_, std::move(parsed));
}

const Study& PyStudy::Checked() const {
  if (!parsed_->ok())
    RaiseStudyError(ProblemsMessage(Describe(*this), parsed_->report), parsed_->report);
  return parsed_->study;
}

void WriteStudyFile(const PyStudy& study, const std::string& path) {
  json root = study.root();
  json* file = nullptr;
  if (root.contains("model") && root["model"].contains("hand") &&
      root["model"]["hand"].contains("trajectory")) {
    json& trajectory = root["model"]["hand"]["trajectory"];
    if (trajectory.is_object() && trajectory.contains("file")) file = &trajectory["file"];
  }
  if (file != nullptr && file->is_string() && fs::path(file->get<std::string>()).is_relative()) {
    *file = fs::absolute(fs::path(study.base_dir()) / file->get<std::string>()).string();
  }
  WriteTextFile(path, root.dump(2) + "\n");
}

void RegisterStudy(py::module_& m) {
  // A Python class, so that it carries .problems and is a ValueError.
  py::exec(R"(
class StudyError(ValueError):
    """A study (or an argument) dribble cannot use.

    problems: list of (path, rule, value) tuples, one per problem, e.g.
    ("model.finger.thickness", "must be in (0, 0.05] m", "-1"); value is
    None when the rule names no value.
    """
    def __init__(self, message, problems=()):
        super().__init__(message)
        self.problems = list(problems)
)",
           m.attr("__dict__"));

  py::class_<PyStudy>(m, "Study", "A study: the JSON document of docs/study_format.md.")
      .def_static(
          "load", [](const py::object& path) { return PyStudy::Load(PathArgument(path)); },
          py::arg("path"),
          "Reads a study file as `dribble` does. Raises StudyError if it cannot be "
          "read or is not JSON.")
      .def_static(
          "from_dict",
          [](const py::dict& d, const std::string& base_dir) {
            return PyStudy::FromJson(PythonToJson(d, "study"), base_dir);
          },
          py::arg("d"), py::arg("base_dir") = "",
          "A study from its document as a dict; relative paths in it resolve against "
          "base_dir (default: the working directory).")
      .def(
          "with_values",
          [](const PyStudy& s, const py::dict& values) {
            return s.WithValues(PythonToJson(values, "values"));
          },
          py::arg("values"),
          "A new Study with {path: value} set, e.g. {'model.finger.thickness': 2e-3}.")
      .def("validate", &Warnings,
           "Raises StudyError if the study has problems; returns the plausibility warnings "
           "(list of dicts rule, path, message), as `dribble validate` prints them.")
      .def_property_readonly("valid", [](const PyStudy& s) { return s.parsed().ok(); })
      .def_property_readonly("name", [](const PyStudy& s) { return s.parsed().study.name; })
      .def_property_readonly("content_hash",
                             [](const PyStudy& s) { return s.parsed().study.content_hash; })
      .def_property_readonly(
          "path", [](const PyStudy& s) { return s.file(); },
          "The file this study is the content of, '' when none.")
      .def("to_dict", [](const PyStudy& s) { return JsonToPython(s.root()); })
      .def("to_json", [](const PyStudy& s) { return s.root().dump(2) + "\n"; })
      .def("__repr__", &Repr);
}

}  // namespace dribble::python
