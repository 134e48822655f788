#pragma once
// The mobile base's reference x_b^d(t) of the door-opening task (phase A of Sec. 4.3: the base side-
// steps ground obstacles at constant yaw). The base footprint is a rectangle (half length, half width
// in the base frame); at the constant yaw of the plan its world bounding box has half extents
// e = (|c| a + |s| b, |s| a + |c| b), exact when the base is aligned with the world axes. Each
// obstacle is an axis-aligned box on the ground; it is inflated by e plus the clearance margin, and
// the planner takes the shortest path from start to goal on the visibility graph of the inflated
// boxes' corners. Outside an inflated box, the footprint's bounding box keeps at least the margin
// from the obstacle on one axis, hence in distance. The path is timed by one minimum-jerk segment per
// leg, stopping at each via point (zero velocity there, so the detour can turn without a velocity
// jump), each leg as short as the speed and acceleration bounds allow. Planning is bounded and
// heap-free (fixed capacity); sampling is noexcept.
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "vamm/detail/minimum_jerk.hpp"
#include "vamm/error.hpp"
#include "vamm/status.hpp"

namespace vamm {

template <typename S>
using Vector2 = Eigen::Matrix<S, 2, 1>;

// An axis-aligned box on the ground: centre (x, y) and half side lengths, in the world.
template <typename Scalar_>
struct GroundBox {
  Vector2<Scalar_> center = Vector2<Scalar_>::Zero();
  Vector2<Scalar_> half_extents = Vector2<Scalar_>::Constant(Scalar_(0.15));

  bool is_valid() const noexcept {
    return center.allFinite() && half_extents.allFinite() && (half_extents.array() > Scalar_(0)).all();
  }
};

enum class PlanStatus : std::uint8_t {
  Ok = 0,
  NonFiniteInput,
  InvalidConfiguration,
  InvalidObstacle,   // non-finite, or a half extent <= 0
  TooManyObstacles,  // beyond the planner's fixed capacity
  StartBlocked,      // the start lies within an inflated obstacle
  GoalBlocked,       // the goal lies within an inflated obstacle
  NoPath,            // the inflated obstacles separate start and goal
  WrongPhase,        // a re-plan asked for outside the phase it applies to
  Busy,              // a re-plan asked for while the previous one is still blending in
};

constexpr const char* to_string(PlanStatus status) noexcept {
  switch (status) {
    case PlanStatus::Ok:
      return "ok";
    case PlanStatus::NonFiniteInput:
      return "non-finite input";
    case PlanStatus::InvalidConfiguration:
      return "invalid configuration";
    case PlanStatus::InvalidObstacle:
      return "invalid obstacle";
    case PlanStatus::TooManyObstacles:
      return "too many obstacles";
    case PlanStatus::StartBlocked:
      return "start blocked";
    case PlanStatus::GoalBlocked:
      return "goal blocked";
    case PlanStatus::NoPath:
      return "no path";
    case PlanStatus::WrongPhase:
      return "wrong phase";
    case PlanStatus::Busy:
      return "busy";
  }
  return "unknown";
}

template <typename Scalar_>
struct BasePathParameters {
  using Scalar = Scalar_;
  // Half length (base x) and half width (base y) of the footprint: the chassis of the simulated base.
  Vector2<Scalar> footprint_half_extents = Vector2<Scalar>(Scalar(0.36), Scalar(0.30));
  Scalar clearance_margin = Scalar(0.10);  // kept between the footprint and every obstacle
  Scalar max_speed = Scalar(0.25);         // per leg, peak [m/s]
  Scalar max_acceleration = Scalar(0.25);  // per leg, peak [m/s^2]

