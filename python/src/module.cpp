// the extension module pushtamp._core (python/pushtamp/__init__.py re-exports it; docs/python.md).
// the engine's errors (pushtamp::Error: they name the file, line or field) arrive as
// pushtamp.Error, a RuntimeError, with the same message
#include "engine/common/error.h"
#include "python/src/bindings.h"

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = "pushtamp: task-and-motion planning with a learned pusher for cluttered bin picking (c++ engine)";
  py::register_exception<pushtamp::Error>(m, "Error", PyExc_RuntimeError);
  pushtamp::python::BindScene(m);
  pushtamp::python::BindSolver(m);
  pushtamp::python::BindPush(m);
  pushtamp::python::BindPushers(m);
  pushtamp::python::BindPushEnv(m);
  pushtamp::python::BindHybrid(m);
  pushtamp::python::BindPolicy(m);
}
