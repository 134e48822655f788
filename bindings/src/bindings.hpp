#pragma once
// Shared helpers of the bind_<concept>.cpp files. Each of those defines
//   void vamm::python::bind_<concept>(pybind11::module_& m);
// and is picked up by bindings/CMakeLists.txt without further registration.
#include <pybind11/pybind11.h>

namespace vamm::python {

void bind_all(pybind11::module_& m);

// The Python door types (BasePath, DoorSequencer) hold up to 16 obstacles; C++ users pick their own.
constexpr int kPythonObstacles = 16;

}  // namespace vamm::python