  Validation validate() const noexcept {
    if (!footprint_half_extents.allFinite() || !(footprint_half_extents.array() >= Scalar(0)).all())
      return Validation::failure("footprint_half_extents", double(footprint_half_extents.minCoeff()),
                                 "must be finite and >= 0");
    if (!(clearance_margin >= Scalar(0)) || !std::isfinite(clearance_margin))
      return Validation::failure("clearance_margin", double(clearance_margin), "must be finite and >= 0");
    if (!detail::finite_positive(max_speed))
      return Validation::failure("max_speed", double(max_speed), "must be finite and > 0");
    if (!detail::finite_positive(max_acceleration))
      return Validation::failure("max_acceleration", double(max_acceleration), "must be finite and > 0");
    return Validation{};
  }
};

namespace detail {

// Euclidean distance from a point to a closed axis-aligned box (0 inside).
template <typename Scalar_>
Scalar_ distance_to_box(const Vector2<Scalar_>& point, const GroundBox<Scalar_>& box) noexcept {
  const Vector2<Scalar_> outside = ((point - box.center).cwiseAbs() - box.half_extents).cwiseMax(Scalar_(0));
  return outside.norm();
}

template <typename Scalar_>
Scalar_ distance_to_segment(const Vector2<Scalar_>& point, const Vector2<Scalar_>& a,
                            const Vector2<Scalar_>& b) noexcept {
  const Vector2<Scalar_> d = b - a;
  const Scalar_ length2 = d.squaredNorm();
  Scalar_ t = length2 > Scalar_(0) ? (point - a).dot(d) / length2 : Scalar_(0);
  t = t < Scalar_(0) ? Scalar_(0) : (t > Scalar_(1) ? Scalar_(1) : t);
  return (a + t * d - point).norm();
}

// The parameter interval [t_in, t_out] of the segment a + t (b - a), t in [0, 1], inside the box
// (slab method); empty when t_in > t_out.
template <typename Scalar_>
void segment_box_interval(const Vector2<Scalar_>& a, const Vector2<Scalar_>& b, const GroundBox<Scalar_>& box,
                          Scalar_& t_in, Scalar_& t_out) noexcept {
  t_in = Scalar_(0);
  t_out = Scalar_(1);
  const Vector2<Scalar_> d = b - a;
  for (int i = 0; i < 2; ++i) {
    const Scalar_ low = box.center(i) - box.half_extents(i) - a(i);
    const Scalar_ high = box.center(i) + box.half_extents(i) - a(i);
    if (d(i) == Scalar_(0)) {
      if (low > Scalar_(0) || high < Scalar_(0)) t_in = Scalar_(2);
      continue;
    }
    Scalar_ t1 = low / d(i);
    Scalar_ t2 = high / d(i);
    if (t1 > t2) {
      const Scalar_ swap = t1;
      t1 = t2;
      t2 = swap;
    }
    t_in = t1 > t_in ? t1 : t_in;
    t_out = t2 < t_out ? t2 : t_out;
  }
}

// Distance between a segment and a closed box: 0 if they meet; otherwise, both being convex polygons,
// it is attained at a vertex of one of them (an end point, or a corner of the box).
template <typename Scalar_>
Scalar_ segment_distance_to_box(const Vector2<Scalar_>& a, const Vector2<Scalar_>& b,
                                const GroundBox<Scalar_>& box) noexcept {
  Scalar_ t_in, t_out;
  segment_box_interval(a, b, box, t_in, t_out);
  if (t_in <= t_out) return Scalar_(0);
  Scalar_ best = distance_to_box(a, box);
  const Scalar_ at_b = distance_to_box(b, box);
  best = at_b < best ? at_b : best;
  for (int corner = 0; corner < 4; ++corner) {
    const Vector2<Scalar_> sign(corner & 1 ? Scalar_(1) : Scalar_(-1), corner & 2 ? Scalar_(1) : Scalar_(-1));
    const Scalar_ d = distance_to_segment<Scalar_>(box.center + sign.cwiseProduct(box.half_extents), a, b);
    best = d < best ? d : best;
  }
  return best;
}

}  // namespace detail

template <typename Scalar_, int MaxObstacles_ = 8>
class BasePath {
 public:
  using Scalar = Scalar_;
  using Vector2 = vamm::Vector2<Scalar>;
  using Box = GroundBox<Scalar>;
  using Parameters = BasePathParameters<Scalar>;
  static constexpr int kMaxObstacles = MaxObstacles_;
  static constexpr int kMaxWaypoints = 2 + 4 * MaxObstacles_;

  explicit BasePath(const Parameters& parameters = Parameters()) : parameters_(parameters) {
    validation_ = validate();
    require(validation_);
  }

  Validation validate() const noexcept { return parameters_.validate(); }
  bool valid() const noexcept { return validation_.valid(); }
  const Parameters& parameters() const noexcept { return parameters_; }
  // World half extents of the footprint's bounding box at the planned yaw.
  const Vector2& footprint_extent() const noexcept { return footprint_extent_; }
  Scalar yaw() const noexcept { return yaw_; }

  PlanStatus add_obstacle(const Box& box) noexcept {
    if (!box.is_valid()) return PlanStatus::InvalidObstacle;
    if (obstacle_count_ >= kMaxObstacles) return PlanStatus::TooManyObstacles;
    obstacles_[obstacle_count_++] = box;
    return PlanStatus::Ok;
  }
  void clear_obstacles() noexcept { obstacle_count_ = 0; }
  int obstacle_count() const noexcept { return obstacle_count_; }
  const Box& obstacle(int i) const noexcept { return obstacles_[i]; }

