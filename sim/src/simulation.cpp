#include "vamm/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "robot_model.hpp"
#include "vamm/detail/minimum_jerk.hpp"

namespace vamm::sim {

namespace {

constexpr const char* kBaseJoints[kBaseCoordinates] = {"base_x", "base_y", "base_yaw"};
constexpr const char* kArmJointNames[kArmJoints] = {"joint_1", "joint_2", "joint_3", "joint_4",
                                                    "joint_5", "joint_6", "joint_7"};

std::vector<double> numeric(const Physics& physics, const std::string& name, int size) {
  const mjModel* m = physics.model();
  const int id = physics.require_id(mjOBJ_NUMERIC, name);
  if (m->numeric_size[id] != size)
    throw SimulationError("'" + physics.source() + "': numeric '" + name + "' must have " +
                          std::to_string(size) + " values");
  return std::vector<double>(m->numeric_data + m->numeric_adr[id],
                             m->numeric_data + m->numeric_adr[id] + size);
}

Eigen::Matrix3d matrix(const double* row_major) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(row_major);
}

Eigen::Quaterniond quaternion_of(const double* row_major) { return Eigen::Quaterniond(matrix(row_major)); }

// A box footprint on the floor: its four corners, counter-clockwise.
struct Footprint {
  Eigen::Vector2d corner[4];
};

Footprint footprint(const mjModel* m, const mjData* d, int geom) {
  const Eigen::Matrix3d r = matrix(d->geom_xmat + 9 * geom);
  const Eigen::Vector2d centre(d->geom_xpos[3 * geom], d->geom_xpos[3 * geom + 1]);
  const Eigen::Vector2d ax = r.block<2, 1>(0, 0).normalized() * m->geom_size[3 * geom];
  const Eigen::Vector2d ay = r.block<2, 1>(0, 1).normalized() * m->geom_size[3 * geom + 1];
  return Footprint{{centre + ax + ay, centre - ax + ay, centre - ax - ay, centre + ax - ay}};
}

// Separating-axis test of two convex quadrilaterals.
bool overlapping(const Footprint& a, const Footprint& b) {
  for (const Footprint* shape : {&a, &b}) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d edge = shape->corner[(i + 1) % 4] - shape->corner[i];
      const Eigen::Vector2d axis(-edge.y(), edge.x());
      double min_a = std::numeric_limits<double>::infinity(), max_a = -min_a, min_b = min_a, max_b = -min_a;
      for (int k = 0; k < 4; ++k) {
        min_a = std::min(min_a, axis.dot(a.corner[k]));
        max_a = std::max(max_a, axis.dot(a.corner[k]));
        min_b = std::min(min_b, axis.dot(b.corner[k]));
        max_b = std::max(max_b, axis.dot(b.corner[k]));
      }
      if (max_a < min_b || max_b < min_a) return false;
    }
  }
  return true;
}

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// Disjoint convex polygons: the closest pair always involves a corner of one and an edge of the other.
double footprint_distance(const Footprint& a, const Footprint& b) {
  if (overlapping(a, b)) return 0.0;
  double distance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) {
      distance = std::min(distance, point_segment_distance(a.corner[i], b.corner[k], b.corner[(k + 1) % 4]));
      distance = std::min(distance, point_segment_distance(b.corner[i], a.corner[k], a.corner[(k + 1) % 4]));
    }
  return distance;
}

bool is_descendant(const mjModel* m, int body, int ancestor) {
  for (int b = m->body_parentid[body]; b > 0; b = m->body_parentid[b])
    if (b == ancestor) return true;
  return false;
}

}  // namespace

// A velocity actuator of the model: kv, its effort limit (forcerange) and its velocity range (ctrlrange).
Simulation::Servo Simulation::servo_of(const Physics& physics, const char* name, int dof) {
  const mjModel* m = physics.model();
  Servo servo;
  servo.actuator = physics.require_id(mjOBJ_ACTUATOR, name);
  servo.dof = dof;
  servo.kv = m->actuator_gainprm[mjNGAIN * servo.actuator];
  const bool velocity_servo = m->actuator_biastype[servo.actuator] == mjBIAS_AFFINE &&
                              m->actuator_biasprm[mjNBIAS * servo.actuator + 2] == -servo.kv;
  if (!velocity_servo || !m->actuator_forcelimited[servo.actuator])
    throw SimulationError("'" + physics.source() + "': actuator '" + name +
                          "' must be a force-limited <velocity> servo");
  servo.effort = m->actuator_forcerange[2 * servo.actuator + 1];
  servo.ctrl_limited = m->actuator_ctrllimited[servo.actuator] != 0;
  servo.ctrl_low = m->actuator_ctrlrange[2 * servo.actuator];
  servo.ctrl_high = m->actuator_ctrlrange[2 * servo.actuator + 1];
  return servo;
}

SimulationOptions SimulationOptions::ideal() {
  SimulationOptions options;
  options.model_errors = ModelErrors{0.0, 0.0};
  options.torque_noise.noise_std.setZero();
  options.torque_noise.bias_max.setZero();
  options.torque_noise.scale_error_max = 0.0;
  options.torque_noise.delay_cycles = 0;
  options.acceleration = AccelerationSource::Simulator;
  options.estimator.cutoff_hz = 0.0;
  options.estimator.max_damping = 0.0;
  return options;
}

