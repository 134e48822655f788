#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "vamm/base.hpp"

namespace py = pybind11;

namespace vamm::python {

namespace {

using Vec3 = Eigen::Vector3d;

// The methods every base model shares: G(q_b) and the least-squares wheel-speed map.
template <typename Base_, typename Class_>
void bind_base_interface(Class_& cls) {
  cls.def_property_readonly_static(
         "inputs", [](py::object) { return Base_::kInputs; },
         "Number of base inputs b (wheel speeds, rad/s).")
      .def(
          "G", [](const Base_& base, const Vec3& q_b) { return base.G(q_b); }, py::arg("q_b"),
          "Constraint matrix G(q_b), shape (3, b): [x', y', theta'] = G v_b (world rates).")
      .def(
          "inputs_from_rates",
          [](const Base_& base, const Vec3& q_b, const Vec3& q_b_dot) {
            return base.inputs_from_rates(q_b, q_b_dot);
          },
          py::arg("q_b"), py::arg("q_b_dot"),
          "Least-squares base inputs v_b for world rates [x', y', theta'].");
}

}  // namespace

void bind_base(py::module_& m) {
  py::class_<MecanumBased> mecanum(
      m, "MecanumBase",
      "Four mecanum wheels (1 front-left, 2 front-right, 3 rear-right, 4 rear-left; rollers -45, +45, -45,\n"
      "+45 deg) of radius r at (+-lx, +-ly). Inputs: the four wheel speeds in rad/s.");
  mecanum.def(py::init<double, double, double>(), py::arg("r"), py::arg("lx"), py::arg("ly"))
      .def_property_readonly("r", &MecanumBased::wheel_radius)
      .def_property_readonly("lx", &MecanumBased::half_length)
      .def_property_readonly("ly", &MecanumBased::half_width)
      .def("__repr__", [](const MecanumBased& b) {
        return "MecanumBase(r=" + py::repr(py::float_(b.wheel_radius())).cast<std::string>() +
               ", lx=" + py::repr(py::float_(b.half_length())).cast<std::string>() +
               ", ly=" + py::repr(py::float_(b.half_width())).cast<std::string>() + ")";
      });
  bind_base_interface<MecanumBased>(mecanum);

  py::class_<DifferentialDriveBased> differential(
      m, "DifferentialDriveBase",
      "Two driven wheels (left, right) of radius r at +-d from the centre line; cannot move sideways.");
  differential.def(py::init<double, double>(), py::arg("r"), py::arg("d"))
      .def_property_readonly("r", &DifferentialDriveBased::wheel_radius)
      .def_property_readonly("d", &DifferentialDriveBased::half_track);
  bind_base_interface<DifferentialDriveBased>(differential);

  py::class_<OmniBased> omni(m, "OmniBase",
                             "A holonomic base commanded by its body twist (vx, vy, wz) in its own frame.");
  omni.def(py::init<>());
  bind_base_interface<OmniBased>(omni);
}

}  // namespace vamm::python
