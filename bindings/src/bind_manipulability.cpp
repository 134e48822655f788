#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include <string>
#include <utility>

#include "bindings.hpp"
#include "vamm/error.hpp"
#include "vamm/manipulability.hpp"

namespace py = pybind11;

namespace vamm::python {

namespace {

using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

void require_six_rows(const Eigen::Ref<const Eigen::MatrixXd>& jacobian) {
  if (jacobian.rows() != 6)
    throw Error("J has " + std::to_string(jacobian.rows()) + " rows, expected 6 ([v; w])");
}

std::pair<double, Eigen::VectorXd> log_manipulability_and_gradient(
    const Eigen::Ref<const Eigen::MatrixXd>& jacobian, double damping) {
  require_six_rows(jacobian);
  const Jacobian j = jacobian;
  double value = 0.0;
  Eigen::VectorXd gradient(j.cols());
  const Status status = log_manipulability(j, damping, value, gradient);
  if (!ok(status)) throw Error(std::string("log_manipulability: ") + to_string(status));
  return {value, gradient};
}

Eigen::Matrix<double, 6, 1> column_derivative(const Eigen::Ref<const Eigen::MatrixXd>& jacobian,
                                              Eigen::Index joint, Eigen::Index column) {
  require_six_rows(jacobian);
  for (const Eigen::Index index : {joint, column})
    if (index < 0 || index >= jacobian.cols())
      throw py::index_error("index " + std::to_string(index) + " of " + std::to_string(jacobian.cols()) +
                            " columns");
  return jacobian_column_derivative(Jacobian(jacobian), joint, column);
}

}  // namespace

void bind_manipulability(py::module_& m) {
  m.def("log_manipulability", &log_manipulability_and_gradient, py::arg("J"), py::arg("damping") = 0.0,
        "(m, dm/dq) of m = 1/2 log det(J J^T + damping^2 I), J the 6 x n geometric Jacobian of a serial\n"
        "chain (rows [v; w] of the tool point, columns from root to tip). The gradient is in closed form\n"
        "from J's own columns. Raises ValueError where J J^T + damping^2 I is singular or J not finite.");
  m.def("jacobian_column_derivative", &column_derivative, py::arg("J"), py::arg("joint"), py::arg("column"),
        "dJ_c/dq_i of a serial chain's geometric Jacobian, from J's columns: [w_i x v_c; w_i x w_c] for\n"
        "i < c, [w_c x v_i; 0] for i >= c.");
}

}  // namespace vamm::python
