// JSON <-> Python conversion, and the module's exceptions.
#include <utility>

#include <pybind11/numpy.h>

#include "python/bindings.h"

namespace dribble::python {

namespace {

using nlohmann::json;

py::object ArrayToPython(const json& value) {
  py::list list;
  for (const json& item : value) list.append(JsonToPython(item));
  return std::move(list);
}

py::object ObjectToPython(const json& value) {
  py::dict dict;
  for (const auto& item : value.items()) dict[py::str(item.key())] = JsonToPython(item.value());
  return std::move(dict);
}

json SequenceToJson(py::handle value, const std::string& where) {
  json out = json::array();
  std::size_t index = 0;
  for (py::handle item : value) {
    out.push_back(PythonToJson(item, where + "[" + std::to_string(index++) + "]"));
  }
  return out;
}

json DictToJson(py::handle value, const std::string& where) {
  json out = json::object();
  for (const auto& [key, item] : py::reinterpret_borrow<py::dict>(value)) {
    if (!py::isinstance<py::str>(key)) {
      throw py::type_error(where + ": dict keys must be str, got " +
                           std::string(py::str(py::type::of(key))));
    }
    const std::string name = key.cast<std::string>();
    out[name] = PythonToJson(item, where + "." + name);
  }
  return out;
}

// A study path in a problem message: "model.finger.thickness: must be > 0,
// got -1" splits into the rule "must be > 0" and the value "-1" (the
// ValidationReport convention, model/core/validation.h); a message without
// ", got " is all rule, with no value.
py::tuple ProblemTuple(const ValidationProblem& problem) {
  const std::string& message = problem.message;
  const std::size_t got = message.rfind(", got ");
  if (got == std::string::npos) return py::make_tuple(problem.path, message, py::none());
  return py::make_tuple(problem.path, message.substr(0, got), message.substr(got + 6));
}

}  // namespace

py::object JsonToPython(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
      return py::none();
    case json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case json::value_t::number_integer:
      return py::int_(value.get<long long>());
    case json::value_t::number_unsigned:
      return py::int_(value.get<unsigned long long>());
    case json::value_t::number_float:
      return py::float_(value.get<double>());
    case json::value_t::string:
      return py::str(value.get<std::string>());
    case json::value_t::array:
      return ArrayToPython(value);
    case json::value_t::object:
      return ObjectToPython(value);
    default:
      return py::none();  // binary and discarded values never occur in studies
  }
}

json PythonToJson(py::handle value, const std::string& where) {
  if (value.is_none()) return nullptr;
  // bool before int: Python's bool is an int.
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) return value.cast<long long>();
  if (py::isinstance<py::float_>(value)) return value.cast<double>();  // np.float64 too
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) return DictToJson(value, where);
  if (py::isinstance<py::array>(value)) return PythonToJson(value.attr("tolist")(), where);
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    return SequenceToJson(value, where);
  }
  // numpy integer and float scalars other than np.float64.
  if (py::hasattr(value, "__index__")) return py::int_(value.attr("__index__")()).cast<long long>();
  if (py::hasattr(value, "__float__")) return py::float_(value.attr("__float__")()).cast<double>();
  throw py::type_error(where + ": cannot be written as JSON (" +
                       std::string(py::str(py::type::of(value))) + ")");
}

std::string PathArgument(const py::object& value) {
  if (value.is_none()) return "";
  return py::module_::import("os").attr("fspath")(value).cast<std::string>();
}

void RaiseStudyError(const std::string& message, const ValidationReport& report) {
  py::list problems;
  for (const ValidationProblem& p : report.problems()) problems.append(ProblemTuple(p));
  const py::object type = py::module_::import("dribble").attr("StudyError");
  const py::object error = type(message, problems);
  PyErr_SetObject(type.ptr(), error.ptr());
  throw py::error_already_set();
}

void RaiseKeyboardInterrupt() {
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw py::error_already_set();
}

}  // namespace dribble::python
