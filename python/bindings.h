#pragma once
/// The Python module `dribble` (docs/python.md): what its files share.
///
/// Every binding follows one pattern: read the Python arguments with the GIL
/// held, compute in C++ with the GIL released (py::gil_scoped_release), and
/// convert the C++ result to Python objects with the GIL held again. Nothing
/// touches a Python object while the GIL is released.
#include <string>

#include <nlohmann/json.hpp>
#include <pybind11/eval.h>
#include <pybind11/pybind11.h>

#include "model/core/validation.h"

namespace dribble::python {

namespace py = pybind11;

/// JSON to Python: null, bool, numbers, strings, lists and dicts.
py::object JsonToPython(const nlohmann::json& value);
/// Python to JSON: None, bool, int, float (numpy scalars too), str, dicts
/// with str keys, lists, tuples and numpy arrays (as nested lists). Raises
/// TypeError for anything else, naming `where`.
nlohmann::json PythonToJson(py::handle value, const std::string& where = "value");

/// A path argument: str or os.PathLike through os.fspath; "" for None.
std::string PathArgument(const py::object& value);

/// Raises dribble.StudyError with `message` and the report's problems as
/// (path, rule, value) tuples. Needs the GIL.
[[noreturn]] void RaiseStudyError(const std::string& message, const ValidationReport& report);
/// Raises KeyboardInterrupt (a call stopped by Ctrl-C). Needs the GIL.
[[noreturn]] void RaiseKeyboardInterrupt();

void RegisterStudy(py::module_& m);
void RegisterSimulate(py::module_& m);
void RegisterOrbit(py::module_& m);
void RegisterOptimize(py::module_& m);

}  // namespace dribble::python
