// The Python module `dribble` (docs/python.md): studies, simulation,
// periodic orbits, sweeps, optimisation and export, on the C++ code the
// `dribble` commands run.
#include <string>

#include "cli/version.h"
#include "model/core/validation.h"
#include "python/bindings.h"

namespace {

namespace py = pybind11;

// A parameter problem thrown by the model (InvalidParameters, e.g. from a
// sweep's parameter value) is bad input: StudyError with its problems, as
// a problem of the study file is.
void TranslateInvalidParameters(std::exception_ptr error) {
  try {
    if (error) std::rethrow_exception(error);
  } catch (const dribble::InvalidParameters& e) {
    try {
      dribble::python::RaiseStudyError(e.what(), e.report());
    } catch (py::error_already_set& raised) {
      raised.restore();  // a translator leaves the exception set
    }
  }
}

}  // namespace

PYBIND11_MODULE(dribble, m) {
  m.doc() = "dribble: the elastic finger of a ball-dribbling robot (docs/python.md).";
  // "dribble 0.1.0" -> "0.1.0": Python's __version__ is the number alone.
  const std::string version = dribble::ProgramVersion();
  m.attr("__version__") = version.substr(version.find(' ') + 1);
  dribble::python::RegisterStudy(m);
  dribble::python::RegisterSimulate(m);
  dribble::python::RegisterOrbit(m);
  dribble::python::RegisterOptimize(m);
  py::register_exception_translator(&TranslateInvalidParameters);
}