Coordinates Simulation::paper_q0() {
  Coordinates q = Coordinates::Zero();
  constexpr double degree = double(EIGEN_PI) / 180.0;
  q(6) = 53.0 * degree;
  q(8) = 37.0 * degree;
  return q;
}

namespace {

std::string models_dir_of(const SimulationOptions& options) {
  return options.models_dir.empty() ? default_models_dir() : options.models_dir;
}

}  // namespace

Simulation::Simulation(const SceneSpec& scene, const SimulationOptions& options)
    : Simulation(Physics::from_xml(compose_scene_xml(scene), models_dir_of(options) + "/vamm_scene.xml"),
                 options, &scene) {}

Simulation::Simulation(const std::string& mjcf_path, const SimulationOptions& options)
    : Simulation(Physics::from_file(mjcf_path), options, nullptr) {}

Simulation::Simulation(Physics physics, const SimulationOptions& options, const SceneSpec* scene)
    : physics_(std::move(physics)), options_(options), estimator_(options.estimator) {
  const double ratio = options_.control_period / physics_.timestep();
  substeps_ = static_cast<int>(std::lround(ratio));
  if (substeps_ < 1 || std::abs(ratio - substeps_) > 1e-9)
    throw SimulationError(
        "'" + physics_.source() + "': control_period = " + std::to_string(options_.control_period) +
        " s must be a whole multiple of the model's timestep " + std::to_string(physics_.timestep()) + " s");
  const double scale_error = options_.torque_noise.scale_error_max;
  if (!std::isfinite(scale_error) || scale_error < 0.0 || scale_error >= 1.0)
    throw SimulationError("'" + physics_.source() + "': torque_noise.scale_error_max = " +
                          std::to_string(scale_error) + " must be finite and in [0, 1)");
  if (options_.torque_noise.delay_cycles < 0)
    throw SimulationError("'" + physics_.source() + "': torque_noise.delay_cycles = " +
                          std::to_string(options_.torque_noise.delay_cycles) + " must be >= 0");
  bind_elements();
  read_geometry();
  if (scene != nullptr && has_door()) {
    place_door(scene->door_placement);
    set_door_dynamics(scene->door_dynamics);
  }
  if (scene != nullptr && has_valve()) {
    place_valve(scene->valve_placement);
    set_valve_dynamics(scene->valve_dynamics);
  }

  std::vector<int> arm_bodies;
  const int arm_base = physics_.require_id(mjOBJ_BODY, "base_link");
  for (int b = 1; b < physics_.model()->nbody; ++b)
    if (b != load_body_ && is_descendant(physics_.model(), b, arm_base)) arm_bodies.push_back(b);
  robot_model_ = std::make_unique<RobotModel>(physics_.model(), arm_bodies);
  const std::size_t nv = static_cast<std::size_t>(physics_.model()->nv);
  bias_.assign(nv, 0.0);
  model_torque_.assign(nv, 0.0);
  acceleration_.assign(nv, 0.0);
  previous_qvel_.assign(nv, 0.0);
  randomize(options_.seed);
  reset();
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::bind_elements() {
  const mjModel* m = physics_.model();
  for (int i = 0; i < kBaseCoordinates; ++i) {
    const int joint = physics_.require_id(mjOBJ_JOINT, kBaseJoints[i]);
    base_qpos_[i] = m->jnt_qposadr[joint];
    base_dof_[i] = m->jnt_dofadr[joint];
    servos_[static_cast<std::size_t>(i)] = servo_of(physics_, kBaseJoints[i], base_dof_[i]);
  }
  for (int i = 0; i < kArmJoints; ++i) {
    const int joint = physics_.require_id(mjOBJ_JOINT, kArmJointNames[i]);
    arm_qpos_[i] = m->jnt_qposadr[joint];
    arm_dof_[i] = m->jnt_dofadr[joint];
    servos_[static_cast<std::size_t>(kBaseCoordinates + i)] =
        servo_of(physics_, kArmJointNames[i], arm_dof_[i]);
  }
  // drive() enforces the effort limits on the total torque (servo + feedforward) itself.
  for (const Servo& servo : servos_) physics_.model()->actuator_forcelimited[servo.actuator] = 0;
  tool_body_ = physics_.require_id(mjOBJ_BODY, "tool");
  load_body_ = mj_name2id(m, mjOBJ_BODY, "calibration_load");
  tool_site_ = physics_.require_id(mjOBJ_SITE, "tool");
  sensor_site_ = physics_.require_id(mjOBJ_SITE, "ft_sensor");
  force_sensor_adr_ = m->sensor_adr[physics_.require_id(mjOBJ_SENSOR, "ft_force")];
  torque_sensor_adr_ = m->sensor_adr[physics_.require_id(mjOBJ_SENSOR, "ft_torque")];
  chassis_geom_ = physics_.require_id(mjOBJ_GEOM, "chassis");
  obstacle_geoms_.clear();
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    if (name != nullptr && std::strncmp(name, "obstacle", 8) == 0) obstacle_geoms_.push_back(g);
  }

  bind_door();
  const int valve = physics_.id(mjOBJ_JOINT, "valve_stem");
  if (valve >= 0) valve_qpos_ = m->jnt_qposadr[valve];
  // A door needs its grasp; a scene without the door may have another grasped body (the valve) or none.
  if (has_door() || physics_.id(mjOBJ_EQUALITY, "grasp") >= 0) bind_grasp();
}

