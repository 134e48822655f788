#pragma once
// The WMM harness: a scene with the mecanum WMM (and the door, obstacles), stepped at 1 kHz control.
//   Commands: wheel speeds mapped through the base model's G(q_b) onto the planar base's force-limited
//   velocity servos, and arm joint velocities onto the Gen3's velocity servos (velocity and effort
//   limits of the Gen3; the arm adds its own model's bias torque as a feedforward, see wmm.xml).
//   Measurements: joint torques as the robot reads them (its own imperfect model, sensor noise, bias,
//   delay), the wrench estimated from them (vamm::WrenchEstimator), and the ground truth of a wrist
//   force/torque site sensor, all in the DESIGN.md convention: f_ext on the robot, tool point, world axes.
//   Environment: door and lever angles, the latch, the valve angle, the grasp weld (door lever or valve
//   rim), a simulated operator, obstacle clearance.
// Generalized coordinates follow DESIGN.md: q = [x, y, theta, q_1 .. q_7].
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "vamm/base.hpp"
#include "vamm/estimation.hpp"
#include "vamm/pose.hpp"
#include "vamm/sim/operator.hpp"
#include "vamm/sim/physics.hpp"
#include "vamm/sim/scene.hpp"
#include "vamm/status.hpp"

namespace vamm::sim {

constexpr int kArmJoints = 7;
constexpr int kBaseCoordinates = 3;
constexpr int kCoordinates = kBaseCoordinates + kArmJoints;

using Vector3 = Eigen::Matrix<double, 3, 1>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using ArmVector = Eigen::Matrix<double, kArmJoints, 1>;
using Coordinates = Eigen::Matrix<double, kCoordinates, 1>;
using ArmJacobian = Eigen::Matrix<double, 6, kArmJoints>;

// The robot's own dynamic model differs from the simulated robot: each arm link's (and the tool's)
// mass is scaled by a factor drawn uniformly in [1 - mass_fraction, 1 + mass_fraction] (inertia with it),
// and its centre of mass moved by up to com_offset in a random direction. The robot uses that model
// both for its gravity feedforward and for the model torques of the estimator.
struct ModelErrors {
  double mass_fraction = 0.05;
  double com_offset = 0.005;
};

// Joint torques as the robot reads them: the true output-side torque scaled by a sensitivity error per
// joint (drawn once per trial, uniformly within scale_error_max of 1), plus an offset per joint (drawn
// once per trial, uniformly in [-bias_max, bias_max]), plus white Gaussian noise of noise_std, delivered
// delay_cycles control cycles late. Defaults:
// - noise: strain-gauge joint torque sensors of a 39 N m actuator resolve about 0.1 N m per 1 kHz sample
//   (0.02 N m for the 9 N m wrist actuators);
// - offset: the zero drifts by up to 0.2 N m (0.02 N m at the wrist) since the sensors were last
//   zeroed; constant over a trial, so a joint-space tare at rest (set_torque_offset) removes it;
// - sensitivity: a calibrated strain-gauge sensor reads within 2 % of the true torque, an error that
//   grows with the load and so changes with the configuration: no tare removes it;
// - delay: the Gen3's 1 kHz low-level loop returns the feedback of the previous cycle (one cycle).
// With the model errors these give, at the paper's q0 under a push that comes and goes, tared in joint
// space before it, force errors of 0.12-0.20 N RMS and 0.4-0.7 N at most (Table 3: 0.9-1.8 N RMS,
// 2.4-5.3 N at most) and torque errors of 0.01-0.06 N m RMS and 0.05-0.2 N m at most (Table 3:
// 0.03 N m, 0.09-0.11 N m): joints 2, 4 and 6 share the world y axis at q0, so their noise and
// sensitivity errors alias into an EE torque about y. tests/integration/test_sim_estimation.cpp
// measures this.
struct TorqueSensorNoise {
  ArmVector noise_std = (ArmVector() << 0.1, 0.1, 0.1, 0.1, 0.02, 0.02, 0.02).finished();
  ArmVector bias_max = (ArmVector() << 0.2, 0.2, 0.2, 0.2, 0.02, 0.02, 0.02).finished();
  double scale_error_max = 0.02;  // sensitivity error, a fraction of the reading
  int delay_cycles = 1;
};

// Where the model torques' accelerations come from: MuJoCo's own qacc (exact, for tests), or the
// difference of the joint velocities around the measurement, (q'(t + h) - q'(t)) / h, as a robot with
// only encoders has them (available one cycle late, which the measurement is anyway).
enum class AccelerationSource { Simulator, FiniteDifference };

struct SimulationOptions {
  std::string models_dir;  // empty: default_models_dir()
  std::uint64_t seed = 1;
  double control_period = 0.001;
  ModelErrors model_errors;
  TorqueSensorNoise torque_noise;
  AccelerationSource acceleration = AccelerationSource::FiniteDifference;
  WrenchEstimatorConfig<double> estimator;
  bool bias_feedforward = true;

