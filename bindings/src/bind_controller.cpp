#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "vamm/base.hpp"
#include "vamm/chain.hpp"
#include "vamm/controller.hpp"
#include "vamm/gains.hpp"
#include "vamm/mobile_manipulator.hpp"

namespace py = pybind11;

namespace vamm::python {

namespace {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Gain = std::variant<double, Eigen::VectorXd>;
// None selects the library's default damping (vamm.AdaptiveDamping is registered after this file's
// bindings, so it cannot be a default argument object here).
using OptionalDamping = std::optional<AdaptiveDamping<double>>;
using OptionalConditioning = std::optional<ArmConditioning<double>>;
using JointRange = JointRangeKeeping<double>;
using OptionalJointRange = std::optional<JointRange>;
using JointLimits = JointPositionLimits<double>;
using OptionalJointLimits = std::optional<JointLimits>;

// One cycle's report with dynamic sizes, whatever the base-task rows.
struct PyControllerReport {
  Vec6 ee_error = Vec6::Zero();
  Eigen::VectorXd base_error;
  Vec6 ee_task_velocity = Vec6::Zero();
  Eigen::VectorXd base_task_velocity;
  Vec3 compliant_position = Vec3::Zero();
  Vec4 compliant_orientation = Vec4(1, 0, 0, 0);
  Vec6 compliant_twist = Vec6::Zero();
  AdmittanceGains<double> admittance_gains;
  LevelReport<double> ee;
  LevelReport<double> base;
  LevelReport<double> secondary;
  double arm_log_manipulability = 0.0;
  bool velocity_limited = false;
  int held_inputs = 0;
};

// The Python face of every Controller<Model, Law, Rows>: one class, whatever the base and gain law.
class AnyController {
 public:
  virtual ~AnyController() = default;
  virtual Status step(const Eigen::VectorXd& q, const Vec6& f_ext, const Vec3& position,
                      const Vec4& orientation, const Vec6& twist, const Eigen::VectorXd& base_reference,
                      const Eigen::VectorXd& base_rate, double dt) = 0;
  virtual void reset(const Vec3& position, const Vec4& orientation) = 0;
  virtual Eigen::VectorXd command() const = 0;
  virtual PyControllerReport report() const = 0;
  virtual int coordinates() const = 0;
  virtual int inputs() const = 0;
  virtual int base_rows() const = 0;
};

template <typename Controller_>
class ControllerAdapter final : public AnyController {
 public:
  ControllerAdapter(const typename Controller_::Model& model, const typename Controller_::Config& config)
      : controller_(model, config) {}

  Status step(const Eigen::VectorXd& q, const Vec6& f_ext, const Vec3& position, const Vec4& orientation,
              const Vec6& twist, const Eigen::VectorXd& base_reference, const Eigen::VectorXd& base_rate,
              double dt) override {
    check_size(q, coordinates(), "q");
    check_size(base_reference, base_rows(), "base_reference");
    check_size(base_rate, base_rows(), "base_rate");
    using BaseTask = typename Controller_::BaseTask;
    return controller_.step(q, f_ext, Pose<double>{position, from_wxyz(orientation)}, twist,
                            BaseTask(base_reference), BaseTask(base_rate), dt);
  }
  void reset(const Vec3& position, const Vec4& orientation) override {
    controller_.reset(Pose<double>{position, from_wxyz(orientation)});
  }
  Eigen::VectorXd command() const override { return controller_.command(); }
  PyControllerReport report() const override {
    const auto& r = controller_.report();
    PyControllerReport out;
    out.ee_error = r.ee_error;
    out.base_error = r.base_error;
    out.ee_task_velocity = r.ee_task_velocity;
    out.base_task_velocity = r.base_task_velocity;
    out.compliant_position = r.compliant_pose.position;
    out.compliant_orientation = to_wxyz(r.compliant_pose.orientation);
    out.compliant_twist = r.compliant_twist;
    out.admittance_gains = r.admittance_gains;
    out.ee = r.resolution.ee;
    out.base = r.resolution.base;
    out.secondary = r.resolution.secondary;
    out.arm_log_manipulability = r.arm_log_manipulability;
    out.velocity_limited = r.resolution.velocity_limited;
    out.held_inputs = r.resolution.held_inputs;
    return out;
  }
  int coordinates() const override { return controller_.model().coordinates(); }
  int inputs() const override { return controller_.model().inputs(); }
  int base_rows() const override { return Controller_::kBaseRows; }