void Simulation::bind_door() {
  const mjModel* m = physics_.model();
  const int hinge = physics_.id(mjOBJ_JOINT, "door_hinge");
  if (hinge < 0) return;
  door_hinge_dof_ = m->jnt_dofadr[hinge];
  door_hinge_qpos_ = m->jnt_qposadr[hinge];
  lever_qpos_ = m->jnt_qposadr[physics_.require_id(mjOBJ_JOINT, "lever_hinge")];
  latch_eq_ = physics_.require_id(mjOBJ_EQUALITY, "latch");
  latch_release_ = numeric(physics_, "vamm_latch_release", 1)[0];
  latch_engage_ = numeric(physics_, "vamm_latch_engage", 1)[0];
}

void Simulation::bind_grasp() {
  const mjModel* m = physics_.model();
  grasp_eq_ = physics_.require_id(mjOBJ_EQUALITY, "grasp");
  grasp_site_ = physics_.require_id(mjOBJ_SITE, "grasp");
  grasped_body_ = m->eq_obj2id[grasp_eq_];
  const std::vector<double> tolerance = numeric(physics_, "vamm_grasp_tolerance", 4);
  grasp_tolerance_distance_ = tolerance[0];
  grasp_tolerance_rotation_ << tolerance[1], tolerance[2], tolerance[3];
  set_grip_closing_time(numeric(physics_, "vamm_grip_closing_time", 1)[0]);
  if (physics_.id(mjOBJ_NUMERIC, "vamm_grip_holding_force") >= 0)
    set_grip_holding_force(numeric(physics_, "vamm_grip_holding_force", 1)[0]);
  for (int i = 0; i < 2; ++i) {
    grasp_solref_[i] = m->eq_solref[mjNREF * grasp_eq_ + i];
    grasp_impedance_[i] = m->eq_solimp[mjNIMP * grasp_eq_ + i];
  }
  if (!(grasp_solref_[0] > 0.0))
    throw SimulationError("'" + physics_.source() +
                          "': the grasp weld's solref must be a time constant (> 0), not " +
                          std::to_string(grasp_solref_[0]));
}

void Simulation::read_geometry() {
  geometry_.wheel_radius = numeric(physics_, "vamm_wheel_radius", 1)[0];
  geometry_.half_length = numeric(physics_, "vamm_half_length", 1)[0];
  geometry_.half_width = numeric(physics_, "vamm_half_width", 1)[0];
  const std::vector<double> mount = numeric(physics_, "vamm_mount", 4);
  geometry_.mount_position = Vector3(mount[0], mount[1], mount[2]);
  geometry_.mount_yaw = mount[3];
  geometry_.tool_length = numeric(physics_, "vamm_tool_length", 1)[0];
}

namespace {

// A static frame body stood on the floor at (x, y), turned by yaw about the vertical.
void stand_on_floor(Physics& physics, const char* frame_name, double x, double y, double yaw) {
  mjModel* m = physics.model();
  const int frame = physics.require_id(mjOBJ_BODY, frame_name);
  m->body_pos[3 * frame] = x;
  m->body_pos[3 * frame + 1] = y;
  m->body_pos[3 * frame + 2] = 0.0;
  m->body_quat[4 * frame] = std::cos(yaw / 2);
  m->body_quat[4 * frame + 1] = 0.0;
  m->body_quat[4 * frame + 2] = 0.0;
  m->body_quat[4 * frame + 3] = std::sin(yaw / 2);
}

// A resistance of the scene's mechanism (a damping, a friction, a spring's preload or rate), `field`
// naming it in the error.
double resistance(double value, const std::string& field, const std::string& source) {
  if (!std::isfinite(value) || value < 0.0)
    throw SimulationError("'" + source + "': " + field + " = " + std::to_string(value) +
                          " must be finite and >= 0");
  return value;
}

double door_parameter(double value, const std::string& name, const std::string& source) {
  return resistance(value, "door_dynamics." + name, source);
}

// A joint spring of MuJoCo from a preload at the joint's zero and a rate: stiffness `rate` about the
// reference angle -preload / rate.
void set_spring(mjModel* m, int joint, double preload, double rate, const std::string& name,
                const std::string& source) {
  preload = door_parameter(preload, name + "_preload", source);
  rate = door_parameter(rate, name + "_rate", source);
  if (preload > 0.0 && rate == 0.0)
    throw SimulationError("'" + source + "': door_dynamics." + name + "_preload = " +
                          std::to_string(preload) + " needs a positive " + name +
                          "_rate (a joint spring about a reference angle)");
  m->jnt_stiffness[joint] = rate;
  m->qpos_spring[m->jnt_qposadr[joint]] = rate > 0.0 ? -preload / rate : 0.0;
}

}  // namespace

void Simulation::place_door(const DoorPlacement& placement) {
  stand_on_floor(physics_, "door_frame", placement.x, placement.y, placement.yaw);
}