  // No model errors, no torque noise, bias or delay, MuJoCo's accelerations, no filter and no damping
  // of the pseudo-inverse: the estimate then equals the true external wrench on the tool.
  static SimulationOptions ideal();
};

// Everything measured at one instant (the state the last physics step's dynamics were computed at).
struct Measurement {
  double time = 0.0;
  Coordinates q = Coordinates::Zero();
  Coordinates qd = Coordinates::Zero();
  ArmVector tau_true = ArmVector::Zero();    // torque the drives deliver to the links (output side)
  ArmVector tau_sensor = ArmVector::Zero();  // as read: + bias + noise, delayed
  ArmVector tau_model = ArmVector::Zero();   // the robot's model torques M q'' + C q' + g
  ArmJacobian jacobian = ArmJacobian::Zero();
  // Wrist F/T site sensor, converted, tool weight removed (statically compensated, like a real one).
  // Exact for applied wrenches and contacts; MuJoCo 2.2.2 books the grasp weld's torque wrongly in it
  // (its force is right): true_wrench is the ground truth.
  Vector6 sensor_wrench = Vector6::Zero();
  Vector6 applied_wrench = Vector6::Zero();    // operator + apply_tool_wrench, at the tool point
  Vector6 contact_wrench = Vector6::Zero();    // contacts on the tool's geoms (from the solver's forces)
  Vector6 grasp_wrench = Vector6::Zero();      // the grasp weld (from the solver's forces)
  Vector6 true_wrench = Vector6::Zero();       // applied + contact + grasp: the exact f_ext on the tool
  Vector6 estimated_wrench = Vector6::Zero();  // WrenchEstimator, filtered
  Vector6 estimated_raw = Vector6::Zero();     // WrenchEstimator before the filter
  // tau_model - tau_sensor ./ k, the estimator's residual before its offset (k: torque_sensitivity()):
  // what a tare averages at rest.
  ArmVector torque_residual = ArmVector::Zero();
  Status estimator_status = Status::Ok;
};

// The arm's mounting on the base and the base's wheel geometry, as wmm.xml states them.
struct WmmGeometry {
  double wheel_radius = 0.0;
  double half_length = 0.0;
  double half_width = 0.0;
  Vector3 mount_position = Vector3::Zero();  // arm base in the mobile-base frame
  double mount_yaw = 0.0;
  double tool_length = 0.0;  // flange to tool point along the flange z axis
};

class Simulation {
 public:
  // The paper's q0 = [0, 0, 0, 0, 0, 0, 53 deg, 0, 37 deg, 0].
  static Coordinates paper_q0();

  explicit Simulation(const SceneSpec& scene = SceneSpec::door_opening(),
                      const SimulationOptions& options = SimulationOptions());
  // Any MJCF file with the WMM's named elements (the door, the valve and the grasp are optional).
  Simulation(const std::string& mjcf_path, const SimulationOptions& options = SimulationOptions());
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  // Back to q (default q0) at rest, door closed and latched, valve at 0, grasp open, operator and applied
  // wrench removed, measurement history cleared. The trial's random draws (model errors, biases) stay.
  void reset();
  void reset(const Coordinates& q);
  void reset_keyframe(const std::string& name);
  // New random draws (model errors, torque biases, noise stream) for the next trial.
  void randomize(std::uint64_t seed);

