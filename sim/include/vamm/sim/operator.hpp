#pragma once
// A simulated operator for hand guiding (Sec. 4.3): a hand holding the tool, modelled as a spring-damper
// between the tool point and an anchor that the operator moves along a minimum-jerk profile, then lets
// go. The wrench it returns is the one the hand exerts on the robot at the tool point, world axes:
// the DESIGN.md f_ext. Parameters vary from trial to trial (sample_operator).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>

namespace vamm::sim {

struct OperatorParameters {
  // Hand and arm of a person holding a tool firmly: translational stiffness and damping (REFERENCE
  // section 7 uses 8000 N/m and 60 N s/m; human arm endpoint stiffness is a few hundred to a few
  // thousand N/m relaxed and above 5000 N/m when gripping and co-contracted).
  double stiffness = 8000.0;
  double damping = 60.0;
  // Rotational grip about the tool point; 0 by default: the paper's experiment pushes along x only.
  double rotational_stiffness = 0.0;
  double rotational_damping = 0.0;
  // The motion: starting at start_time, the anchor moves by displacement (world axes) in duration
  // seconds along a minimum-jerk profile; the hand lets go at release_time (the paper's Fig. 9: contact
  // from 1.95 s to 5.42 s, about 20 mm along x).
  Eigen::Vector3d displacement = Eigen::Vector3d(0.02, 0.0, 0.0);
  double start_time = 1.95;
  double duration = 2.5;
  double release_time = 5.42;
};

// Relative spread of the trial-to-trial variation: each factor is drawn uniformly in [1 - f, 1 + f],
// the timing offset uniformly in [-timing, +timing] seconds (the same offset moves start and release).
struct OperatorVariation {
  double stiffness = 0.25;
  double damping = 0.25;
  double displacement = 0.15;
  double duration = 0.15;
  double timing = 0.2;
};

OperatorParameters sample_operator(const OperatorParameters& nominal, const OperatorVariation& variation,
                                   std::mt19937_64& random);

class Operator {
 public:
  explicit Operator(const OperatorParameters& parameters = OperatorParameters());

  // The hand closes on the tool where it is now: the anchor starts at this pose.
  void grab(const Eigen::Vector3d& tool_position, const Eigen::Quaterniond& tool_orientation);

  // Anchor position and velocity at time t.
  Eigen::Vector3d anchor(double t) const;
  Eigen::Vector3d anchor_velocity(double t) const;
  bool holding(double t) const { return grabbed_ && t < parameters_.release_time; }

  // [f; tau] the hand exerts on the robot at the tool point; zero before grab and after release.
  Eigen::Matrix<double, 6, 1> wrench(double t, const Eigen::Vector3d& tool_position,
                                     const Eigen::Quaterniond& tool_orientation,
                                     const Eigen::Matrix<double, 6, 1>& tool_twist) const;

  const OperatorParameters& parameters() const noexcept { return parameters_; }

 private:
  double progress(double t) const;
  double progress_rate(double t) const;

  OperatorParameters parameters_;
  bool grabbed_ = false;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation_ = Eigen::Quaterniond::Identity();
};

}  // namespace vamm::sim