void Simulation::set_door_dynamics(const DoorDynamics& dynamics) {
  mjModel* m = physics_.model();
  const std::string& source = physics_.source();
  const int hinge = physics_.require_id(mjOBJ_JOINT, "door_hinge");
  const int lever = physics_.require_id(mjOBJ_JOINT, "lever_hinge");
  set_spring(m, hinge, dynamics.closer_preload, dynamics.closer_rate, "closer", source);
  set_spring(m, lever, dynamics.lever_preload, dynamics.lever_rate, "lever", source);
  const int hinge_dof = m->jnt_dofadr[hinge];
  m->dof_damping[hinge_dof] = door_parameter(dynamics.hinge_damping, "hinge_damping", source);
  m->dof_frictionloss[hinge_dof] = door_parameter(dynamics.hinge_friction, "hinge_friction", source);
  m->dof_damping[m->jnt_dofadr[lever]] = door_parameter(dynamics.lever_damping, "lever_damping", source);
}

void Simulation::place_valve(const ValvePlacement& placement) {
  stand_on_floor(physics_, "valve_frame", placement.x, placement.y, placement.yaw);
}

void Simulation::set_valve_dynamics(const ValveDynamics& dynamics) {
  mjModel* m = physics_.model();
  const int dof = m->jnt_dofadr[physics_.require_id(mjOBJ_JOINT, "valve_stem")];
  m->dof_frictionloss[dof] = resistance(dynamics.friction, "valve_dynamics.friction", physics_.source());
  m->dof_damping[dof] = resistance(dynamics.damping, "valve_dynamics.damping", physics_.source());
}

MecanumBase<double> Simulation::mecanum_base() const {
  return MecanumBase<double>(geometry_.wheel_radius, geometry_.half_length, geometry_.half_width);
}

void Simulation::randomize(std::uint64_t seed) {
  random_.seed(seed);
  robot_model_->randomize(options_.model_errors, random_);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < kArmJoints; ++i) torque_bias_(i) = options_.torque_noise.bias_max(i) * unit(random_);
  for (int i = 0; i < kArmJoints; ++i)
    torque_scale_(i) = 1.0 + options_.torque_noise.scale_error_max * unit(random_);
  estimator_.set_torque_offset(ArmVector::Zero());
  set_torque_sensitivity(ArmVector::Ones());
}

void Simulation::set_torque_sensitivity(const ArmVector& sensitivity) {
  const Validation v = estimator_.set_torque_sensitivity(sensitivity);
  if (!v.valid()) throw SimulationError(v);
}

void Simulation::reset() { reset(paper_q0()); }

void Simulation::reset(const Coordinates& q) {
  physics_.reset();
  mjData* d = physics_.data();
  for (int i = 0; i < kBaseCoordinates; ++i) d->qpos[base_qpos_[i]] = q(i);
  for (int i = 0; i < kArmJoints; ++i) d->qpos[arm_qpos_[i]] = q(kBaseCoordinates + i);
  clear_history();
}

void Simulation::reset_keyframe(const std::string& name) {
  physics_.reset_keyframe(name);
  clear_history();
}

void Simulation::clear_history() {
  mjModel* m = physics_.model();
  if (has_door()) {
    m->eq_active[latch_eq_] = 1;
    m->eq_data[mjNEQDATA * latch_eq_] = 0.0;
  }
  if (has_grasp()) {
    m->eq_active[grasp_eq_] = 0;
    scale_grip(1.0);
  }
  grasp_slipped_ = false;
  base_rate_targets_.setZero();
  arm_velocity_targets_.setZero();
  applied_wrench_.setZero();
  if (load_body_ >= 0) m->body_mass[load_body_] = 0.0;
  operator_.reset();
  estimator_.reset();
  torque_history_.assign(static_cast<std::size_t>(options_.torque_noise.delay_cycles) + 1, ArmVector::Zero());
  history_next_ = 0;
  history_count_ = 0;
  physics_.synchronize();
  measurement_ = Measurement();
  measurement_.time = time();
  measurement_.q = q();
  measurement_.qd = qd();
  measurement_.jacobian = arm_jacobian();
}

// Non-finite targets would reach MuJoCo's controls and make the next step diverge; like the library's
// hot path, a setter refuses them with a status and holds the robot still (zero target) instead.
Status Simulation::set_base_rates(const Vector3& rates) {
  const bool finite = rates.allFinite();
  base_rate_targets_ = finite ? rates : Vector3::Zero();
  return finite ? Status::Ok : Status::NonFiniteInput;
}

Status Simulation::set_arm_velocities(const ArmVector& velocities) {
  const bool finite = velocities.allFinite();
  arm_velocity_targets_ = finite ? velocities : ArmVector::Zero();
  return finite ? Status::Ok : Status::NonFiniteInput;
}

// A non-finite external wrench is refused and the previous one stays applied: the world does not
// change because a script passed garbage.
Status Simulation::apply_tool_wrench(const Vector6& wrench) {
  if (!wrench.allFinite()) return Status::NonFiniteInput;
  applied_wrench_ = wrench;
  return Status::Ok;
}

void Simulation::set_tool_load(double mass, const Vector3& offset) {
  if (load_body_ < 0)
    throw SimulationError("'" + physics_.source() + "' has no body \"calibration_load\" to hang a load on");
  if (!std::isfinite(mass) || mass < 0.0)
    throw SimulationError("tool load: mass = " + std::to_string(mass) + " must be finite and >= 0");
  if (!offset.allFinite()) throw SimulationError("tool load: offset is not finite");
  mjModel* m = physics_.model();
  m->body_mass[load_body_] = mass;
  Eigen::Map<Vector3>(m->body_ipos + 3 * load_body_) = offset;  // the body's frame is the tool frame
  physics_.synchronize();
}

