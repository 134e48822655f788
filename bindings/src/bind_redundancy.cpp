#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "vamm/redundancy.hpp"

namespace py = pybind11;

namespace vamm::python {

namespace {

using Damping = AdaptiveDamping<double>;
using Stack = TaskStack<double, Eigen::Dynamic, 8>;

// The two-level result with the status of the call, for Python.
struct PrioritizedVelocity {
  Status status = Status::Ok;
  Eigen::VectorXd velocity;
  LevelReport<double> ee;
  LevelReport<double> base;
  LevelReport<double> secondary;
  bool velocity_limited = false;
  int held_inputs = 0;
};

// Python's bounds are checked here, so that a bad one raises naming it; the C++ hot path returns a status.
void require_bounds(const Eigen::Ref<const Eigen::VectorXd>& lower,
                    const Eigen::Ref<const Eigen::VectorXd>& upper, const std::string& lower_name,
                    const std::string& upper_name) {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    const std::string at = "[" + std::to_string(i) + "] = ";
    if (!(lower(i) <= 0.0)) throw Error(lower_name + at + std::to_string(lower(i)) + ": must be <= 0");
    if (!(upper(i) >= 0.0)) throw Error(upper_name + at + std::to_string(upper(i)) + ": must be >= 0");
  }
}

void require_valid(const Damping& damping, const char* threshold_field, const char* max_field) {
  require(damping.validate(threshold_field, max_field));
}

void require_columns(const Eigen::Ref<const Eigen::MatrixXd>& matrix, Eigen::Index columns,
                     const char* name) {
  if (matrix.cols() != columns)
    throw Error(std::string(name) + " has " + std::to_string(matrix.cols()) + " columns, expected " +
                std::to_string(columns) + " (one per input)");
}

void require_rows(const Eigen::Ref<const Eigen::VectorXd>& vector, Eigen::Index rows, const char* name) {
  if (vector.size() != rows)
    throw Error(std::string(name) + " has " + std::to_string(vector.size()) + " entries, expected " +
                std::to_string(rows) + " (one per task row)");
}

PrioritizedVelocity prioritized_velocity(const Eigen::Ref<const Eigen::MatrixXd>& jacobian,
                                         const Eigen::Ref<const Eigen::MatrixXd>& base_jacobian,
                                         const Eigen::Ref<const Eigen::VectorXd>& ee_velocity,
                                         const Eigen::Ref<const Eigen::VectorXd>& base_velocity,
                                         const std::optional<Eigen::VectorXd>& velocity_limits,
                                         const Damping& ee_damping, const Damping& base_damping,
                                         const std::optional<Eigen::VectorXd>& secondary_velocity,
                                         const std::optional<Eigen::VectorXd>& lower_bounds,
                                         const std::optional<Eigen::VectorXd>& upper_bounds,
                                         LimitHandling limit_handling) {
  const Eigen::Index inputs = jacobian.cols();
  require_columns(base_jacobian, inputs, "J_b");
  require_rows(ee_velocity, jacobian.rows(), "xdot_e");
  require_rows(base_velocity, base_jacobian.rows(), "xdot_b");
  using Resolution = PrioritizedResolution<double, Eigen::Dynamic>;
  Resolution::Config config(inputs);
  config.ee_damping = ee_damping;
  config.base_damping = base_damping;
  if (velocity_limits) {
    require_rows(*velocity_limits, inputs, "velocity_limits");
    config.velocity_limits = *velocity_limits;
  }
  config.limit_handling = limit_handling;
  Resolution resolution(config);
  if (lower_bounds || upper_bounds) {
    const Eigen::VectorXd lower = lower_bounds.value_or(-config.velocity_limits);
    const Eigen::VectorXd upper = upper_bounds.value_or(config.velocity_limits);
    require_rows(lower, inputs, "lower_bounds");
    require_rows(upper, inputs, "upper_bounds");
    require_bounds(lower, upper, "lower_bounds", "upper_bounds");
    resolution.set_velocity_bounds(lower, upper);
  }
  PrioritizedVelocity out;
  if (secondary_velocity) {
    require_rows(*secondary_velocity, inputs, "secondary_velocity");
    out.status = resolution.solve(jacobian, base_jacobian, ee_velocity, base_velocity, *secondary_velocity);
  } else {
    out.status = resolution.solve(jacobian, base_jacobian, ee_velocity, base_velocity);
  }
  const auto& result = resolution.result();
  out.velocity = result.velocity;
  out.ee = result.ee;
  out.base = result.base;
  out.secondary = result.secondary;
  out.velocity_limited = result.velocity_limited;
  out.held_inputs = result.held_inputs;
  return out;
}

}  // namespace