  // The robot's joint-space tare of its wrench estimate (WrenchEstimator::set_torque_offset), typically the
  // mean of tau_model - tau_sensor over a rest with nothing touching the tool. It applies from the next
  // measurement; reset() keeps it, randomize() clears it (a new draw of the sensors' offsets).
  Status set_torque_offset(const ArmVector& offset) { return estimator_.set_torque_offset(offset); }
  const ArmVector& torque_offset() const noexcept { return estimator_.torque_offset(); }
  // The sensitivities the estimator divides out of the readings (WrenchEstimator::set_torque_sensitivity,
  // typically from calibrate_torque_sensitivity); 1 until set. reset() keeps them, randomize() sets them
  // back to 1 (a new draw of the sensors). A bad value throws SimulationError naming it; the tare taken
  // before a change is stale (it removes b ./ k): tare after calibrating.
  void set_torque_sensitivity(const ArmVector& sensitivity);
  const ArmVector& torque_sensitivity() const noexcept { return estimator_.torque_sensitivity(); }
  // Ground truth for tests and studies: the sensitivity drawn for each joint's sensor this trial
  // (TorqueSensorNoise::scale_error_max), which the robot itself never sees.
  const ArmVector& drawn_torque_sensitivity() const noexcept { return torque_scale_; }

  // Servo targets, held until changed: base rates [x', y', theta'] (world) and arm joint velocities.
  // A NaN or Inf target returns Status::NonFiniteInput and sets that target to zero.
  Status set_base_rates(const Vector3& rates);
  Status set_arm_velocities(const ArmVector& velocities);
  // v = [v_b; v_m] through any base model: base rates = G(q_b) v_b at the current base pose (eq. 1).
  // A non-finite v stops base and arm alike (both targets zero), not only the part it came in.
  template <typename Base_, typename Derived_>
  Status command(const Base_& base, const Eigen::MatrixBase<Derived_>& v) {
    static_assert(Derived_::RowsAtCompileTime == Base_::kInputs + kArmJoints, "v must be [v_b; v_m]");
    if (!v.allFinite()) {
      set_base_rates(Vector3::Zero());
      set_arm_velocities(ArmVector::Zero());
      return Status::NonFiniteInput;
    }
    const Vector3 q_b = base_pose();
    const Status base_status = set_base_rates(base.G(q_b) * v.template head<Base_::kInputs>());
    if (!ok(base_status)) {  // G itself non-finite (a corrupted base model): stop everything
      set_arm_velocities(ArmVector::Zero());
      return base_status;
    }
    return set_arm_velocities(v.template tail<kArmJoints>());
  }
  // The scene's own base as a library model (wheel geometry from wmm.xml).
  MecanumBase<double> mecanum_base() const;

  // One control period (1 ms unless options say otherwise): the physics steps it takes, then the
  // measurement of the instant the last of them started at. Throws DivergenceError.
  void step();

  double time() const;
  double control_period() const { return options_.control_period; }
  Vector3 base_pose() const;
  Vector3 base_rates() const;
  ArmVector arm_positions() const;
  ArmVector arm_velocities() const;
  ArmVector arm_torques() const;  // total torque of each arm drive in the last step (servo + feedforward)
  Vector3 base_forces() const;    // force (x, y) and torque (yaw) of the base servos in the last step
  Coordinates q() const;
  Coordinates qd() const;
  Pose<double> tool_pose() const;
  Vector6 tool_twist() const;        // [v; w] of the tool point, world axes
  ArmJacobian arm_jacobian() const;  // at the current state, tool point, world axes, rows [v; w]

  const Measurement& measurement() const noexcept { return measurement_; }