double Simulation::tool_load_mass() const {
  return load_body_ < 0 ? 0.0 : physics_.model()->body_mass[load_body_];
}

void Simulation::attach_operator(const Operator& hand) {
  operator_ = hand;
  const Pose<double> tool = tool_pose();
  operator_->grab(tool.position, tool.orientation);
}

void Simulation::detach_operator() { operator_.reset(); }

void Simulation::step() {
  for (int s = 0; s < substeps_; ++s) {
    before_dynamics();
    physics_.step_dynamics();
    after_dynamics(s + 1 == substeps_);
    physics_.step_kinematics();
    update_latch();
  }
  slip_if_overloaded();
}

// At the current state (kinematics fresh): environment forces, servo targets, the arm's feedforward.
void Simulation::before_dynamics() {
  mjModel* m = physics_.model();
  mjData* d = physics_.data();
  if (auto_grasp_ && has_grasp() && !grasped()) try_grasp();
  if (grasped()) update_grip();

  Vector6 wrench = applied_wrench_;
  if (operator_) {
    const Pose<double> tool = tool_pose();
    wrench += operator_->wrench(time(), tool.position, tool.orientation, tool_twist());
  }
  measurement_.applied_wrench = wrench;
  Eigen::Map<Vector6>(d->xfrc_applied + 6 * tool_body_) = tool_wrench_to_xfrc(wrench);

  robot_model_->set_state(d->qpos, d->qvel);
  previous_qvel_.assign(d->qvel, d->qvel + m->nv);
  robot_model_->bias(bias_.data());
  for (int i = 0; i < kBaseCoordinates; ++i)
    drive(servos_[static_cast<std::size_t>(i)], base_rate_targets_(i), 0.0);
  for (int i = 0; i < kArmJoints; ++i) {
    const Servo& servo = servos_[static_cast<std::size_t>(kBaseCoordinates + i)];
    const double bias = bias_[static_cast<std::size_t>(servo.dof)];
    drive(servo, arm_velocity_targets_(i),
          options_.bias_feedforward ? std::clamp(bias, -servo.effort, servo.effort) : 0.0);
  }
  measurement_.time = time();
  measurement_.q = q();
  measurement_.qd = qd();
}

// A velocity servo with a feedforward, its total torque limited to the effort limit. Unsaturated,
// MuJoCo's velocity actuator applies kv (target - q') so that the implicit integrator treats kv
// implicitly (stiff servos on light links stay stable). Saturated, the actuator is switched off and the
// limit torque applied directly: MuJoCo 2.2.2's implicit integrator would otherwise keep the -kv
// velocity derivative of a clamped actuator and make the robot accelerate as if heavier by h kv.
void Simulation::drive(const Servo& servo, double target, double feedforward) {
  mjModel* m = physics_.model();
  mjData* d = physics_.data();
  const double command = servo.ctrl_limited ? std::clamp(target, servo.ctrl_low, servo.ctrl_high) : target;
  const double demand = feedforward + servo.kv * (command - d->qvel[servo.dof]);
  const bool saturated = std::abs(demand) > servo.effort;
  d->ctrl[servo.actuator] = command;
  m->actuator_gainprm[mjNGAIN * servo.actuator] = saturated ? 0.0 : servo.kv;
  m->actuator_biasprm[mjNBIAS * servo.actuator + 2] = saturated ? 0.0 : -servo.kv;
  d->qfrc_applied[servo.dof] = saturated ? std::clamp(demand, -servo.effort, servo.effort) : feedforward;
}

void Simulation::after_dynamics(bool last_of_period) {
  if (last_of_period) measure();
}

// Right after the dynamics: qacc, forces, sensors and kinematics belong to the state saved in
// before_dynamics; qvel is already the next one (for the finite-difference acceleration).
void Simulation::measure() {
  const mjModel* m = physics_.model();
  const mjData* d = physics_.data();
  const std::size_t nv = static_cast<std::size_t>(m->nv);
  acceleration_.assign(d->qacc, d->qacc + nv);
  if (options_.acceleration == AccelerationSource::FiniteDifference) {
    const double h = physics_.timestep();
    for (std::size_t i = 0; i < nv; ++i) acceleration_[i] = (d->qvel[i] - previous_qvel_[i]) / h;
  }
  robot_model_->inverse_dynamics(acceleration_.data(), model_torque_.data());

  for (int i = 0; i < kArmJoints; ++i) {
    const int dof = arm_dof_[i];
    measurement_.tau_true(i) = d->qfrc_actuator[dof] + d->qfrc_applied[dof] + d->qfrc_passive[dof] -
                               m->dof_armature[dof] * d->qacc[dof];
    measurement_.tau_model(i) = model_torque_[static_cast<std::size_t>(dof)];
  }

  std::normal_distribution<double> gaussian(0.0, 1.0);
  ArmVector read = torque_scale_.cwiseProduct(measurement_.tau_true) + torque_bias_;
  for (int i = 0; i < kArmJoints; ++i) read(i) += options_.torque_noise.noise_std(i) * gaussian(random_);
  torque_history_[history_next_] = read;
  history_next_ = (history_next_ + 1) % torque_history_.size();
  history_count_ = std::min(history_count_ + 1, torque_history_.size());
  // The oldest sample still held is delay_cycles old once the buffer is full.
  const std::size_t oldest = history_count_ < torque_history_.size() ? 0 : history_next_;
  measurement_.tau_sensor = torque_history_[oldest];

  measurement_.jacobian = arm_jacobian();
  measurement_.sensor_wrench = converted_sensor_wrench();
  measurement_.grasp_wrench = grasp_wrench();
  measurement_.contact_wrench = tool_contact_wrench();
  measurement_.true_wrench =
      measurement_.applied_wrench + measurement_.contact_wrench + measurement_.grasp_wrench;
  measurement_.estimator_status = estimator_.update(measurement_.tau_sensor, measurement_.tau_model,
                                                    measurement_.jacobian, control_period());
  measurement_.estimated_wrench = estimator_.wrench();
  measurement_.estimated_raw = estimator_.raw_wrench();
  measurement_.torque_residual = estimator_.residual();
}

