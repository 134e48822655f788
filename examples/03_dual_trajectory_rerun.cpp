// Sec. 4.2 rerun: dual-trajectory tracking of the EE and the mobile base by eq. 6, scenario 1
// (R_e = R_b = 0.05 m, both feasible) and scenario 2 (R_e = R_b = 0.1 m, the base yields), printed
// as Table 1 with the peak joint and wheel speeds. Exits non-zero if a scenario misses its target.
#include <cstdio>

#include "dual_trajectory_rerun.hpp"

namespace {

void print_row(const char* name, const dual_trajectory::Metrics& m) {
  std::printf("%-11s %8.4f %8.4f   %8.4f %8.4f   %8.3f %8.3f   %8.3f %8.3f\n", name, 1e3 * m.ee_x.max,
              1e3 * m.ee_x.rms, 1e3 * m.ee_y.max, 1e3 * m.ee_y.rms, 1e3 * m.base_x.max, 1e3 * m.base_x.rms,
              1e3 * m.base_y.max, 1e3 * m.base_y.rms);
}

void print_speeds(const char* name, const dual_trajectory::Metrics& m,
                  const Eigen::Matrix<double, 7, 1>& limits) {
  std::printf("%s peak joint speed (rad/s):", name);
  for (int i = 0; i < 7; ++i) std::printf(" %.3f", m.peak_joint_speed(i));
  std::printf("  (limits 1.3963 x4, 1.2218 x3; largest fraction %.2f)\n",
              m.peak_joint_speed.cwiseQuotient(limits).maxCoeff());
  std::printf(
      "%s peak wheel speed (rad/s): %.2f; peak lambda EE %.4f, base %.4f; limited in %d of %d cycles\n", name,
      m.peak_wheel_speed.maxCoeff(), m.peak_ee_damping, m.peak_base_damping, m.limited_cycles, m.cycles);
}

}  // namespace

int main() {
  const dual_trajectory::Metrics first = dual_trajectory::run({0.05, 0.05});
  const dual_trajectory::Metrics second = dual_trajectory::run({0.10, 0.10});
  if (!vamm::ok(first.status) || !vamm::ok(second.status)) {
    std::printf("controller failed: %s / %s\n", vamm::to_string(first.status),
                vamm::to_string(second.status));
    return 1;
  }
  const Eigen::Matrix<double, 7, 1> limits = dual_trajectory::paper_model().arm().velocity_limits();

  std::printf("Table 1 rerun (kinematic, 1 kHz, 40 s), errors in 1e-3 m:\n");
  std::printf("%-11s %17s   %17s   %17s   %17s\n", "", "x_e(x) max  rms", "x_e(y) max  rms",
              "x_b(x) max  rms", "x_b(y) max  rms");
  print_row("scenario 1", first);
  print_row("scenario 2", second);
  std::printf("%-11s %8.3f %8.4f   %8.3f %8.3f   %8.3f %8.3f   %8.3f %8.3f\n", "paper 1", 0.283, 0.0828,
              0.416, 0.176, 0.624, 0.323, 0.643, 0.305);
  std::printf("%-11s %8.3f %8.4f   %8.3f %8.3f   %8.2f %8.2f   %8.2f %8.2f\n", "paper 2", 0.676, 0.0891,
              0.464, 0.177, 83.17, 39.43, 14.66, 5.65);
  print_speeds("scenario 1", first, limits);
  print_speeds("scenario 2", second, limits);

  const bool first_ok = first.ee_x.max < 0.283e-3 && first.ee_y.max < 0.416e-3 &&
                        first.base_x.max < 0.624e-3 && first.base_y.max < 0.643e-3;
  const bool second_ok = std::max(second.ee_x.max, second.ee_y.max) < 0.7e-3 &&
                         std::max(second.base_x.max, second.base_y.max) > 0.01 &&
                         (second.peak_joint_speed.array() <= limits.array() * (1 + 1e-9)).all();
  std::printf("scenario 1 %s, scenario 2 %s\n", first_ok ? "meets Table 1" : "MISSES Table 1",
              second_ok ? "keeps the EE within 0.7 mm while the base yields" : "MISSES its target");
  return first_ok && second_ok ? 0 : 1;
}
