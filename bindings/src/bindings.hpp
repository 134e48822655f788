#pragma once
// One registration function per core concept (bind_<concept>.cpp), called from module.cpp.
#include <pybind11/pybind11.h>

namespace vamm::python {

void bind_status(pybind11::module_& m);

}  // namespace vamm::python