// MuJoCo's force/torque sensor gives the force and torque the parent (bracelet) exerts on the tool at
// the sensor site, in the site frame. The tool is in equilibrium under that, its weight and f_ext, so
// (statically, as a real sensor's gravity compensation assumes) f_ext = -F - m g and the torque about
// the tool point follows from the lever arms of F and of the tool's weight. Exact for applied wrenches;
// for the weld and contacts see constraint_wrench.
Vector6 Simulation::converted_sensor_wrench() const {
  const mjModel* m = physics_.model();
  const mjData* d = physics_.data();
  const Eigen::Matrix3d r = matrix(d->site_xmat + 9 * sensor_site_);
  const Vector3 force = r * Eigen::Map<const Vector3>(d->sensordata + force_sensor_adr_);
  const Vector3 torque = r * Eigen::Map<const Vector3>(d->sensordata + torque_sensor_adr_);
  // The tool's own mass and centre: a calibration load below the sensor is a load it reads.
  const Vector3 weight = m->body_mass[tool_body_] * Eigen::Map<const Vector3>(m->opt.gravity);
  const Vector3 tool_point = Eigen::Map<const Vector3>(d->site_xpos + 3 * tool_site_);
  const Vector3 sensor_point = Eigen::Map<const Vector3>(d->site_xpos + 3 * sensor_site_);
  const Vector3 centre_of_mass = Eigen::Map<const Vector3>(d->xipos + 3 * tool_body_);
  Vector6 wrench;
  wrench.head<3>() = -force - weight;
  wrench.tail<3>() =
      -torque - (sensor_point - tool_point).cross(force) - (centre_of_mass - tool_point).cross(weight);
  return wrench;
}

// A constraint acting on the tool body alone (among the robot's bodies) contributes J_r^T W to the
// robot's generalized forces, for the wrench W it exerts at the tool point; W follows exactly from its
// rows of efc_J and efc_force, the very forces the dynamics used. (MuJoCo 2.2.2's force/torque sensor
// gets contacts right but books the weld's torque wrongly.)
template <typename Selected_>
Vector6 Simulation::constraint_wrench(Selected_&& selected) const {
  const mjModel* m = physics_.model();
  const mjData* d = physics_.data();
  Eigen::Matrix<double, kCoordinates, 1> generalized = Eigen::Matrix<double, kCoordinates, 1>::Zero();
  bool any = false;
  for (int row = 0; row < d->nefc; ++row) {
    if (!selected(row)) continue;
    any = true;
    for (int i = 0; i < kCoordinates; ++i)
      generalized(i) += d->efc_J[row * m->nv + robot_dof(i)] * d->efc_force[row];
  }
  if (!any) return Vector6::Zero();
  const Eigen::Matrix<double, 6, kCoordinates> j = robot_jacobian();
  return (j * j.transpose()).ldlt().solve(j * generalized);
}

Vector6 Simulation::grasp_wrench() const {
  const mjData* d = physics_.data();
  return constraint_wrench(
      [&](int row) { return d->efc_type[row] == mjCNSTR_EQUALITY && d->efc_id[row] == grasp_eq_; });
}

// Contacts between the tool's geoms and anything but the robot.
Vector6 Simulation::tool_contact_wrench() const {
  const mjModel* m = physics_.model();
  const mjData* d = physics_.data();
  return constraint_wrench([&](int row) {
    if (d->efc_type[row] < mjCNSTR_CONTACT_FRICTIONLESS) return false;
    const mjContact& contact = d->contact[d->efc_id[row]];
    return (m->geom_bodyid[contact.geom1] == tool_body_) != (m->geom_bodyid[contact.geom2] == tool_body_);
  });
}

int Simulation::robot_dof(int i) const {
  return i < kBaseCoordinates ? base_dof_[i] : arm_dof_[i - kBaseCoordinates];
}

Eigen::Matrix<double, 6, kCoordinates> Simulation::robot_jacobian() const {
  const mjModel* m = physics_.model();
  std::vector<double> jacobian(static_cast<std::size_t>(6 * m->nv));
  mj_jacSite(m, physics_.data(), jacobian.data(), jacobian.data() + 3 * m->nv, tool_site_);
  Eigen::Matrix<double, 6, kCoordinates> result;
  for (int row = 0; row < 6; ++row)
    for (int i = 0; i < kCoordinates; ++i)
      result(row, i) = jacobian[static_cast<std::size_t>(row * m->nv + robot_dof(i))];
  return result;
}

