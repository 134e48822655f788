// The door-opening plan of Sec. 4.3 for the three obstacle scenarios (Fig. 15: a 0.3 m box shifted by
// 0.4 m in +y from one scenario to the next): the base path around the box, the phases A-E with their
// durations, the base travel and the plan's least clearance. The sequencer is then run against an
// ideal robot (references tracked exactly, grasp engaged within 1 cm, latch released past 35 deg).
// Exits non-zero unless every scenario plans, keeps its margin and reaches the end of phase E.
#include <cmath>
#include <cstdio>

#include "vamm/door_sequencer.hpp"

namespace {

constexpr double kPi = 3.141592653589793;

bool run_scenario(int scenario) {
  const vamm::Door<double> door;
  vamm::DoorSequencer<double, 4> sequencer{door};
  vamm::GroundBox<double> box;
  box.center = Eigen::Vector2d(0.7, -0.35 + 0.4 * scenario);
  box.half_extents = Eigen::Vector2d(0.15, 0.15);
  sequencer.add_obstacle(box);
  // The Gen3 tool at q0 on the simulated base: arm base 0.20 m ahead of the base centre, 0.30 m up.
  const vamm::Pose<double> ee{Eigen::Vector3d(0.738, -0.025, 1.195),
                              vamm::from_euler_xyz(-kPi / 2, kPi / 2, -kPi / 2)};
  const vamm::PlanStatus planned = sequencer.plan(ee, Eigen::Vector3d::Zero());
  std::printf("scenario %d: box at (%.2f, %.2f), plan %s\n", scenario + 1, box.center.x(), box.center.y(),
              vamm::to_string(planned));
  if (planned != vamm::PlanStatus::Ok) return false;
  const auto& path = sequencer.base_path();
  std::printf("  base path:");
  for (int i = 0; i < path.waypoint_count(); ++i)
    std::printf(" (%.3f, %.3f)", path.waypoint(i).x(), path.waypoint(i).y());
  std::printf("\n  length %.3f m in %.2f s, least clearance %.3f m (margin %.3f m)\n", path.length(),
              path.duration(), path.minimum_clearance(), path.parameters().clearance_margin);
  for (const vamm::DoorPhase phase : {vamm::DoorPhase::Avoid, vamm::DoorPhase::Approach,
                                      vamm::DoorPhase::Grasp, vamm::DoorPhase::Press, vamm::DoorPhase::Push})
    std::printf("  %c %-8s nominal %5.2f s\n", vamm::phase_letter(phase), vamm::to_string(phase),
                sequencer.nominal_duration(phase));

  double min_y = 0.0, max_y = 0.0, max_x = 0.0;
  while (!sequencer.finished() && sequencer.time() < 120.0) {
    vamm::DoorEvents events;
    events.grasp_engaged = (sequencer.ee_pose().position - door.grasp_position(0.0, 0.0)).norm() < 0.01;
    events.latch_released = door.lever_past_release(sequencer.lever_reference());
    if (sequencer.update(events, 1e-3) != vamm::Status::Ok) return false;
    max_x = std::fmax(max_x, sequencer.base_pose().x());
    min_y = std::fmin(min_y, sequencer.base_pose().y());
    max_y = std::fmax(max_y, sequencer.base_pose().y());
  }
  std::printf("  run: %s after %.2f s, base travel %.3f m in x, %.3f m in y, door at %.1f deg\n",
              vamm::to_string(sequencer.phase()), sequencer.time(), max_x, max_y - min_y,
              sequencer.door_reference() * 180.0 / kPi);
  return sequencer.phase() == vamm::DoorPhase::Done &&
         path.minimum_clearance() >= path.parameters().clearance_margin - 1e-9;
}

}  // namespace

int main() {
  bool ok = true;
  for (int scenario = 0; scenario < 3; ++scenario) ok = run_scenario(scenario) && ok;
  std::printf(ok ? "all scenarios planned and completed\n" : "FAILED\n");
  return ok ? 0 : 1;
}