  // Plans start -> goal (world x, y) at the constant yaw around the present obstacles. On failure the
  // previous plan is kept (or none, waypoint_count() == 0).
  template <typename StartDerived, typename GoalDerived>
  PlanStatus plan(const Eigen::MatrixBase<StartDerived>& start, const Eigen::MatrixBase<GoalDerived>& goal,
                  Scalar yaw = Scalar(0)) noexcept {
    if (!valid()) return PlanStatus::InvalidConfiguration;
    if (!start.allFinite() || !goal.allFinite() || !std::isfinite(yaw)) return PlanStatus::NonFiniteInput;
    const Scalar c = std::abs(std::cos(yaw));
    const Scalar s = std::abs(std::sin(yaw));
    const Vector2& half = parameters_.footprint_half_extents;
    const Vector2 extent(c * half(0) + s * half(1), s * half(0) + c * half(1));
    const Vector2 previous_extent = footprint_extent_;
    footprint_extent_ = extent;
    const PlanStatus status = search(start, goal);
    if (status != PlanStatus::Ok) {
      footprint_extent_ = previous_extent;
      return status;
    }
    yaw_ = yaw;
    return PlanStatus::Ok;
  }

  bool planned() const noexcept { return waypoint_count_ > 0; }
  int waypoint_count() const noexcept { return waypoint_count_; }
  int segment_count() const noexcept { return waypoint_count_ > 0 ? waypoint_count_ - 1 : 0; }
  const Vector2& waypoint(int i) const noexcept { return waypoints_[i]; }
  Scalar segment_start_time(int i) const noexcept { return segment_start_[i]; }
  Scalar segment_duration(int i) const noexcept { return segment_duration_[i]; }
  Scalar duration() const noexcept { return duration_; }

  Scalar length() const noexcept {
    Scalar total = Scalar(0);
    for (int i = 0; i < segment_count(); ++i) total += (waypoints_[i + 1] - waypoints_[i]).norm();
    return total;
  }

  // The least distance between the footprint's bounding box, anywhere on the plan, and any obstacle:
  // the distance from the path to the obstacles grown by the footprint alone. +infinity without
  // obstacles; at least clearance_margin for every successful plan.
  Scalar minimum_clearance() const noexcept {
    Scalar best = std::numeric_limits<Scalar>::infinity();
    for (int i = 0; i < segment_count(); ++i) {
      for (int k = 0; k < obstacle_count_; ++k) {
        const Box grown = grow(obstacles_[k], footprint_extent_);
        const Scalar d = detail::segment_distance_to_box(waypoints_[i], waypoints_[i + 1], grown);
        best = d < best ? d : best;
      }
    }
    return best;
  }

  // x_b^d(t) and its rate: the start before t = 0, the goal after duration().
  Status sample(Scalar t, Vector2& p, Vector2& v) const noexcept {
    v.setZero();
    if (!planned()) return Status::InvalidConfiguration;
    if (!std::isfinite(t)) return Status::NonFiniteInput;
    int segment = 0;
    while (segment + 1 < segment_count() && t >= segment_start_[segment + 1]) ++segment;
    if (segment_count() == 0) {
      p = waypoints_[0];
      return Status::Ok;
    }
    const detail::MinimumJerk<Scalar> m =
        detail::minimum_jerk(t - segment_start_[segment], segment_duration_[segment]);
    const Vector2 leg = waypoints_[segment + 1] - waypoints_[segment];
    p = waypoints_[segment] + m.progress * leg;
    v = m.rate * leg;
    return Status::Ok;
  }

 private:
  struct Graph {
    Vector2 nodes[kMaxWaypoints];
    int count = 0;
  };

  template <typename StartDerived, typename GoalDerived>
  PlanStatus search(const Eigen::MatrixBase<StartDerived>& start,
                    const Eigen::MatrixBase<GoalDerived>& goal) noexcept {
    Graph graph;
    graph.nodes[0] = start;
    graph.nodes[1] = goal;
    if (blocked(graph.nodes[0])) return PlanStatus::StartBlocked;
    if (blocked(graph.nodes[1])) return PlanStatus::GoalBlocked;
    graph.count = 2;
    add_corner_nodes(graph);
    int previous[kMaxWaypoints];
    if (!shortest_path(graph, previous)) return PlanStatus::NoPath;
    store_path(graph, previous);
    time_path();
    return PlanStatus::Ok;
  }

  static Box grow(const Box& box, const Vector2& by) noexcept {
    Box grown = box;
    grown.half_extents += by;
    return grown;
  }

  Box inflated(const Box& box, Scalar extra) const noexcept {
    return grow(box, footprint_extent_ + Vector2::Constant(parameters_.clearance_margin + extra));
  }

