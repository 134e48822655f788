#pragma once
// The firmware-safe core: Eigen only, no heap, no iostream, no exceptions on the hot path.
// vamm/urdf.hpp (urdfdom) is deliberately not included here.
#include "vamm/error.hpp"
#include "vamm/status.hpp"
#include "vamm/version.hpp"

#include "vamm/pose.hpp"
#include "vamm/quaternion.hpp"

#include "vamm/admittance.hpp"
#include "vamm/admittance_state.hpp"
#include "vamm/gains.hpp"
#include "vamm/lyapunov_monitor.hpp"

#include "vamm/base.hpp"
#include "vamm/chain.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"
#include "vamm/redundancy.hpp"
#include "vamm/manipulability.hpp"
#include "vamm/joint_limits.hpp"
#include "vamm/joint_range.hpp"

#include "vamm/estimation.hpp"
#include "vamm/torque_sensitivity.hpp"

#include "vamm/controller.hpp"

#include "vamm/base_path.hpp"
#include "vamm/door.hpp"
#include "vamm/door_sequencer.hpp"
#include "vamm/door_trajectory.hpp"
#include "vamm/pose_motion.hpp"
#include "vamm/hinge_estimator.hpp"
#include "vamm/lever_release.hpp"
#include "vamm/swing_replanner.hpp"
#include "vamm/valve.hpp"
#include "vamm/valve_trajectory.hpp"
