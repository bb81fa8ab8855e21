// The extension module spinpaint._core: the core library on numpy arrays (docs/python.md). The package around it
// (spinpaint/*.py) gives the documented API; this module's functions take and give arrays and dicts.

#include "common.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "SpinPaint's core on numpy arrays; use the spinpaint package (help(spinpaint)), not this module.";
  m.attr("__version__") = SPIN_VERSION_STRING;
  spin::python::bindMesh(m);
  spin::python::bindSolver(m);
  spin::python::bindTools(m);
}