 private:
  static void check_size(const Eigen::VectorXd& v, int expected, const char* name) {
    if (v.size() != expected)
      throw Error(std::string(name) + " has " + std::to_string(v.size()) + " entries, expected " +
                  std::to_string(expected));
  }
  Controller_ controller_;
};

template <int Rows_>
Eigen::Matrix<double, Rows_, 1> to_gain(const Gain& gain, const char* name) {
  if (const double* scalar = std::get_if<double>(&gain))
    return Eigen::Matrix<double, Rows_, 1>::Constant(*scalar);
  const Eigen::VectorXd& vector = std::get<Eigen::VectorXd>(gain);
  if (vector.size() != Rows_)
    throw Error(std::string(name) + " has " + std::to_string(vector.size()) + " entries, expected " +
                std::to_string(Rows_) + " (or one number)");
  return vector;
}

template <int Rows_>
BaseTaskRows<Rows_> to_rows(const std::vector<int>& rows) {
  BaseTaskRows<Rows_> selection{};
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r] < 0 || rows[r] > 2)
      throw Error("base_rows: index " + std::to_string(rows[r]) + " is not one of 0, 1, 2 (x, y, theta)");
    for (std::size_t s = 0; s < r; ++s)
      if (rows[s] == rows[r]) throw Error("base_rows: index " + std::to_string(rows[r]) + " repeated");
    selection.rows[r] = static_cast<std::uint8_t>(rows[r]);
  }
  return selection;
}

template <typename Model_, typename Law_, int Rows_>
std::unique_ptr<AnyController> make_with_rows(const Model_& model,
                                              const typename Law_::Parameters& admittance,
                                              const std::vector<int>& rows, const Gain& ee_gain,
                                              const Gain& base_gain, const OptionalDamping& ee_damping,
                                              const OptionalDamping& base_damping,
                                              const OptionalConditioning& arm_conditioning,
                                              const OptionalJointRange& joint_range,
                                              const OptionalJointLimits& joint_limits,
                                              LimitHandling limit_handling) {
  using C = Controller<Model_, Law_, Rows_>;
  typename C::Config config;
  config.admittance = admittance;
  config.base_rows = to_rows<Rows_>(rows);
  config.ee_tracking_gain = to_gain<6>(ee_gain, "ee_tracking_gain");
  config.base_tracking_gain = to_gain<Rows_>(base_gain, "base_tracking_gain");
  config.ee_damping = ee_damping.value_or(default_ee_damping<double>());
  config.base_damping = base_damping.value_or(default_base_damping<double>());
  config.arm_conditioning = arm_conditioning.value_or(ArmConditioning<double>{});
  config.joint_range = joint_range.value_or(JointRange{});
  config.joint_limits = joint_limits.value_or(JointLimits{});
  config.limit_handling = limit_handling;
  return std::make_unique<ControllerAdapter<C>>(model, config);
}

template <typename Model_, typename Law_>
std::unique_ptr<AnyController> make_controller(const Model_& model,
                                               const typename Law_::Parameters& admittance,
                                               const std::vector<int>& rows, const Gain& ee_gain,
                                               const Gain& base_gain, const OptionalDamping& ee_damping,
                                               const OptionalDamping& base_damping,
                                               const OptionalConditioning& arm_conditioning,
                                               const OptionalJointRange& joint_range,
                                               const OptionalJointLimits& joint_limits,
                                               LimitHandling limit_handling) {
  if (rows.size() == 2)
    return make_with_rows<Model_, Law_, 2>(model, admittance, rows, ee_gain, base_gain, ee_damping,
                                           base_damping, arm_conditioning, joint_range, joint_limits,
                                           limit_handling);
  if (rows.size() == 3)
    return make_with_rows<Model_, Law_, 3>(model, admittance, rows, ee_gain, base_gain, ee_damping,
                                           base_damping, arm_conditioning, joint_range, joint_limits,
                                           limit_handling);
  throw Error("base_rows: " + std::to_string(rows.size()) +
              " rows given, expected 2 (x, y) or 3 (x, y, theta)");
}

// The fixed-gain constructor takes Table 2 by default, so Controller(model) works; the other laws need
// their parameters, which also select them.
template <typename Model_, typename Law_>
void def_init(py::class_<AnyController>& cls,
              const std::optional<typename Law_::Parameters>& default_admittance) {
  const auto rest =
      std::make_tuple(py::arg("base_rows") = std::vector<int>{0, 1}, py::arg("ee_tracking_gain") = Gain(40.0),
                      py::arg("base_tracking_gain") = Gain(20.0), py::arg("ee_damping") = py::none(),
                      py::arg("base_damping") = py::none(), py::arg("arm_conditioning") = py::none(),
                      py::arg("joint_range") = py::none(), py::arg("joint_limits") = py::none(),
                      py::arg("limit_handling") = LimitHandling::Scale);
  std::apply(
      [&](const auto&... tail) {
        if (default_admittance)
          cls.def(py::init(&make_controller<Model_, Law_>), py::arg("model"),
                  py::arg("admittance") = *default_admittance, tail...);
        else
          cls.def(py::init(&make_controller<Model_, Law_>), py::arg("model"), py::arg("admittance"), tail...);
      },
      rest);
}