  // A wrench the environment exerts on the robot at the tool point (world axes), held until changed;
  // a non-finite one returns Status::NonFiniteInput and the previous wrench stays.
  Status apply_tool_wrench(const Vector6& wrench);
  // A calibration mass hung on the tool (the scene's body "calibration_load"): a point mass centred
  // `offset` from the tool point in the tool frame, carried by the physics with its weight and inertia.
  // The robot's model of itself does not have it, and it is not in Measurement::true_wrench (the wrench
  // of the environment): its wrench is known from its mass. reset() takes it off. Throws
  // SimulationError naming a mass that is not finite and >= 0 or an offset that is not finite, or a
  // scene without the body.
  void set_tool_load(double mass, const Vector3& offset);
  double tool_load_mass() const;
  // The operator grabs the tool where it is now; its wrench is applied every physics step.
  void attach_operator(const Operator& hand);
  void detach_operator();
  const std::optional<Operator>& hand() const noexcept { return operator_; }

  bool has_door() const noexcept { return door_hinge_dof_ >= 0; }
  double door_angle() const;
  double lever_angle() const;
  bool latched() const;
  bool has_valve() const noexcept { return valve_qpos_ >= 0; }
  double valve_angle() const;  // rad, positive opens (valve.xml); 0 without a valve
  // Whether the scene has a grasp: the "grasp" weld from the tool to the body it holds (the door's lever
  // or the valve's wheel) and that body's "grasp" site. Without one the grasp queries below answer
  // infinity, try_grasp() false.
  bool has_grasp() const noexcept { return grasp_eq_ >= 0; }
  // Position (m) and angle (rad) of the tool frame from the grasp frame (on the lever or the rim).
  double grasp_distance() const;
  double grasp_angle() const;
  // The tool frame's turn from the grasp frame as a rotation vector (rad) in the grasp frame's axes:
  // x the fingers' closing axis, y the bar's (or the rim's) axis, z the approach axis into the door or valve.
  Vector3 grasp_rotation() const;
  // Engage the grasp weld if the tool is within the scene's vamm_grasp_tolerance of the grasp frame
  // (a distance, then a bound on each component of grasp_rotation()); returns whether it did.
  bool try_grasp();
  void release_grasp();
  bool grasped() const;
  // The grip builds from 0 to full strength (its constraint force) along a minimum-jerk profile over the
  // closing time after it engages (the scene's vamm_grip_closing_time; 0 = at once), as a gripper's
  // fingers close and squeeze. grip_strength() is 0 while not grasped.
  double grip_strength() const;
  double grip_closing_time() const noexcept { return grip_closing_time_; }
  void set_grip_closing_time(double seconds);  // throws SimulationError unless finite and >= 0
  // The grip holds by friction: the fingers' pads carry at most the holding force (N; the scene's
  // optional vamm_grip_holding_force, +infinity without it) times the grip's strength. When the weld's
  // force on the tool exceeds that at a control period's measurement, the grasp slips: the weld lets go
  // and stays open (try_grasp() and the auto grasp refuse) until the next reset, as a gripper that
  // has lost its hold does not catch it again by itself. The weld's torque is not limited (see
  // grasp.xml).
  double grip_holding_force() const noexcept { return grip_holding_force_; }
  void set_grip_holding_force(double newtons);  // throws SimulationError unless > 0 (infinity allowed)
  bool grasp_slipped() const noexcept { return grasp_slipped_; }
  // Engage the grasp by itself as soon as the tool comes within tolerance.
  void set_auto_grasp(bool enabled) { auto_grasp_ = enabled; }

  // Smallest horizontal distance between the chassis footprint and any obstacle footprint (m; 0 when
  // they overlap); +infinity without obstacles.
  double base_obstacle_clearance() const;

  const WmmGeometry& geometry() const noexcept { return geometry_; }
  const SimulationOptions& options() const noexcept { return options_; }
  Physics& physics() noexcept { return physics_; }
  const Physics& physics() const noexcept { return physics_; }

