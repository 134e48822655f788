#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include <string>
#include <tuple>
#include <vector>

#include "bindings.hpp"
#include "vamm/door_sequencer.hpp"

namespace py = pybind11;

namespace vamm::python {

namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using PyBasePath = BasePath<double, kPythonObstacles>;
using PyDoorSequencer = DoorSequencer<double, kPythonObstacles>;
void bind_door_model(py::module_& m) {
  py::enum_<HingeSide>(m, "HingeSide", "Side of the hinge as seen from the side the door is pushed from.")
      .value("LEFT", HingeSide::Left)
      .value("RIGHT", HingeSide::Right);

  using P = DoorParameters<double>;
  py::class_<P>(
      m, "DoorParameters",
      "A hinged door with a lever handle (defaults: the simulation's default door). Door frame: hinge\n"
      "axis at the floor, u = (cos yaw, sin yaw, 0) along the closed panel toward the free edge, the\n"
      "push direction n = +-(up x u) by hinge side. Lengths in m, angles in rad.")
      .def(py::init<>())
      .def_readwrite("hinge_position", &P::hinge_position, "where the hinge axis meets the floor, (3,)")
      .def_readwrite("yaw", &P::yaw)
      .def_readwrite("hinge_side", &P::hinge_side)
      .def_readwrite("panel_width", &P::panel_width)
      .def_readwrite("lever_axis_distance", &P::lever_axis_distance,
                     "lever axis from the hinge axis, along u")
      .def_readwrite("lever_height", &P::lever_height)
      .def_readwrite("handle_standoff", &P::handle_standoff, "grasp point in front of the hinge plane")
      .def_readwrite("grasp_radius", &P::grasp_radius, "grasp point from the lever axis, toward the hinge")
      .def_readwrite("lever_throw", &P::lever_throw)
      .def_readwrite("latch_release", &P::latch_release)
      .def_readwrite("opening_limit", &P::opening_limit);

  using D = Door<double>;
  py::class_<D>(
      m, "Door",
      "Grasp frame of a gripper holding the lever, for any lever angle (positive: pressed down) and\n"
      "door angle (positive: open). Tool z into the door, tool x down; quaternions [w, x, y, z].")
      .def(py::init<const P&>(), py::arg("parameters") = P(), "Validates (ValueError names a bad field).")
      .def_property_readonly("parameters", &D::parameters)
      .def_property_readonly("hinge_axis", [](const D& d) -> Vec3 { return d.hinge_axis(); })
      .def_property_readonly("hinge_position", [](const D& d) -> Vec3 { return d.hinge_position(); })
      .def("panel_direction", &D::panel_direction, py::arg("door_angle") = 0.0)
      .def("push_direction", &D::push_direction, py::arg("door_angle") = 0.0)
      .def("lever_axis", &D::lever_axis, py::arg("door_angle") = 0.0)
      .def("lever_axis_point", &D::lever_axis_point, py::arg("door_angle") = 0.0)
      .def(
          "lever_axis_point_held",
          [](const D& d, const Vec3& p, const Vec4& q) -> Vec3 {
            return d.lever_axis_point_held(make_pose(p, q));
          },
          py::arg("grasp_position"), py::arg("grasp_orientation"),
          "The lever axis point implied by a gripper frame holding the bar (position, wxyz): on a circle\n"
          "about the hinge whatever the lever angle, the point to fit the hinge to.")
      .def("lever_past_release", &D::lever_past_release, py::arg("lever_angle"))
      .def("grasp_position", &D::grasp_position, py::arg("lever_angle"), py::arg("door_angle"))
      .def(
          "grasp_orientation",
          [](const D& d, double lever, double door) { return to_wxyz(d.grasp_orientation(lever, door)); },
          py::arg("lever_angle"), py::arg("door_angle"))
      .def(
          "grasp_pose",
          [](const D& d, double lever, double door) {
            const Pose<double> p = d.grasp_pose(lever, door);
            return std::make_tuple(Vec3(p.position), to_wxyz(p.orientation));
          },
          py::arg("lever_angle"), py::arg("door_angle"), "(position, quaternion wxyz)")
      .def("grasp_twist", &D::grasp_twist, py::arg("lever_angle"), py::arg("door_angle"),
           py::arg("lever_rate"), py::arg("door_rate"), "[v; omega] in world axes, (6,)");

  m.def(
      "door_about_hinge",
      [](const P& estimate, const Vec2& hinge_xy, const Vec3& closed_lever_axis_point) {
        return door_about_hinge(estimate, hinge_xy, closed_lever_axis_point);
      },
      py::arg("estimate"), py::arg("hinge_xy"), py::arg("closed_lever_axis_point"),
      "The estimate re-anchored on a fitted hinge (world x, y) and its lever axis point observed at the\n"
      "door's closed angle: hinge place, lever distance, panel yaw and lever height from them, the rest\n"
      "the estimate's. DoorParameters; Door(...) of them raises ValueError naming the field on a bad fit.");
}

void bind_trajectory(py::module_& m) {
  m.def(
      "minimum_jerk_pose",
      [](const Vec3& p0, const Vec4& q0, const Vec3& p1, const Vec4& q1, double elapsed, double duration) {
        Pose<double> pose;
        Twist<double> twist;
        const Status s =
            minimum_jerk_pose(make_pose(p0, q0), make_pose(p1, q1), elapsed, duration, pose, twist);
        return pose_twist(s, pose, twist);
      },
      py::arg("from_position"), py::arg("from_orientation"), py::arg("to_position"),
      py::arg("to_orientation"), py::arg("elapsed"), py::arg("duration"),
      "Minimum-jerk move between two poses (straight line, shortest rotation): (position, wxyz, twist).");

  using P = DoorTrajectoryParameters<double>;
  py::class_<P>(m, "DoorTrajectoryParameters", "Timing and targets of the door arcs [m, s, rad].")
      .def(py::init<>())
      .def_readwrite("pregrasp_distance", &P::pregrasp_distance)
      .def_readwrite("insert_duration", &P::insert_duration)
      .def_readwrite("press_duration", &P::press_duration)
      .def_readwrite("swing_angle", &P::swing_angle)
      .def_readwrite("swing_duration", &P::swing_duration);

  using T = DoorTrajectory<double>;
  py::class_<T>(
      m, "DoorTrajectory",
      "EE references from door parameters: insertion onto the bar, lever-press arc, door-swing arc.\n"
      "Each call returns (position, quaternion wxyz, twist [v; omega]).")
      .def(py::init<const Door<double>&, const P&>(), py::arg("door"), py::arg("parameters") = P())
      .def_property_readonly("door", &T::door)
      .def_property_readonly("parameters", &T::parameters)
      .def("grasp_pose", fixed_pose<T>(&T::grasp_pose))
      .def("pregrasp_pose", fixed_pose<T>(&T::pregrasp_pose))
      .def("insertion", planned_pose<T>(&T::insertion), py::arg("elapsed"))
      .def(
          "door_arc",
          [](const T& t, double press_elapsed, double swing_elapsed) {
            Pose<double> pose;
            Twist<double> twist;
            const Status s = t.door_arc(press_elapsed, swing_elapsed, pose, twist);
            return pose_twist(s, pose, twist);
          },
          py::arg("press_elapsed"), py::arg("swing_elapsed") = -1.0,
          "The press arc while swing_elapsed <= 0, then the swing about the hinge.")
      .def(
          "lever_profile",
          [](const T& t, double e) {
            const auto profile = t.lever_profile(e);
            return std::make_tuple(profile.progress, profile.rate);
          },
          py::arg("press_elapsed"), "(lever angle, rate)")
      .def(
          "door_profile",
          [](const T& t, double e) {
            const auto profile = t.door_profile(e);
            return std::make_tuple(profile.progress, profile.rate);
          },
          py::arg("swing_elapsed"), "(door angle, rate)")
      .def_property_readonly("total_duration", &T::total_duration);
}

void bind_base_path(py::module_& m) {
  py::enum_<PlanStatus>(m, "PlanStatus", "Result of a planning call.")
      .value("OK", PlanStatus::Ok)
      .value("NON_FINITE_INPUT", PlanStatus::NonFiniteInput)
      .value("INVALID_CONFIGURATION", PlanStatus::InvalidConfiguration)
      .value("INVALID_OBSTACLE", PlanStatus::InvalidObstacle)
      .value("TOO_MANY_OBSTACLES", PlanStatus::TooManyObstacles)
      .value("START_BLOCKED", PlanStatus::StartBlocked)
      .value("GOAL_BLOCKED", PlanStatus::GoalBlocked)
      .value("NO_PATH", PlanStatus::NoPath)
      .value("WRONG_PHASE", PlanStatus::WrongPhase)
      .value("BUSY", PlanStatus::Busy)
      .def("__str__", [](PlanStatus s) { return to_string(s); })
      .def_property_readonly("ok", [](PlanStatus s) { return s == PlanStatus::Ok; });

  using B = GroundBox<double>;
  py::class_<B>(m, "GroundBox", "An axis-aligned box on the ground: centre (x, y), half side lengths.")
      .def(py::init([](const Vec2& c, const Vec2& h) {
             return B{c, h};
           }),
           py::arg("center"), py::arg("half_extents"))
      .def_readwrite("center", &B::center)
      .def_readwrite("half_extents", &B::half_extents);

  using P = BasePathParameters<double>;
  py::class_<P>(m, "BasePathParameters", "Footprint, clearance margin and leg bounds of the base path.")
      .def(py::init<>())
      .def_readwrite("footprint_half_extents", &P::footprint_half_extents,
                     "(half length, half width), base frame")
      .def_readwrite("clearance_margin", &P::clearance_margin)
      .def_readwrite("max_speed", &P::max_speed)
      .def_readwrite("max_acceleration", &P::max_acceleration);

  py::class_<PyBasePath>(
      m, "BasePath",
      "Shortest base path at constant yaw around inflated ground boxes (up to 16), timed by\n"
      "minimum-jerk legs that stop at each via point.")
      .def(py::init<const P&>(), py::arg("parameters") = P())
      .def_property_readonly("parameters", &PyBasePath::parameters)
      .def("add_obstacle", &PyBasePath::add_obstacle, py::arg("box"))
      .def("clear_obstacles", &PyBasePath::clear_obstacles)
      .def_property_readonly("obstacles",
                             [](const PyBasePath& p) {
                               std::vector<B> boxes;
                               for (int i = 0; i < p.obstacle_count(); ++i) boxes.push_back(p.obstacle(i));
                               return boxes;
                             })
      .def(
          "plan",
          [](PyBasePath& p, const Vec2& start, const Vec2& goal, double yaw) {
            return p.plan(start, goal, yaw);
          },
          py::arg("start"), py::arg("goal"), py::arg("yaw") = 0.0)
      .def_property_readonly("planned", &PyBasePath::planned)
      .def_property_readonly("waypoints",
                             [](const PyBasePath& p) {
                               Eigen::MatrixX2d w(p.waypoint_count(), 2);
                               for (int i = 0; i < p.waypoint_count(); ++i)
                                 w.row(i) = p.waypoint(i).transpose();
                               return w;
                             })
      .def_property_readonly("segment_start_times",
                             [](const PyBasePath& p) {
                               std::vector<double> t;
                               for (int i = 0; i < p.segment_count(); ++i)
                                 t.push_back(p.segment_start_time(i));
                               return t;
                             })
      .def_property_readonly("segment_durations",
                             [](const PyBasePath& p) {
                               std::vector<double> t;
                               for (int i = 0; i < p.segment_count(); ++i) t.push_back(p.segment_duration(i));
                               return t;
                             })
      .def_property_readonly("duration", &PyBasePath::duration)
      .def_property_readonly("length", &PyBasePath::length)
      .def_property_readonly("minimum_clearance", &PyBasePath::minimum_clearance)
      .def_property_readonly("footprint_extent",
                             [](const PyBasePath& p) -> Vec2 { return p.footprint_extent(); })
      .def(
          "sample",
          [](const PyBasePath& p, double t) {
            Vec2 position = Vec2::Zero(), velocity = Vec2::Zero();
            const Status s = p.sample(t, position, velocity);
            if (s != Status::Ok) throw py::value_error(std::string("vamm: ") + to_string(s));
            return std::make_tuple(position, velocity);
          },
          py::arg("t"), "(position, velocity) of x_b^d at time t");
}

void bind_sequencer(py::module_& m) {
  py::enum_<DoorPhase>(m, "DoorPhase", "Phases of the door task; A-E as in the paper's Fig. 13a.")
      .value("IDLE", DoorPhase::Idle)
      .value("AVOID", DoorPhase::Avoid)
      .value("APPROACH", DoorPhase::Approach)
      .value("GRASP", DoorPhase::Grasp)
      .value("PRESS", DoorPhase::Press)
      .value("PUSH", DoorPhase::Push)
      .value("DONE", DoorPhase::Done)
      .value("ABORTED", DoorPhase::Aborted)
      .def("__str__", [](DoorPhase p) { return to_string(p); })
      .def_property_readonly("letter", [](DoorPhase p) { return std::string(1, phase_letter(p)); });

  using L = LeverReleaseParameters<double>;
  py::class_<L>(m, "LeverReleaseParameters",
                "Letting the lever go in E (beyond the paper): the press stops when the latch lets go, and\n"
                "the lever turns back to rest_angle once the door reference has passed clear_door_angle.")
      .def(py::init<>())
      .def_readwrite("enabled", &L::enabled, "off: the lever is held at the plan's throw through E")
      .def_readwrite("stop_duration", &L::stop_duration, "the press's deceleration after the latch [s]")
      .def_readwrite("clear_door_angle", &L::clear_door_angle, "the door angle the bolt clears at [rad]")
      .def_readwrite("rest_angle", &L::rest_angle, "where the lever returns to, clear of its stop [rad]")
      .def_readwrite("return_duration", &L::return_duration, "[s]");

  using R = LeverRelease<double>;
  py::class_<R>(m, "LeverRelease", "The lever reference's profile after the latch lets go.")
      .def(py::init<const L&>(), py::arg("parameters") = L())
      .def(
          "begin",
          [](R& r, double time, double angle, double rate) {
            detail::MinimumJerk<double> pressed;
            pressed.progress = angle;
            pressed.rate = rate;
            return r.begin(time, pressed);
          },
          py::arg("time"), py::arg("angle"), py::arg("rate"),
          "the latch let go at time, the lever at angle; Status.NON_FINITE_INPUT (not begun) on NaN/Inf")
      .def("update", &R::update, py::arg("time"), py::arg("door_reference"),
           "starts the return once due; Status.NON_FINITE_INPUT (nothing changes) on NaN/Inf")
      .def("reset", &R::reset)
      .def(
          "profile",
          [](const R& r, double time) {
            const detail::MinimumJerk<double> p = r.profile(time);
            return std::make_tuple(p.progress, p.rate, p.acceleration);
          },
          py::arg("time"), "(angle, rate, acceleration) of the lever reference")
      .def_property_readonly("begun", &R::begun)
      .def_property_readonly("returning", &R::returning)
      .def_property_readonly("held_angle", &R::held_angle)
      .def_property_readonly("parameters", &R::parameters);

  using P = DoorSequencerParameters<double>;
  py::class_<P>(m, "DoorSequencerParameters", "Trajectory and base-path parameters, phase timing [s].")
      .def(py::init<>())
      .def_readwrite("trajectory", &P::trajectory)
      .def_readwrite("base_path", &P::base_path)
      .def_readwrite("approach_duration", &P::approach_duration)
      .def_readwrite("grasp_duration", &P::grasp_duration)
      .def_readwrite("grasp_timeout", &P::grasp_timeout)
      .def_readwrite("grasp_attempts", &P::grasp_attempts, "closings of the gripper before a miss aborts")
      .def_readwrite("reobserve_duration", &P::reobserve_duration, "rest at the pre-grasp pose after a miss")
      .def_readwrite("release_timeout", &P::release_timeout)
      .def_readwrite("base_follow_fraction", &P::base_follow_fraction)
      .def_readwrite("lever_release", &P::lever_release, "LeverReleaseParameters (off by default)");

  using S = PyDoorSequencer;
  py::class_<S>(m, "DoorSequencer",
                "Phases A-E of the door task: each update(dt, ...) advances the clock, hands over phases on\n"
                "time or events, and refreshes the EE reference (pose, twist) and the base reference\n"
                "[x, y, theta] with its rate. Plan from the door as estimated.")
      .def(py::init<const Door<double>&, const P&>(), py::arg("planned_door"), py::arg("parameters") = P())
      .def("add_obstacle", &S::add_obstacle, py::arg("box"))
      .def("clear_obstacles", &S::clear_obstacles)
      .def(
          "plan",
          [](S& s, const Vec3& p, const Vec4& q, const Vec3& base, std::optional<Vec2> goal) {
            const Pose<double> ee = make_pose(p, q);
            return goal ? s.plan(ee, base, *goal) : s.plan(ee, base);
          },
          py::arg("ee_position"), py::arg("ee_orientation"), py::arg("base_pose"),
          py::arg("base_goal") = py::none(),
          "Plans from the EE pose and base pose [x, y, theta]; without base_goal the base stops where the "
          "EE\n"
          "keeps its present planar offset from the base at the grasp.")
      .def(
          "update",
          [](S& s, double dt, bool grasp_engaged, bool latch_released) {
            DoorEvents e;
            e.grasp_engaged = grasp_engaged;
            e.latch_released = latch_released;
            return s.update(e, dt);
          },
          py::arg("dt"), py::arg("grasp_engaged") = false, py::arg("latch_released") = false)
      .def("replan_swing", &S::replan_swing, py::arg("door"), py::arg("blend_duration"),
           "E only: the swing follows this door's arc from now on, blended in by minimum jerk over\n"
           "blend_duration [s]. PlanStatus: WRONG_PHASE outside E, BUSY while a re-plan blends in.")
      .def_property_readonly("replanning", &S::replanning, "a re-plan of the swing is blending in")
      .def_property_readonly("swing_door", &S::swing_door, py::return_value_policy::reference_internal,
                             "the door the swing is (or, blending, will be) planned about")
      .def_property_readonly("phase", &S::phase)
      .def_property_readonly("time", &S::time)
      .def_property_readonly("phase_time", &S::phase_time)
      .def_property_readonly("finished", &S::finished)
      .def_property_readonly("grasp_attempt", &S::grasp_attempt, "the grasp attempt under way (1, 2, ...)")
      .def_property_readonly("retrying", &S::retrying, "B is a re-approach after a missed grasp")
      .def_property_readonly(
          "reobserve_start", &S::reobserve_start,
          "start of the latest re-approach's rest at the pre-grasp pose (0 before any miss)")
      .def_property_readonly("ee_position", [](const S& s) -> Vec3 { return s.ee_pose().position; })
      .def_property_readonly("ee_orientation", [](const S& s) { return to_wxyz(s.ee_pose().orientation); })
      .def_property_readonly("ee_twist", [](const S& s) -> Vec6 { return s.ee_twist(); })
      .def_property_readonly("base_pose", [](const S& s) -> Vec3 { return s.base_pose(); })
      .def_property_readonly("base_rate", [](const S& s) -> Vec3 { return s.base_rate(); })
      .def_property_readonly("lever_reference", &S::lever_reference)
      .def_property_readonly("door_reference", &S::door_reference)
      .def_property_readonly("lever_settled", &S::lever_settled,
                             "the lever reference stands still for the rest of the task")
      .def_property_readonly("base_goal", [](const S& s) -> Vec2 { return s.base_goal(); })
      .def("nominal_duration", &S::nominal_duration, py::arg("phase"))
      .def_property_readonly("base_path", &S::base_path, py::return_value_policy::reference_internal)
      .def_property_readonly("trajectory", &S::trajectory, py::return_value_policy::reference_internal)
      .def_property_readonly("door", &S::door, py::return_value_policy::reference_internal)
      .def_property_readonly("parameters", &S::parameters);
}

}  // namespace

void bind_door(py::module_& m) {
  bind_door_model(m);
  bind_trajectory(m);
  bind_base_path(m);
  bind_sequencer(m);
}

}  // namespace vamm::python