template <typename Base_>
void def_inits(py::class_<AnyController>& cls) {
  using Model = MobileManipulator<Base_, ChainXd>;
  def_init<Model, FixedGains<double>>(cls, paper_nominal_gains<double>());
  def_init<Model, VariableGains<double>>(cls, std::nullopt);
  def_init<Model, EnergyTankGains<double>>(cls, std::nullopt);
}

}  // namespace

void bind_controller(py::module_& m) {
  py::class_<PyControllerReport>(m, "ControllerReport", "What one controller cycle computed.")
      .def_readonly("ee_error", &PyControllerReport::ee_error, "[p_c - p; e_O(q_c, q)] (eq. 8, 9)")
      .def_readonly("base_error", &PyControllerReport::base_error,
                    "x_b^d - x_b on the base rows (heading wrapped)")
      .def_readonly("ee_task_velocity", &PyControllerReport::ee_task_velocity, "x'_e of eq. 9")
      .def_readonly("base_task_velocity", &PyControllerReport::base_task_velocity,
                    "x'_b^d + K_b (x_b^d - x_b)")
      .def_readonly("compliant_position", &PyControllerReport::compliant_position)
      .def_readonly("compliant_orientation", &PyControllerReport::compliant_orientation, "[w, x, y, z]")
      .def_readonly("compliant_twist", &PyControllerReport::compliant_twist)
      .def_readonly("admittance_gains", &PyControllerReport::admittance_gains, "M, B, K of this cycle")
      .def_readonly("ee", &PyControllerReport::ee, "LevelReport of the EE level")
      .def_readonly("base", &PyControllerReport::base, "LevelReport of the base level")
      .def_readonly("secondary", &PyControllerReport::secondary,
                    "LevelReport of the third level (arm conditioning, joint ranges), while it is on")
      .def_readonly("arm_log_manipulability", &PyControllerReport::arm_log_manipulability,
                    "m = 1/2 log det(J J^T + lambda^2 I) of the arm, while the conditioning is on")
      .def_readonly("velocity_limited", &PyControllerReport::velocity_limited,
                    "True if the bounds changed the command (levels scaled or inputs held)")
      .def_readonly("held_inputs", &PyControllerReport::held_inputs,
                    "inputs held at a bound by LimitHandling.SATURATE_IN_NULL_SPACE");

  py::class_<ArmConditioning<double>>(
      m, "ArmConditioning",
      "Beyond the paper: a third priority level that moves the arm, within the null space of the EE and\n"
      "base tasks, up the gradient of its log-manipulability: v_0 = [0; gain dm/dq_m]. gain = 0 is off.")
      .def(py::init([](double gain, double damping) {
             ArmConditioning<double> conditioning;
             conditioning.gain = gain;
             conditioning.damping = damping;
             require(conditioning.validate());
             return conditioning;
           }),
           py::arg("gain") = 0.0, py::arg("damping") = ArmConditioning<double>{}.damping)
      .def_readonly("gain", &ArmConditioning<double>::gain, "rad/s per unit of dm/dq")
      .def_readonly("damping", &ArmConditioning<double>::damping, "lambda of m")
      .def_property_readonly("enabled", &ArmConditioning<double>::enabled);

  py::class_<JointRange>(
      m, "JointRangeKeeping",
      "Beyond the paper: preferred ranges of the arm joints, kept by the third level below both tasks:\n"
      "v_0,i = gain (clamp(q_i, lower_i, upper_i) - q_i), zero inside the range. -inf / inf leave a side\n"
      "free. E.g. a lower bound on joint 4 a little above 0 keeps the elbow bent the way it starts when a\n"
      "task pulls the arm to its stretch. gain in 1/s; 0 is off.")
      .def(py::init([](const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, double gain) {
             JointRange range;
             range.lower = lower;
             range.upper = upper;
             range.gain = gain;
             require(range.validate());
             return range;
           }),
           py::arg("lower"), py::arg("upper"), py::arg("gain"))
      .def_readonly("lower", &JointRange::lower, "rad per arm joint (-inf: free)")
      .def_readonly("upper", &JointRange::upper, "rad per arm joint (inf: free)")
      .def_readonly("gain", &JointRange::gain, "1/s")
      .def_property_readonly("enabled", &JointRange::enabled)
      .def(
          "velocity",
          [](const JointRange& range, const Eigen::VectorXd& q) {
            if (q.size() != range.lower.size())
              throw Error("q has " + std::to_string(q.size()) + " entries, expected " +
                          std::to_string(range.lower.size()));
            Eigen::VectorXd v = Eigen::VectorXd::Zero(q.size());
            range.add_velocity(q, v);
            return v;
          },
          py::arg("q"), "v_0 on the arm joints at joint positions q.");

  py::class_<JointLimits>(
      m, "JointPositionLimits",
      "Beyond the paper: the arm's joint stops (the chain's lower / upper limits, e.g. from the URDF) as\n"
      "hard velocity bounds: towards a stop whose margin is d away a joint moves at most\n"
      "min(d / dt, sqrt(2 deceleration d)), and at or past the margin only away. deceleration in rad/s^2\n"
      "(0 is off), margin in rad.")
      .def(py::init([](double deceleration, double margin) {
             JointLimits limits;
             limits.deceleration = deceleration;
             limits.margin = margin;
             require(limits.validate());
             return limits;
           }),
           py::arg("deceleration"), py::arg("margin") = 0.0)
      .def_readonly("deceleration", &JointLimits::deceleration, "rad/s^2")
      .def_readonly("margin", &JointLimits::margin, "rad")
      .def_property_readonly("enabled", &JointLimits::enabled)
      .def("approach_speed", &JointLimits::approach_speed, py::arg("distance"), py::arg("dt"),
           "The largest speed towards a stop whose margin is `distance` away (0 at or past it).")
      .def(
          "velocity_bounds",
          [](const JointLimits& limits, const Eigen::VectorXd& q, const Eigen::VectorXd& lower_stop,
             const Eigen::VectorXd& upper_stop, double dt) {
            if (lower_stop.size() != q.size() || upper_stop.size() != q.size())
              throw Error("lower_stop and upper_stop need " + std::to_string(q.size()) +
                          " entries, one per q");
            if (!(dt > 0.0) || !std::isfinite(dt))
              throw Error("dt = " + std::to_string(dt) + ": must be finite and > 0");
            Eigen::VectorXd lower(q.size()), upper(q.size());
            limits.velocity_bounds(q, lower_stop, upper_stop, dt, lower, upper);
            return std::make_pair(lower, upper);
          },
          py::arg("q"), py::arg("lower_stop"), py::arg("upper_stop"), py::arg("dt"),
          "(lower, upper) velocity bounds of joints at q between their stops (+-inf: continuous).");

  py::class_<AnyController> cls(
      m, "Controller",
      "One control cycle: f_ext -> gain law -> admittance (eq. 10, 11) -> PD task velocities (eq. 9) ->\n"
      "prioritized resolution (eq. 5, 6) -> v = [wheel speeds; arm joint speeds], within the model's\n"
      "input velocity limits. The gain law follows the type of `admittance`: AdmittanceGains (fixed,\n"
      "default Table 2), VariableParameters (eq. 13-17) or EnergyTankParameters. base_rows selects x_b\n"
      "from q_b = [x, y, theta]: [0, 1] (Sec. 4.2) or [0, 1, 2] (base pose held). arm_conditioning\n"
      "(vamm.ArmConditioning) and joint_range (vamm.JointRangeKeeping), both off by default, add a third\n"
      "level below both tasks. joint_limits (vamm.JointPositionLimits, off by default) bounds the arm's\n"
      "joint speeds near their stops; limit_handling (vamm.LimitHandling) says how v is kept within its\n"
      "bounds.");
  def_inits<MecanumBased>(cls);
  def_inits<DifferentialDriveBased>(cls);
  def_inits<OmniBased>(cls);
  cls.def("step", &AnyController::step, py::arg("q"), py::arg("f_ext"), py::arg("ee_position"),
          py::arg("ee_orientation"), py::arg("ee_twist"), py::arg("base_reference"), py::arg("base_rate"),
          py::arg("dt"),
          "One cycle at coordinates q with the wrench f_ext on the robot (tool point, world axes), the EE\n"
          "reference pose (orientation [w, x, y, z]) and twist, and the base reference and its rate.\n"
          "Returns a Status; anything but OK commands zero and leaves the admittance untouched.")
      .def("reset", &AnyController::reset, py::arg("ee_position"), py::arg("ee_orientation"),
           "Restarts the admittance at rest on this EE reference (gains back to nominal).")
      .def_property_readonly("command", &AnyController::command, "v of the last step")
      .def_property_readonly("report", &AnyController::report)
      .def_property_readonly("coordinates", &AnyController::coordinates)
      .def_property_readonly("inputs", &AnyController::inputs)
      .def_property_readonly("base_rows", &AnyController::base_rows);
}

}  // namespace vamm::python
