#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include <string>

#include "bindings.hpp"
#include "vamm/admittance.hpp"

namespace py = pybind11;

namespace vamm::python {

namespace {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

void bind_parameters(py::module_& m) {
  py::class_<ImpedanceGains<double>>(
      m, "ImpedanceGains",
      "Diagonal inertia, damping and stiffness of one 3-DoF part (each shape (3,)).\n"
      "Assign whole arrays: the attributes return copies.")
      .def(py::init([](const Vec3& mass, const Vec3& damping, const Vec3& stiffness) {
             return ImpedanceGains<double>{mass, damping, stiffness};
           }),
           py::arg("mass"), py::arg("damping"), py::arg("stiffness"))
      .def_readwrite("mass", &ImpedanceGains<double>::mass)
      .def_readwrite("damping", &ImpedanceGains<double>::damping)
      .def_readwrite("stiffness", &ImpedanceGains<double>::stiffness)
      .def("__repr__", [](const ImpedanceGains<double>& g) {
        const auto s = [](const Vec3& v) {
          return "[" + std::to_string(v(0)) + ", " + std::to_string(v(1)) + ", " + std::to_string(v(2)) + "]";
        };
        return "ImpedanceGains(mass=" + s(g.mass) + ", damping=" + s(g.damping) +
               ", stiffness=" + s(g.stiffness) + ")";
      });

  py::class_<AdmittanceGains<double>>(m, "AdmittanceGains", "Translational and rotational ImpedanceGains.")
      .def(py::init([](const ImpedanceGains<double>& t, const ImpedanceGains<double>& r) {
             return AdmittanceGains<double>{t, r};
           }),
           py::arg("translational"), py::arg("rotational"))
      .def_static("paper", &paper_nominal_gains<double>, "Table 2 of the paper (K0, B0, M0 of both parts).")
      .def_readwrite("translational", &AdmittanceGains<double>::translational)
      .def_readwrite("rotational", &AdmittanceGains<double>::rotational);

  py::class_<VariableShaping<double>>(m, "VariableShaping",
                                      "Weights of eq. 13 (xi) and eq. 15-16 of one part.")
      .def(py::init([](double xi, double beta1, double beta2, double b_min) {
             return VariableShaping<double>{xi, beta1, beta2, b_min};
           }),
           py::arg("xi"), py::arg("beta1"), py::arg("beta2"), py::arg("b_min"))
      .def_readwrite("xi", &VariableShaping<double>::xi)
      .def_readwrite("beta1", &VariableShaping<double>::beta1)
      .def_readwrite("beta2", &VariableShaping<double>::beta2)
      .def_readwrite("b_min", &VariableShaping<double>::b_min);

  py::class_<VariableParameters<double>>(
      m, "VariableParameters",
      "Parameters of the variable law: nominal gains, per-part shaping, gamma of eq. 22 and the alpha\n"
      "filter's time constant [s]. The default is the Sec. 4.3 preset.")
      .def(py::init<>())
      .def_static("paper", &paper_variable_parameters<double>, "The Sec. 4.3 values over Table 2.")
      .def_readwrite("nominal", &VariableParameters<double>::nominal)
      .def_readwrite("translational", &VariableParameters<double>::translational)
      .def_readwrite("rotational", &VariableParameters<double>::rotational)
      .def_readwrite("gamma", &VariableParameters<double>::gamma)
      .def_readwrite("alpha_time_constant", &VariableParameters<double>::alpha_time_constant);

  py::class_<TankParameters<double>>(m, "TankParameters",
                                     "Energy tank levels [J]: initial, floor T_min, cap T_max.")
      .def(py::init([](double initial, double min, double max) {
             return TankParameters<double>{initial, min, max};
           }),
           py::arg("initial_energy") = 0.25, py::arg("min_energy") = 0.01, py::arg("max_energy") = 0.5)
      .def_readwrite("initial_energy", &TankParameters<double>::initial_energy)
      .def_readwrite("min_energy", &TankParameters<double>::min_energy)
      .def_readwrite("max_energy", &TankParameters<double>::max_energy);

  py::class_<EnergyTankParameters<double>>(m, "EnergyTankParameters",
                                           "The variable law's parameters and the tank's.")
      .def(py::init<>())
      .def_static("paper", &paper_tank_parameters<double>,
                  "Sec. 4.3 variable parameters with the default tank.")
      .def_readwrite("variable", &EnergyTankParameters<double>::variable)
      .def_readwrite("tank", &EnergyTankParameters<double>::tank);

  py::class_<LyapunovSample<double>>(m, "LyapunovSample",
                                     "Energy bookkeeping of the last step: V of eq. 19 and the eq. 22 check.")
      .def_readonly("storage", &LyapunovSample<double>::storage, "V (eq. 19) after the step [J]")
      .def_readonly("gain_variation_energy", &LyapunovSample<double>::gain_variation_energy,
                    "change of V by the gain update at a fixed state [J]")
      .def_readonly("dissipated_energy", &LyapunovSample<double>::dissipated_energy,
                    "damping dissipation [J]")
      .def_readonly("port_energy", &LyapunovSample<double>::port_energy, "dt mean(e')^T (f_ext - f_d) [J]")
      .def_readonly("mass_rate", &LyapunovSample<double>::mass_rate, "largest M increase rate [trans, rot]")
      .def_readonly("mass_rate_bound", &LyapunovSample<double>::mass_rate_bound, "2 gamma b_min [trans, rot]")
      .def_readonly("stiffness_rate", &LyapunovSample<double>::stiffness_rate, "largest K increase rate")
      .def_readonly("stiffness_rate_bound", &LyapunovSample<double>::stiffness_rate_bound,
                    "2 gamma lambda_min(K) [trans, rot]")
      .def_readonly("rate_condition_met", &LyapunovSample<double>::rate_condition_met,
                    "eq. 22 held this step");
}

template <typename Law>
py::class_<Admittance<Law>> bind_admittance_class(py::module_& m, const char* name, const char* doc) {
  using A = Admittance<Law>;
  py::class_<A> c(m, name, doc);
  c.def(py::init([](const typename Law::Parameters& p, const Vec3& position, const Vec4& orientation) {
          return A(p, make_pose(position, orientation));
        }),
        py::arg("parameters"), py::arg("position") = Vec3::Zero(), py::arg("orientation") = Vec4(1, 0, 0, 0),
        "Builds and validates the admittance (ValueError names a bad field). The compliant frame starts\n"
        "at rest at the given pose.")
      .def(
          "step",
          [](A& a, const Vec3& position, const Vec4& orientation, const Vec6& twist, const Vec6& wrench,
             double dt) { return a.step(make_pose(position, orientation), twist, wrench, dt); },
          py::arg("reference_position"), py::arg("reference_orientation"), py::arg("reference_twist"),
          py::arg("f_ext"), py::arg("dt"),
          "Advances eq. 10-11 by dt. f_ext is the wrench [f; tau] the environment exerts on the robot at "
          "the\n"
          "tool point, world axes; the compliant frame yields along it. Returns a Status; anything but OK\n"
          "leaves the state untouched and sets the compliant twist to zero.")
      .def(
          "reset",
          [](A& a, const Vec3& position, const Vec4& orientation, const Vec6& twist) {
            a.reset(make_pose(position, orientation), twist);
          },
          py::arg("position") = Vec3::Zero(), py::arg("orientation") = Vec4(1, 0, 0, 0),
          py::arg("twist") = Vec6::Zero(),
          "Rest relative to the given reference; gain law back to its start.")
      .def("set_desired_wrench", &A::set_desired_wrench, py::arg("f_d"),
           "f_d of eq. 10-11 (zero by default).")
      .def_property_readonly("desired_wrench", &A::desired_wrench)
      .def_property_readonly("compliant_position",
                             [](const A& a) -> Vec3 { return a.compliant_pose().position; })
      .def_property_readonly(
          "compliant_orientation", [](const A& a) -> Vec4 { return to_wxyz(a.compliant_pose().orientation); },
          "[w, x, y, z]")
      .def_property_readonly(
          "compliant_twist", [](const A& a) -> Vec6 { return a.compliant_twist(); }, "[v; omega], world axes")
      .def_property_readonly(
          "error_twist", [](const A& a) -> Vec6 { return a.error().twist; },
          "twist of the compliant frame relative to the reference")
      .def_property_readonly(
          "gains", [](const A& a) { return a.gains(); }, "the gains of the last step")
      .def_property_readonly(
          "storage", [](const A& a) { return a.monitor().storage(); }, "V of eq. 19 [J]")
      .def_property_readonly(
          "port_energy", [](const A& a) { return a.monitor().port_energy(); },
          "accumulated port energy since reset [J]")
      .def_property_readonly(
          "rate_violations", [](const A& a) { return a.monitor().rate_violations(); },
          "steps since reset in which eq. 22 did not hold")
      .def_property_readonly(
          "lyapunov", [](const A& a) { return a.monitor().last(); }, "LyapunovSample of the last step");
  return c;
}

}  // namespace

void bind_admittance(py::module_& m) {
  bind_parameters(m);
  m.def("paper_nominal_gains", &paper_nominal_gains<double>, "Table 2 of the paper.");
  m.def("paper_variable_parameters", &paper_variable_parameters<double>, "Sec. 4.3 variable-law preset.");
  m.def("paper_tank_parameters", &paper_tank_parameters<double>, "Sec. 4.3 preset with the default tank.");

  bind_admittance_class<FixedGains<double>>(m, "FixedAdmittance",
                                            "6-DoF admittance (eq. 10, 11) with fixed gains.");
  bind_admittance_class<VariableGains<double>>(
      m, "VariableAdmittance",
      "6-DoF admittance with the paper's variable gains (eq. 13-17, rate-limited per eq. 22).")
      .def_property_readonly(
          "alpha",
          [](const Admittance<VariableGains<double>>& a) -> Eigen::Vector2d { return a.gain_law().alpha(); },
          "filtered alpha of eq. 13, [translational, rotational]");
  bind_admittance_class<EnergyTankGains<double>>(
      m, "EnergyTankAdmittance",
      "6-DoF admittance whose variable gains are paid for by an energy tank (passive by construction).")
      .def_property_readonly(
          "alpha",
          [](const Admittance<EnergyTankGains<double>>& a) -> Eigen::Vector2d {
            return a.gain_law().alpha();
          },
          "filtered alpha of eq. 13, [translational, rotational]")
      .def_property_readonly(
          "tank_energy",
          [](const Admittance<EnergyTankGains<double>>& a) { return a.gain_law().tank_energy(); },
          "T = x_t^2 / 2 [J]")
      .def_property_readonly(
          "desired_gains",
          [](const Admittance<EnergyTankGains<double>>& a) { return a.gain_law().desired_gains(); },
          "the variable law's gains before the tank's modulation");
}

}  // namespace vamm::python