  // Strictly inside an inflated box: on its boundary the clearance is exactly the margin, which is allowed.
  bool blocked(const Vector2& point) const noexcept {
    for (int k = 0; k < obstacle_count_; ++k) {
      const Box box = inflated(obstacles_[k], Scalar(0));
      if (((point - box.center).cwiseAbs() - box.half_extents).maxCoeff() < Scalar(0)) return true;
    }
    return false;
  }

  // A leg is free unless it runs through the open interior of an inflated box for a positive length.
  bool free_leg(const Vector2& a, const Vector2& b) const noexcept {
    const Scalar tolerance = Scalar(16) * std::numeric_limits<Scalar>::epsilon();
    for (int k = 0; k < obstacle_count_; ++k) {
      Scalar t_in, t_out;
      detail::segment_box_interval(a, b, inflated(obstacles_[k], Scalar(0)), t_in, t_out);
      if (t_out - t_in > tolerance) return false;
    }
    return true;
  }

  // Corner nodes sit a little outside their inflated box, so that legs along its sides or around its
  // corners are not taken for crossings by round-off.
  void add_corner_nodes(Graph& graph) const noexcept {
    for (int k = 0; k < obstacle_count_; ++k) {
      const Box box = inflated(obstacles_[k], kNodeOffset);
      for (int corner = 0; corner < 4; ++corner) {
        const Vector2 sign(corner & 1 ? Scalar(1) : Scalar(-1), corner & 2 ? Scalar(1) : Scalar(-1));
        const Vector2 node = box.center + sign.cwiseProduct(box.half_extents);
        if (!blocked(node)) graph.nodes[graph.count++] = node;
      }
    }
  }

  // Dijkstra from node 0 to node 1 over the visibility graph (dense, at most kMaxWaypoints nodes).
  bool shortest_path(const Graph& graph, int* previous) const noexcept {
    Scalar distance[kMaxWaypoints];
    bool done[kMaxWaypoints];
    for (int i = 0; i < graph.count; ++i) {
      distance[i] = std::numeric_limits<Scalar>::infinity();
      done[i] = false;
      previous[i] = -1;
    }
    distance[0] = Scalar(0);
    for (;;) {
      int current = -1;
      for (int i = 0; i < graph.count; ++i)
        if (!done[i] && distance[i] < std::numeric_limits<Scalar>::infinity() &&
            (current < 0 || distance[i] < distance[current]))
          current = i;
      if (current < 0) return false;
      if (current == 1) return true;
      done[current] = true;
      for (int next = 0; next < graph.count; ++next) {
        if (done[next] || !free_leg(graph.nodes[current], graph.nodes[next])) continue;
        const Scalar through = distance[current] + (graph.nodes[next] - graph.nodes[current]).norm();
        if (through < distance[next]) {
          distance[next] = through;
          previous[next] = current;
        }
      }
    }
  }

  void store_path(const Graph& graph, const int* previous) noexcept {
    int reversed[kMaxWaypoints];
    int count = 0;
    for (int node = 1; node >= 0; node = previous[node]) reversed[count++] = node;
    waypoint_count_ = 0;
    for (int i = count - 1; i >= 0; --i) {
      const Vector2& node = graph.nodes[reversed[i]];
      // A start already on the goal is a plan of one waypoint and no legs.
      if (waypoint_count_ > 0 && (node - waypoints_[waypoint_count_ - 1]).norm() <= Scalar(0)) continue;
      waypoints_[waypoint_count_++] = node;
    }
  }

  void time_path() noexcept {
    duration_ = Scalar(0);
    for (int i = 0; i < segment_count(); ++i) {
      segment_start_[i] = duration_;
      segment_duration_[i] = detail::minimum_jerk_duration(
          (waypoints_[i + 1] - waypoints_[i]).norm(), parameters_.max_speed, parameters_.max_acceleration);
      duration_ += segment_duration_[i];
    }
  }

  static constexpr Scalar kNodeOffset = Scalar(1e-4);

  Parameters parameters_;
  Validation validation_;
  Box obstacles_[kMaxObstacles];
  int obstacle_count_ = 0;
  Vector2 waypoints_[kMaxWaypoints];
  Scalar segment_start_[kMaxWaypoints] = {};
  Scalar segment_duration_[kMaxWaypoints] = {};
  int waypoint_count_ = 0;
  Scalar duration_ = Scalar(0);
  Vector2 footprint_extent_ = Vector2::Zero();
  Scalar yaw_ = Scalar(0);
};

template <int MaxObstacles_ = 8>
using BasePathd = BasePath<double, MaxObstacles_>;

}  // namespace vamm