void bind_redundancy(py::module_& m) {
  py::class_<Damping>(
      m, "AdaptiveDamping",
      "Adaptive damping of eq. 5 on one priority level: lambda = 0 while the smallest singular\n"
      "value is >= threshold, then lambda^2 = (1 - (sigma/threshold)^2) max_damping^2.")
      .def(py::init([](double threshold, double max_damping) {
             const Damping damping{threshold, max_damping};
             require_valid(damping, "threshold", "max_damping");
             return damping;
           }),
           py::arg("threshold"), py::arg("max_damping"))
      .def_readonly("threshold", &Damping::threshold)
      .def_readonly("max_damping", &Damping::max_damping)
      .def("__repr__", [](const Damping& d) {
        return "AdaptiveDamping(threshold=" + py::repr(py::float_(d.threshold)).cast<std::string>() +
               ", max_damping=" + py::repr(py::float_(d.max_damping)).cast<std::string>() + ")";
      });
  m.def("default_ee_damping", &default_ee_damping<double>,
        "Default EE-level damping (threshold 0.01, max 0.05).");
  m.def("default_base_damping", &default_base_damping<double>,
        "Default base-level damping (threshold 0.01, max 0.02).");

  py::class_<LevelReport<double>>(m, "LevelReport", "What the resolution did on one priority level.")
      .def_readonly("sigma_min", &LevelReport<double>::sigma_min,
                    "lower bound of the smallest singular value of J_k N_{k-1}: within 1.7 % of it "
                    "where it is below 1.017 x the damping threshold (exact for two rows), above that "
                    "only certified to exceed the threshold")
      .def_readonly("damping", &LevelReport<double>::damping,
                    "lambda applied (eq. 5); 0 away from singularities")
      .def_readonly("scale", &LevelReport<double>::scale, "factor the velocity limits applied to this level")
      .def("__repr__", [](const LevelReport<double>& r) {
        return "LevelReport(sigma_min=" + std::to_string(r.sigma_min) +
               ", damping=" + std::to_string(r.damping) + ", scale=" + std::to_string(r.scale) + ")";
      });

  py::class_<PrioritizedVelocity>(m, "PrioritizedVelocity", "Result of vamm.prioritized_velocity.")
      .def_readonly("status", &PrioritizedVelocity::status)
      .def_readonly("velocity", &PrioritizedVelocity::velocity, "v = [v_b; v_m]; zero unless status is OK")
      .def_readonly("ee", &PrioritizedVelocity::ee, "LevelReport of the EE level")
      .def_readonly("base", &PrioritizedVelocity::base, "LevelReport of the base level")
      .def_readonly("secondary", &PrioritizedVelocity::secondary,
                    "LevelReport of the null-space level (its scale), when one is given")
      .def_readonly("velocity_limited", &PrioritizedVelocity::velocity_limited,
                    "True if the bounds changed the command (levels scaled or inputs held)")
      .def_readonly("held_inputs", &PrioritizedVelocity::held_inputs,
                    "inputs held at a bound by LimitHandling.SATURATE_IN_NULL_SPACE");

  m.def(
      "prioritized_velocity", &prioritized_velocity, py::arg("J"), py::arg("J_b"), py::arg("xdot_e"),
      py::arg("xdot_b"), py::arg("velocity_limits") = std::nullopt,
      py::arg("ee_damping") = default_ee_damping<double>(),
      py::arg("base_damping") = default_base_damping<double>(), py::arg("secondary_velocity") = std::nullopt,
      py::arg("lower_bounds") = std::nullopt, py::arg("upper_bounds") = std::nullopt,
      py::arg("limit_handling") = LimitHandling::Scale,
      "Eq. 6 with the adaptive damping of eq. 5 on both levels:\n"
      "  v = J^+ xdot_e + N (J_b N)^+ (xdot_b - J_b J^+ xdot_e),  N = I - J^+ J,\n"
      "plus, given secondary_velocity v_0, a third level N_2 v_0 in the null space of both tasks,\n"
      "then kept within |v_i| <= velocity_limits_i and lower_bounds_i <= v_i <= upper_bounds_i (bounds that\n"
      "hold v = 0, e.g. from joint position limits; default -+velocity_limits) as limit_handling says:\n"
      "SCALE (the base task yields first, then the EE task is scaled along its direction) or\n"
      "SATURATE_IN_NULL_SPACE. J: n_1 x n (eq. 1), J_b: n_2 x n (eq. 3). Any sizes.");

  py::class_<Stack>(m, "TaskStack",
                    "An N-level priority stack (up to 8 levels): clear(), push() levels from the highest\n"
                    "priority down, each resolved in the null space of all above, then limit_velocity().")
      .def(py::init([](Eigen::Index inputs) {
             if (inputs <= 0) throw Error("inputs = " + std::to_string(inputs) + ": must be > 0");
             return Stack(inputs);
           }),
           py::arg("inputs"))
      .def_property_readonly("inputs", &Stack::inputs)
      .def_property_readonly("levels", &Stack::levels)
      .def_property_readonly("velocity", [](const Stack& s) { return Eigen::VectorXd(s.velocity()); })
      .def_property_readonly("null_projector",
                             [](const Stack& s) { return Eigen::MatrixXd(s.null_projector()); })
      .def_property_readonly("velocity_limited", &Stack::velocity_limited)
      .def("clear", &Stack::clear)
      .def(
          "push",
          [](Stack& s, const Eigen::Ref<const Eigen::MatrixXd>& jacobian,
             const Eigen::Ref<const Eigen::VectorXd>& task_velocity, const Damping& damping) {
            require_columns(jacobian, s.inputs(), "J");
            require_rows(task_velocity, jacobian.rows(), "xdot");
            return s.push(jacobian, task_velocity, damping);
          },
          py::arg("J"), py::arg("xdot"), py::arg("damping") = Damping{0.0, 0.0},
          "Adds a level; returns a Status (INVALID_CONFIGURATION once 8 levels are in).")
      .def(
          "push_null_space",
          [](Stack& s, const Eigen::Ref<const Eigen::VectorXd>& secondary_velocity) {
            require_rows(secondary_velocity, s.inputs(), "secondary_velocity");
            return s.push_null_space(secondary_velocity);
          },
          py::arg("secondary_velocity"),
          "Adds N_k v_0 as the lowest level (a secondary objective's joint-space velocity v_0, projected\n"
          "into the null space of every level pushed so far); the null space itself is unchanged.")
      .def(
          "limit_velocity",
          [](Stack& s, const Eigen::Ref<const Eigen::VectorXd>& limits) {
            require_rows(limits, s.inputs(), "limits");
            return s.limit_velocity(limits);
          },
          py::arg("limits"), "Scales the levels (lowest first) into |v_i| <= limits_i; True if it scaled.")
      .def(
          "limit_velocity",
          [](Stack& s, const Eigen::Ref<const Eigen::VectorXd>& lower,
             const Eigen::Ref<const Eigen::VectorXd>& upper) {
            require_rows(lower, s.inputs(), "lower");
            require_rows(upper, s.inputs(), "upper");
            require_bounds(lower, upper, "lower", "upper");
            return s.limit_velocity(lower, upper);
          },
          py::arg("lower"), py::arg("upper"),
          "Scales the levels (lowest first) into lower_i <= v_i <= upper_i (lower <= 0 <= upper); True if\n"
          "it scaled.")
      .def(
          "report",
          [](const Stack& s, int level) {
            if (level < 0 || level >= s.levels())
              throw py::index_error("level " + std::to_string(level) + " of " + std::to_string(s.levels()));
            return s.report(level);
          },
          py::arg("level"));
}

}  // namespace vamm::python