// xfrc_applied acts at the body's centre of mass: move the torque there.
Vector6 Simulation::tool_wrench_to_xfrc(const Vector6& wrench) const {
  const mjData* d = physics_.data();
  const Vector3 tool_point = Eigen::Map<const Vector3>(d->site_xpos + 3 * tool_site_);
  const Vector3 centre_of_mass = Eigen::Map<const Vector3>(d->xipos + 3 * tool_body_);
  Vector6 xfrc;
  xfrc.head<3>() = wrench.head<3>();
  xfrc.tail<3>() = wrench.tail<3>() + (tool_point - centre_of_mass).cross(wrench.head<3>());
  return xfrc;
}

void Simulation::update_latch() {
  if (!has_door()) return;
  mjModel* m = physics_.model();
  const mjData* d = physics_.data();
  const double lever = d->qpos[lever_qpos_];
  const double door = d->qpos[door_hinge_qpos_];
  if (m->eq_active[latch_eq_] && lever > latch_release_) {
    m->eq_active[latch_eq_] = 0;
  } else if (!m->eq_active[latch_eq_] && std::abs(door) < latch_engage_ && lever < latch_release_) {
    // The bolt snaps in where the door is, so re-latching makes no jump.
    m->eq_data[mjNEQDATA * latch_eq_] = door;
    m->eq_active[latch_eq_] = 1;
  }
}

double Simulation::time() const { return physics_.time(); }

Vector3 Simulation::base_pose() const {
  const mjData* d = physics_.data();
  return Vector3(d->qpos[base_qpos_[0]], d->qpos[base_qpos_[1]], d->qpos[base_qpos_[2]]);
}

Vector3 Simulation::base_rates() const {
  const mjData* d = physics_.data();
  return Vector3(d->qvel[base_dof_[0]], d->qvel[base_dof_[1]], d->qvel[base_dof_[2]]);
}

ArmVector Simulation::arm_positions() const {
  ArmVector q;
  for (int i = 0; i < kArmJoints; ++i) q(i) = physics_.data()->qpos[arm_qpos_[i]];
  return q;
}

ArmVector Simulation::arm_velocities() const {
  ArmVector qd;
  for (int i = 0; i < kArmJoints; ++i) qd(i) = physics_.data()->qvel[arm_dof_[i]];
  return qd;
}

Vector3 Simulation::base_forces() const {
  Vector3 force;
  for (int i = 0; i < kBaseCoordinates; ++i)
    force(i) = physics_.data()->qfrc_actuator[base_dof_[i]] + physics_.data()->qfrc_applied[base_dof_[i]];
  return force;
}

ArmVector Simulation::arm_torques() const {
  ArmVector tau;
  for (int i = 0; i < kArmJoints; ++i)
    tau(i) = physics_.data()->qfrc_actuator[arm_dof_[i]] + physics_.data()->qfrc_applied[arm_dof_[i]];
  return tau;
}

Coordinates Simulation::q() const {
  Coordinates result;
  result << base_pose(), arm_positions();
  return result;
}

Coordinates Simulation::qd() const {
  Coordinates result;
  result << base_rates(), arm_velocities();
  return result;
}

Pose<double> Simulation::tool_pose() const {
  const mjData* d = physics_.data();
  Pose<double> pose;
  pose.position = Eigen::Map<const Vector3>(d->site_xpos + 3 * tool_site_);
  pose.orientation = quaternion_of(d->site_xmat + 9 * tool_site_);
  return pose;
}

Vector6 Simulation::tool_twist() const {
  double velocity[6];
  mj_objectVelocity(physics_.model(), physics_.data(), mjOBJ_SITE, tool_site_, velocity, 0);
  Vector6 twist;
  twist << velocity[3], velocity[4], velocity[5], velocity[0], velocity[1], velocity[2];
  return twist;
}

ArmJacobian Simulation::arm_jacobian() const { return robot_jacobian().rightCols<kArmJoints>(); }

double Simulation::door_angle() const { return has_door() ? physics_.data()->qpos[door_hinge_qpos_] : 0.0; }

double Simulation::lever_angle() const { return has_door() ? physics_.data()->qpos[lever_qpos_] : 0.0; }

bool Simulation::latched() const { return has_door() && physics_.model()->eq_active[latch_eq_] != 0; }

double Simulation::valve_angle() const { return has_valve() ? physics_.data()->qpos[valve_qpos_] : 0.0; }

bool Simulation::grasped() const { return has_grasp() && physics_.model()->eq_active[grasp_eq_] != 0; }

double Simulation::grasp_distance() const {
  if (!has_grasp()) return std::numeric_limits<double>::infinity();
  const mjData* d = physics_.data();
  return (Eigen::Map<const Vector3>(d->site_xpos + 3 * tool_site_) -
          Eigen::Map<const Vector3>(d->site_xpos + 3 * grasp_site_))
      .norm();
}

double Simulation::grasp_angle() const {
  if (!has_grasp()) return std::numeric_limits<double>::infinity();
  const mjData* d = physics_.data();
  return quaternion_of(d->site_xmat + 9 * grasp_site_)
      .angularDistance(quaternion_of(d->site_xmat + 9 * tool_site_));
}

