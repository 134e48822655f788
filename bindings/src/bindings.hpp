#pragma once
// Shared helpers of the bind_<concept>.cpp files. Each of those defines
//   void vamm::python::bind_<concept>(pybind11::module_& m);
// and is picked up by bindings/CMakeLists.txt without further registration.
#include <pybind11/pybind11.h>

namespace vamm::python {

void bind_all(pybind11::module_& m);

}  // namespace vamm::python