 private:
  class RobotModel;
  struct Servo {
    int actuator = -1;
    int dof = -1;
    double kv = 0.0;
    double effort = 0.0;
    bool ctrl_limited = false;
    double ctrl_low = 0.0;
    double ctrl_high = 0.0;
  };
  static Servo servo_of(const Physics& physics, const char* name, int dof);
  void drive(const Servo& servo, double target, double feedforward);

  Simulation(Physics physics, const SimulationOptions& options, const SceneSpec* scene);
  void bind_elements();
  void bind_door();
  void bind_grasp();
  void read_geometry();
  void place_door(const DoorPlacement& placement);
  void set_door_dynamics(const DoorDynamics& dynamics);
  void place_valve(const ValvePlacement& placement);
  void set_valve_dynamics(const ValveDynamics& dynamics);
  void clear_history();
  void before_dynamics();
  void update_grip();
  double weld_strength() const;  // the grip's strength as the weld applies it (floored above 0)
  void scale_grip(double strength);
  void slip_if_overloaded();
  void after_dynamics(bool last_of_period);
  void update_latch();
  void measure();
  Vector6 converted_sensor_wrench() const;
  template <typename Selected_>
  Vector6 constraint_wrench(Selected_&& selected) const;
  Vector6 grasp_wrench() const;
  Vector6 tool_contact_wrench() const;
  int robot_dof(int i) const;
  Eigen::Matrix<double, 6, kCoordinates> robot_jacobian() const;
  Vector6 tool_wrench_to_xfrc(const Vector6& wrench) const;

  Physics physics_;
  SimulationOptions options_;
  std::unique_ptr<RobotModel> robot_model_;
  WrenchEstimator<double, kArmJoints> estimator_;
  std::mt19937_64 random_;
  ArmVector torque_bias_ = ArmVector::Zero();
  ArmVector torque_scale_ = ArmVector::Ones();
  std::vector<ArmVector> torque_history_;
  std::size_t history_next_ = 0;
  std::size_t history_count_ = 0;
  int substeps_ = 1;
  Measurement measurement_;
  std::vector<double> bias_;
  std::vector<double> acceleration_;
  std::vector<double> model_torque_;
  std::vector<double> previous_qvel_;

  Vector3 base_rate_targets_ = Vector3::Zero();
  ArmVector arm_velocity_targets_ = ArmVector::Zero();
  Vector6 applied_wrench_ = Vector6::Zero();
  std::optional<Operator> operator_;
  bool auto_grasp_ = false;
  WmmGeometry geometry_;

  int base_qpos_[kBaseCoordinates] = {};
  int base_dof_[kBaseCoordinates] = {};
  int arm_qpos_[kArmJoints] = {};
  int arm_dof_[kArmJoints] = {};
  std::array<Servo, kCoordinates> servos_{};
  int tool_body_ = -1;
  int load_body_ = -1;  // "calibration_load", optional
  int tool_site_ = -1;
  int sensor_site_ = -1;
  int force_sensor_adr_ = -1;
  int torque_sensor_adr_ = -1;
  int chassis_geom_ = -1;
  std::vector<int> obstacle_geoms_;
  int door_hinge_dof_ = -1;
  int door_hinge_qpos_ = -1;
  int lever_qpos_ = -1;
  int latch_eq_ = -1;
  int grasp_eq_ = -1;
  int grasp_site_ = -1;
  int grasped_body_ = -1;  // the weld's second body: the lever or the valve wheel
  int valve_qpos_ = -1;
  double latch_release_ = 0.0;
  double latch_engage_ = 0.0;
  double grasp_tolerance_distance_ = 0.0;
  Vector3 grasp_tolerance_rotation_ = Vector3::Zero();
  double grip_closing_time_ = 0.0;
  double grasp_solref_[2] = {0.0, 0.0};     // the weld's solref time constant, damping ratio at full strength
  double grasp_impedance_[2] = {0.0, 0.0};  // and its solimp d_min, d_max (grasp.xml)
  double grasp_engaged_at_ = 0.0;
  double grip_holding_force_ = std::numeric_limits<double>::infinity();
  bool grasp_slipped_ = false;
};

}  // namespace vamm::sim