Vector3 Simulation::grasp_rotation() const {
  if (!has_grasp()) return Vector3::Constant(std::numeric_limits<double>::infinity());
  const mjData* d = physics_.data();
  const Eigen::Quaterniond grasp = quaternion_of(d->site_xmat + 9 * grasp_site_);
  const Eigen::AngleAxisd turn(grasp.conjugate() * quaternion_of(d->site_xmat + 9 * tool_site_));
  return turn.angle() * turn.axis();
}

bool Simulation::try_grasp() {
  if (!has_grasp()) return false;
  if (grasped()) return true;
  if (grasp_slipped_) return false;
  if (grasp_distance() > grasp_tolerance_distance_) return false;
  if ((grasp_rotation().cwiseAbs().array() > grasp_tolerance_rotation_.array()).any()) return false;
  // Hold the relative pose found now (the grasped body in the tool body's frame, MuJoCo's weld relpose),
  // with the anchor at that body's origin: the constraint starts satisfied, so no force jumps in.
  mjModel* m = physics_.model();
  const mjData* d = physics_.data();
  const Eigen::Matrix3d tool_rotation = matrix(d->xmat + 9 * tool_body_);
  const Vector3 relative_position =
      tool_rotation.transpose() * (Eigen::Map<const Vector3>(d->xpos + 3 * grasped_body_) -
                                   Eigen::Map<const Vector3>(d->xpos + 3 * tool_body_));
  const Eigen::Quaterniond relative_orientation =
      quaternion_of(d->xmat + 9 * tool_body_).conjugate() * quaternion_of(d->xmat + 9 * grasped_body_);
  double* data = m->eq_data + mjNEQDATA * grasp_eq_;
  data[0] = data[1] = data[2] = 0.0;
  data[3] = relative_position.x();
  data[4] = relative_position.y();
  data[5] = relative_position.z();
  data[6] = relative_orientation.w();
  data[7] = relative_orientation.x();
  data[8] = relative_orientation.y();
  data[9] = relative_orientation.z();
  m->eq_active[grasp_eq_] = 1;
  grasp_engaged_at_ = time();
  update_grip();
  physics_.synchronize();
  return true;
}

double Simulation::grip_strength() const {
  if (!grasped()) return 0.0;
  return vamm::detail::minimum_jerk(time() - grasp_engaged_at_, grip_closing_time_).progress;
}

void Simulation::set_grip_closing_time(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds))
    throw SimulationError("'" + physics_.source() + "': grip closing time " + std::to_string(seconds) +
                          " s must be finite and >= 0");
  grip_closing_time_ = seconds;
}

// MuJoCo's soft constraint: a1 + d (b v + k r) = (1 - d) a0, with impedance d (solimp), b = 2 / (d_max tc)
// and k = d / (d_max tc zeta)^2 (solref tc, zeta), so the constraint force m (a1 - a0) is
// -m (d a0 + d b v + d k r). Scaling d by the strength s, tc by 1 / s and zeta by sqrt(s) leaves b and
// k as they are and scales d, d b and d k, so the whole force, by s: a grip of strength s pulls with s
// times the force of the full grip in the same state. (Scaling d alone would leave d b and d k, and with
// them the hold on the relative velocity, at full strength.) s is floored at 2e-4, above MuJoCo's
// smallest impedance mjMINIMP = 1e-4.
void Simulation::update_grip() { scale_grip(weld_strength()); }

double Simulation::weld_strength() const {
  constexpr double kWeakestGrip = 2e-4;
  return std::max(grip_strength(), kWeakestGrip);
}

void Simulation::scale_grip(double strength) {
  mjModel* m = physics_.model();
  mjtNum* impedance = m->eq_solimp + mjNIMP * grasp_eq_;
  mjtNum* reference = m->eq_solref + mjNREF * grasp_eq_;
  impedance[0] = strength * grasp_impedance_[0];
  impedance[1] = strength * grasp_impedance_[1];
  reference[0] = grasp_solref_[0] / strength;
  reference[1] = grasp_solref_[1] * std::sqrt(strength);
}

void Simulation::set_grip_holding_force(double newtons) {
  if (!(newtons > 0.0))
    throw SimulationError("'" + physics_.source() + "': grip holding force " + std::to_string(newtons) +
                          " N must be > 0 (infinity: a grip that never slips)");
  grip_holding_force_ = newtons;
}

// Friction between the pads and the bar carries the load: at most the holding force at full strength,
// and in proportion while the fingers close (the weld's force scales with the strength too).
void Simulation::slip_if_overloaded() {
  if (!grasped()) return;
  if (!(measurement_.grasp_wrench.head<3>().norm() > weld_strength() * grip_holding_force_)) return;
  release_grasp();
  grasp_slipped_ = true;
}

void Simulation::release_grasp() {
  if (!grasped()) return;
  physics_.model()->eq_active[grasp_eq_] = 0;
  scale_grip(1.0);  // the model's own weld parameters again
  physics_.synchronize();
}

double Simulation::base_obstacle_clearance() const {
  const mjModel* m = physics_.model();
  const mjData* d = physics_.data();
  const Footprint chassis = footprint(m, d, chassis_geom_);
  double clearance = std::numeric_limits<double>::infinity();
  for (int geom : obstacle_geoms_)
    clearance = std::min(clearance, footprint_distance(chassis, footprint(m, d, geom)));
  return clearance;
}

}  // namespace vamm::sim
