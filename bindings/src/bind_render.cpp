// Offscreen rendering of the MuJoCo harness as vamm._core._render (the Python layer vamm.render wraps
// it). Without MuJoCo or OSMesa the module still builds, without this part.
#include <pybind11/pybind11.h>

#include "bindings.hpp"

#if defined(VAMM_HAVE_SIM) && defined(VAMM_HAVE_SIM_RENDER)
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <string>

#include "vamm/sim/render.hpp"
#include "vamm/sim/simulation.hpp"
#endif

namespace py = pybind11;

namespace vamm::python {

#if defined(VAMM_HAVE_SIM) && defined(VAMM_HAVE_SIM_RENDER)
namespace {

using namespace vamm::sim;

// An (height, width, 3) uint8 array owning a copy of the frame.
py::array_t<std::uint8_t> to_array(const Frame& frame) {
  py::array_t<std::uint8_t> image({frame.height, frame.width, 3});
  std::copy(frame.rgb.begin(), frame.rgb.end(), image.mutable_data());
  return image;
}

Camera make_camera(const std::string& name, const std::array<double, 3>& lookat, double distance,
                   double azimuth, double elevation) {
  Camera camera;
  camera.name = name;
  camera.lookat = lookat;
  camera.distance = distance;
  camera.azimuth = azimuth;
  camera.elevation = elevation;
  return camera;
}

}  // namespace
#endif

void bind_render(py::module_& m) {
#if defined(VAMM_HAVE_SIM) && defined(VAMM_HAVE_SIM_RENDER)
  py::module_ render =
      m.def_submodule("_render", "Offscreen rendering (use the Python package vamm.render).");
  const Camera defaults;
  py::class_<Camera>(
      render, "Camera",
      "A named camera of the model, or (name empty) a free camera orbiting lookat: distance (m),\n"
      "azimuth and elevation (deg, MuJoCo's convention).")
      .def(py::init(&make_camera), py::arg("name") = std::string(), py::arg("lookat") = defaults.lookat,
           py::arg("distance") = defaults.distance, py::arg("azimuth") = defaults.azimuth,
           py::arg("elevation") = defaults.elevation)
      .def_readwrite("name", &Camera::name)
      .def_readwrite("lookat", &Camera::lookat)
      .def_readwrite("distance", &Camera::distance)
      .def_readwrite("azimuth", &Camera::azimuth)
      .def_readwrite("elevation", &Camera::elevation)
      .def("__repr__", [](const Camera& c) {
        return "Camera(name='" + c.name + "', distance=" + std::to_string(c.distance) +
               ", azimuth=" + std::to_string(c.azimuth) + ", elevation=" + std::to_string(c.elevation) + ")";
      });

  // The Simulation's model must outlive the renderer: keep_alive ties them.
  py::class_<Renderer>(render, "Renderer",
                       "Offscreen renderer of a Simulation's scene with its own copy of the state: drawing\n"
                       "never writes the simulation's data.")
      .def(py::init([](const Simulation& sim, int width, int height) {
             return std::make_unique<Renderer>(sim.physics(), width, height);
           }),
           py::arg("simulation"), py::arg("width") = 0, py::arg("height") = 0, py::keep_alive<1, 2>())
      .def_property_readonly("width", &Renderer::width)
      .def_property_readonly("height", &Renderer::height)
      .def(
          "set_state", [](Renderer& r, const Simulation& sim) { r.set_state(sim.physics()); },
          py::arg("simulation"),
          "Copy the simulation's current joint positions (it must be the renderer's own simulation or one "
          "of\n"
          "the same scene).")
      .def("set_joint", &Renderer::set_joint, py::arg("name"), py::arg("value"),
           "One hinge or slide joint's coordinate by name (rad or m).")
      .def("reset", &Renderer::reset, "Back to the model's qpos0.")
      .def(
          "render", [](Renderer& r, const Camera& camera) { return to_array(r.render(camera)); },
          py::arg("camera") = Camera(),
          "The current state as an (height, width, 3) uint8 RGB array, rows top-down.");
#else
  (void)m;
#endif
}

}  // namespace vamm::python
