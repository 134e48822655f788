#pragma once
// Task-priority redundancy resolution of Sec. 2.2 (eq. 2-6) with the adaptive damping of eq. 5 on every
// level, velocity limits and bounds enforced by scaling or by saturation in the null space
// (LimitHandling), and an N-level stack of which eq. 6 is the two-level case.
//
// Level k (k = 1 the highest priority) with Jacobian J_k and task velocity x'_k is resolved as
//   A_k = J_k N_{k-1},  mu_k = A_k^+ (x'_k - J_k v_{k-1}),  v_k = v_{k-1} + N_{k-1} mu_k,
//   N_k = N_{k-1} (I - A_k^+ A_k),  N_0 = I, v_0 = 0,
// where ^+ is the damped pseudo-inverse A^T (A A^T + lambda^2 I)^-1 of eq. 5. With two levels,
// J_1 = J (eq. 1) and J_2 = J_b (eq. 3), this is eq. 4a with mu from eq. 5; with lambda_1 = 0 the
// projector N_1 is exact, N_1 (J_b N_1)^+ = (J_b N_1)^+, and it reduces to eq. 6. The paper damps only
// the second level; damping the first level too (arm singularities, e.g. the elbow stretch of Table 1's
// scenario 2) makes N_1 = I - J^+ J a non-idempotent, symmetric contraction: the projected form N_{k-1}
// mu_k is then kept (eq. 4a) because the shortcut of eq. 6 no longer holds, and the secondary task may
// act, slightly, along the damped EE directions, which is the price of bounded joint speeds there.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "vamm/detail/dls.hpp"
#include "vamm/detail/finite.hpp"
#include "vamm/error.hpp"
#include "vamm/status.hpp"

namespace vamm {

// Parameters of the adaptive damping of eq. 5 on one priority level: lambda = 0 while the smallest
// singular value of that level's (projected) Jacobian is at or above `threshold`, rising smoothly to
// `max_damping` at a singularity (lambda^2 = (1 - (sigma/threshold)^2) max_damping^2). threshold = 0
// disables the damping (a singular level then reports Status::NumericalFailure).
template <typename Scalar_>
struct AdaptiveDamping {
  using Scalar = Scalar_;
  Scalar threshold = Scalar(0);
  Scalar max_damping = Scalar(0);

  // The field names are parameters so that an owner can report "ee_damping.threshold" and the like.
  Validation validate(const char* threshold_field = "threshold",
                      const char* max_damping_field = "max_damping") const noexcept {
    if (!(threshold >= Scalar(0)) || !std::isfinite(threshold))
      return Validation::failure(threshold_field, static_cast<double>(threshold), "must be finite and >= 0");
    if (!(max_damping >= Scalar(0)) || !std::isfinite(max_damping))
      return Validation::failure(max_damping_field, static_cast<double>(max_damping),
                                 "must be finite and >= 0");
    if (threshold > Scalar(0) && max_damping == Scalar(0))
      return Validation::failure(max_damping_field, 0.0, "must be > 0 when threshold > 0");
    // lambda^2 enters A A^T + lambda^2 I (eq. 5): its square must be representable.
    if (!std::isfinite(max_damping * max_damping))
      return Validation::failure(max_damping_field, static_cast<double>(max_damping),
                                 "is too large: its square overflows");
    return {};
  }
};

// What the resolution did on one level.
template <typename Scalar_>
struct LevelReport {
  // Lower bound of the smallest singular value of J_k N_{k-1}: within 1.7 % of it wherever it is below
  // 1.017 times the damping threshold (exact for two rows); above, only certified to exceed the threshold.
  Scalar_ sigma_min = Scalar_(0);
  Scalar_ damping = Scalar_(0);  // lambda applied (eq. 5); exactly 0 away from a singularity
  Scalar_ scale = Scalar_(1);    // factor applied to this level's contribution by the velocity limits
};

// An N-level priority stack over Inputs_ joint/wheel inputs (fixed or Eigen::Dynamic). clear(), then
// push() the levels from the highest priority down, then limit_velocity(); velocity() is the result.
// Each push is heap-free for fixed sizes (the level's row count comes from the Jacobian's type).
//
// The projector is kept factored: N_k = N_{k-1} (I - A_k^+ A_k) = N_{k-1} - P_k A_k with
// P_k = N_{k-1} A_k^+, so N_k = E - sum_j P_j A_j over the levels j not yet folded into the explicit
// matrix E (E = I until then). A level then costs products with its own rows (J_k P_j is n_k x n_j)
// instead of the three inputs x inputs products that an explicit N needs per level; N itself is formed
// only when null_projector() asks for it. Levels of more than kFactorRows rows are folded into E.
template <typename Scalar_, int Inputs_, int MaxLevels_ = 4>
class TaskStack {
 public:
  using Scalar = Scalar_;
  static constexpr int kInputs = Inputs_;
  static constexpr int kMaxLevels = MaxLevels_;
  using Velocity = Eigen::Matrix<Scalar, Inputs_, 1>;
  using Projector = Eigen::Matrix<Scalar, Inputs_, Inputs_>;

  explicit TaskStack(Eigen::Index inputs = Inputs_ == Eigen::Dynamic ? 0 : Inputs_)
      : velocity_(Velocity::Zero(inputs)),
        explicit_projector_(Projector::Identity(inputs, inputs)),
        null_projector_(Projector::Identity(inputs, inputs)),
        contributions_(Contributions::Zero(inputs, MaxLevels_)) {
    for (int k = 0; k < MaxLevels_; ++k) {
      factor_pinv_[k].setZero(inputs, kFactorRows);
      factor_task_[k].setZero(kFactorRows, inputs);
    }
  }

  Eigen::Index inputs() const noexcept { return velocity_.size(); }
  int levels() const noexcept { return levels_; }
  const Velocity& velocity() const noexcept { return velocity_; }
  // N_k after the last push: the projector into the null space of every level pushed so far. Formed
  // here from its factors on the first call after a push (so a const stack is not shared between
  // threads while it is formed).
  const Projector& null_projector() const noexcept {
    if (!projector_current_) {
      null_projector_ = explicit_projector_;
      for (int j = 0; j < factors_; ++j)
        null_projector_.noalias() -= factor_pinv_[j].lazyProduct(factor_task_[j]);
      projector_current_ = true;
    }
    return null_projector_;
  }
  const LevelReport<Scalar>& report(int level) const noexcept { return reports_[level]; }
  bool velocity_limited() const noexcept {
    for (int k = 0; k < levels_; ++k)
      if (reports_[k].scale < Scalar(1)) return true;
    return false;
  }

  void clear() noexcept {
    velocity_.setZero();
    if (!explicit_identity_) explicit_projector_.setIdentity();
    explicit_identity_ = true;
    factors_ = 0;
    projector_current_ = false;
    contributions_.setZero();
    levels_ = 0;
  }

  // Adds a level in the null space of all levels above. On a non-finite input or a failed
  // factorization the stack is left as it was and the error is returned.
  template <typename DerivedJ, typename DerivedX>
  Status push(const Eigen::MatrixBase<DerivedJ>& jacobian, const Eigen::MatrixBase<DerivedX>& task_velocity,
              const AdaptiveDamping<Scalar>& damping) noexcept {
    constexpr int kRows = DerivedJ::RowsAtCompileTime;
    constexpr int kMaxRows = DerivedJ::MaxRowsAtCompileTime;
    static_assert(DerivedJ::ColsAtCompileTime == Inputs_ || DerivedJ::ColsAtCompileTime == Eigen::Dynamic ||
                      Inputs_ == Eigen::Dynamic,
                  "the Jacobian must have one column per input");
    if (levels_ >= MaxLevels_) return Status::InvalidConfiguration;
    if (!detail::all_finite(jacobian) || !detail::all_finite(task_velocity)) return Status::NonFiniteInput;

    if constexpr (kRows != Eigen::Dynamic && kRows <= kFactorRows) {
      // A_k and P_k go straight into the next factor's storage, which counts only once the level
      // succeeds (the padding is zeroed then).
      auto projected = factor_task_[factors_].template topRows<kRows>();
      auto projected_pinv = factor_pinv_[factors_].template leftCols<kRows>();
      const Status status = resolve_level(jacobian, task_velocity, damping, projected, projected_pinv);
      if (!ok(status)) return status;
      factor_pinv_[factors_].template rightCols<kFactorRows - kRows>().setZero();
      factor_task_[factors_].template bottomRows<kFactorRows - kRows>().setZero();
      ++factors_;
    } else {
      // Larger levels are folded with every factor into E.
      LevelTask<kRows, kMaxRows> projected(jacobian.rows(), inputs());
      LevelInverse<kRows, kMaxRows> projected_pinv(inputs(), jacobian.rows());
      const Status status = resolve_level(jacobian, task_velocity, damping, projected, projected_pinv);
      if (!ok(status)) return status;
      for (int j = 0; j < factors_; ++j)
        explicit_projector_.noalias() -= factor_pinv_[j].lazyProduct(factor_task_[j]);
      factors_ = 0;
      explicit_projector_.noalias() -= projected_pinv.lazyProduct(projected);
      explicit_identity_ = false;
    }
    projector_current_ = false;
    ++levels_;
    return Status::Ok;
  }

  // Adds N_k v_0 as the lowest level: the gradient projection of a secondary objective (v_0, one entry
  // per input, e.g. a joint-space ascent direction), which moves only within the null space of every
  // level pushed so far (exactly while they are undamped). It has no task rows, so it leaves N_k as it
  // was; its report has sigma_min = 0 and damping = 0. On a non-finite input or result nothing changes.
  template <typename DerivedV>
  Status push_null_space(const Eigen::MatrixBase<DerivedV>& secondary_velocity) noexcept {
    if (levels_ >= MaxLevels_) return Status::InvalidConfiguration;
    if (!detail::all_finite(secondary_velocity)) return Status::NonFiniteInput;
    auto contribution = contributions_.col(levels_);
    project_columns(secondary_velocity, contribution);
    if (!detail::all_finite(contribution)) {
      contribution.setZero();
      return Status::NumericalFailure;
    }
    velocity_ += contribution;
    reports_[levels_] = LevelReport<Scalar>{Scalar(0), Scalar(0), Scalar(1)};
    ++levels_;
    return Status::Ok;
  }

  // Scales the levels' contributions so that |v_i| <= limits_i (+inf: unlimited), from the top: each
  // level keeps the largest scale in [0, 1] for which the sum of the levels above it and its own scaled
  // contribution stays within the limits. A lower level therefore yields first (it only gets the room
  // that the levels above leave), every task with a nonzero scale keeps its direction (lower levels act
  // in the null space of higher ones), and the scales are continuous functions of the contributions:
  // when the top level alone reaches a limit, the level below keeps whatever room remains instead of
  // dropping to zero, which would make the command jump by that level's whole contribution.
  // Returns true if it scaled.
  template <typename DerivedL>
  bool limit_velocity(const Eigen::MatrixBase<DerivedL>& limits) noexcept {
    return limit_velocity(-limits, limits);
  }

  // The same within lower_i <= v_i <= upper_i, bounds that need not be symmetric (a joint near its
  // position limit may move away from the stop faster than towards it). They must hold v = 0:
  // lower_i <= 0 <= upper_i, so that scaling every level to zero is always feasible.
  template <typename DerivedLo, typename DerivedUp>
  bool limit_velocity(const Eigen::MatrixBase<DerivedLo>& lower,
                      const Eigen::MatrixBase<DerivedUp>& upper) noexcept {
    if (within(velocity_, lower, upper)) return false;
    Velocity sum = Velocity::Zero(inputs());
    for (int k = 0; k < levels_; ++k) {
      const Scalar scale = largest_feasible_scale(sum, contributions_.col(k), lower, upper);
      reports_[k].scale = scale;
      sum += scale * contributions_.col(k);
    }
    // The clamp only removes the rounding of the scales at the limits that they reach.
    velocity_ = sum.cwiseMax(lower).cwiseMin(upper);
    return true;
  }

 private:
  using Contributions = Eigen::Matrix<Scalar, Inputs_, MaxLevels_>;
  // Levels of up to 6 rows (a full EE pose) are kept as factors, zero-padded to 6 rows: the padding
  // adds exact zeros, and fixed sizes keep the products unrolled.
  static constexpr int kFactorRows = 6;
  using FactorPinv = Eigen::Matrix<Scalar, Inputs_, kFactorRows>;
  using FactorTask = Eigen::Matrix<Scalar, kFactorRows, Inputs_>;
  // A level's A_k (rows x inputs) and its A_k^+ or P_k (inputs x rows), for levels not kept as factors.
  template <int Rows_, int MaxRows_>
  using LevelTask = detail::PlainMatrix<Scalar, Rows_, Inputs_, MaxRows_, Inputs_>;
  template <int Rows_, int MaxRows_>
  using LevelInverse = detail::PlainMatrix<Scalar, Inputs_, Rows_, Inputs_, MaxRows_>;

  // True while no level so far was damped: then N_k is an orthogonal projector (symmetric and
  // idempotent), because an undamped level's N_{k-1} - A_k^+ A_k removes the row space of A_k, which lies
  // in the range of N_{k-1}. After a damped level A_k^+ A_k is no projector, and neither is N_k.
  bool levels_undamped() const noexcept {
    for (int k = 0; k < levels_; ++k)
      if (reports_[k].damping != Scalar(0)) return false;
    return true;
  }

  // One level into A_k (projected) and P_k (projected_pinv), its contribution and its report; the
  // factors and E are left to push(). Nothing else changes on failure.
  template <typename DerivedJ, typename DerivedX, typename DerivedA, typename DerivedP>
  Status resolve_level(const Eigen::MatrixBase<DerivedJ>& jacobian,
                       const Eigen::MatrixBase<DerivedX>& task_velocity,
                       const AdaptiveDamping<Scalar>& damping, DerivedA& projected,
                       DerivedP& projected_pinv) noexcept {
    constexpr int kRows = DerivedJ::RowsAtCompileTime;
    constexpr int kMaxRows = DerivedJ::MaxRowsAtCompileTime;
    using Inverse = LevelInverse<kRows, kMaxRows>;
    using Residual = detail::PlainMatrix<Scalar, kRows, 1, kMaxRows, 1>;
    project_rows(jacobian, projected);  // A_k = J_k N_{k-1}
    detail::DampingOutcome<Scalar> outcome;
    if (levels_undamped()) {
      // N_{k-1} is an orthogonal projector (the identity, or every level above undamped), so
      // A_k^+ = A_k^T (A_k A_k^T + lambda^2 I)^-1 = N_{k-1} J_k^T (...)^-1 already lies in its range and
      // P_k = N_{k-1} A_k^+ = A_k^+: the product is skipped.
      if (!detail::damped_pseudo_inverse(projected, damping.threshold, damping.max_damping, projected_pinv,
                                         outcome))
        return Status::NumericalFailure;
    } else {
      Inverse pinv = Inverse::Zero(inputs(), jacobian.rows());
      if (!detail::damped_pseudo_inverse(projected, damping.threshold, damping.max_damping, pinv, outcome))
        return Status::NumericalFailure;
      project_columns(pinv, projected_pinv);  // P_k = N_{k-1} A_k^+
    }
    const Residual residual = task_velocity - jacobian.lazyProduct(velocity_);
    const Velocity contribution = projected_pinv.lazyProduct(residual);
    // Finite but huge inputs (|J| ~ 1e300) overflow the Gram matrix into Inf and then NaN: refuse them
    // before any state changes, so that no garbage command ever leaves the stack. One test covers the
    // factors as well: a non-finite A_k has a non-finite diagonal in A_k A_k^T, which no factorization
    // accepts, and a non-finite entry of P_k makes its row of P_k r non-finite (Inf times 0 is NaN).
    if (!detail::all_finite(contribution)) return Status::NumericalFailure;
    contributions_.col(levels_) = contribution;
    velocity_ += contribution;
    reports_[levels_] = LevelReport<Scalar>{outcome.sigma_min, outcome.damping, Scalar(1)};
    return Status::Ok;
  }

  // out = J N_{k-1} = J E - sum_j (J P_j) A_j.
  template <typename DerivedJ, typename DerivedOut>
  void project_rows(const Eigen::MatrixBase<DerivedJ>& jacobian, DerivedOut& out) const noexcept {
    using Coupling = detail::PlainMatrix<Scalar, DerivedJ::RowsAtCompileTime, kFactorRows,
                                         DerivedJ::MaxRowsAtCompileTime, kFactorRows>;
    if (explicit_identity_)
      out = jacobian;
    else
      out.noalias() = jacobian.lazyProduct(explicit_projector_);
    for (int j = 0; j < factors_; ++j) {
      const Coupling coupling = jacobian.lazyProduct(factor_pinv_[j]);
      out.noalias() -= coupling.lazyProduct(factor_task_[j]);
    }
  }

  // out = N_{k-1} M = E M - sum_j P_j (A_j M), for M with one row per input.
  template <typename DerivedM, typename DerivedOut>
  void project_columns(const DerivedM& m, DerivedOut& out) const noexcept {
    using Coupling = detail::PlainMatrix<Scalar, kFactorRows, DerivedM::ColsAtCompileTime, kFactorRows,
                                         DerivedM::MaxColsAtCompileTime>;
    if (explicit_identity_)
      out = m;
    else
      out.noalias() = explicit_projector_.lazyProduct(m);
    for (int j = 0; j < factors_; ++j) {
      const Coupling coupling = factor_task_[j].lazyProduct(m);
      out.noalias() -= factor_pinv_[j].lazyProduct(coupling);
    }
  }

  template <typename DerivedV, typename DerivedLo, typename DerivedUp>
  static bool within(const Eigen::MatrixBase<DerivedV>& v, const Eigen::MatrixBase<DerivedLo>& lower,
                     const Eigen::MatrixBase<DerivedUp>& upper) noexcept {
    return (v.array() >= lower.array()).all() && (v.array() <= upper.array()).all();
  }

  // Largest s in [0, 1] with lower <= base + s step <= upper, given base within them: each row bounds s
  // from above by the distance to the bound on the side step moves towards. A row at a bound with step
  // pointing back inside does not bound s (its room reaches the other bound).
  template <typename DerivedB, typename DerivedS, typename DerivedLo, typename DerivedUp>
  static Scalar largest_feasible_scale(const Eigen::MatrixBase<DerivedB>& base,
                                       const Eigen::MatrixBase<DerivedS>& step,
                                       const Eigen::MatrixBase<DerivedLo>& lower,
                                       const Eigen::MatrixBase<DerivedUp>& upper) noexcept {
    Scalar scale = Scalar(1);
    for (Eigen::Index i = 0; i < base.size(); ++i) {
      if (step(i) == Scalar(0)) continue;
      const Scalar room = (step(i) > Scalar(0) ? upper(i) : lower(i)) - base(i);
      scale = std::min(scale, room / step(i));  // keeps scale if room / step is NaN, as fmin does
    }
    return std::max(scale, Scalar(0));
  }

  Velocity velocity_;
  Projector explicit_projector_;      // E: the levels folded so far (identity while none is)
  mutable Projector null_projector_;  // E - sum_j P_j A_j, formed on demand
  mutable bool projector_current_ = false;
  bool explicit_identity_ = true;
  int factors_ = 0;
  FactorPinv factor_pinv_[MaxLevels_];  // P_j, zero columns beyond the level's rows
  FactorTask factor_task_[MaxLevels_];  // A_j, zero rows beyond the level's rows
  Contributions contributions_;
  LevelReport<Scalar> reports_[MaxLevels_] = {};
  int levels_ = 0;
};

// Default damping of the EE level (J of eq. 1, rows [v; w]). Away from arm singularities the Gen3 WMM's
// smallest singular value is 0.10-0.15; at the arm's elbow stretch only the base still moves the EE
// radially and it falls to about 0.27 r (r the wheel radius, in wheel rad/s units: 0.024 on a 0.076 m
// wheel), 0.033 at the wrist alignment. The threshold 0.01 stays below that, so the EE task is not damped
// while the base can still carry it (Table 1's scenario 2 keeps the EE within 0.7 mm only so); the price
// is a gain |v| / |x'_e| = 1 / sigma of up to 100 before damping acts, which the velocity limits then
// scale. A threshold equal to lambda_max bounds the gain by 1 / lambda_max everywhere (20 here: a task
// speed of 0.06 within the Gen3's 1.22 rad/s), but damps the stretch itself: scenario 2's EE error then
// grows to 28 mm. lambda_max = 0.05 bounds |v| by |x'_e| / (2 lambda) = 10 |x'_e| at a singularity.
template <typename Scalar_>
constexpr AdaptiveDamping<Scalar_> default_ee_damping() noexcept {
  return {Scalar_(0.01), Scalar_(0.05)};
}

// Default damping of the base level (J_b N, eq. 5). J_b = [G_b, 0] scales with the wheel radius (|row| =
// r/2 on a mecanum base, 0.02-0.04 for common wheels) and J_b N loses rank when the arm can no longer
// compensate the base motion (Table 1's scenario 2). In the Sec. 4.2 rerun without velocity limits,
// (0.01, 0.02) kept the EE within 0.02 mm and the joint speeds below 10 rad/s, where lambda_max = 0.01
// let them reach 260 rad/s: the velocity limits then do the rest.
template <typename Scalar_>
constexpr AdaptiveDamping<Scalar_> default_base_damping() noexcept {
  return {Scalar_(0.01), Scalar_(0.02)};
}

// How the resolution keeps v within its bounds when the unconstrained eq. 6 leaves them.
enum class LimitHandling : std::uint8_t {
  // Scale the levels' contributions, the lowest first (TaskStack::limit_velocity): every task keeps its
  // direction, and a level that cannot fit slows down.
  Scale,
  // Beyond the paper: saturation in the null space (after Flacco, De Luca and Khatib's SNS). The input
  // most over its bound is held at that bound, its column taken out of every level's Jacobian, and the
  // levels re-solved with the held velocity's effect subtracted from their task velocities, until v fits;
  // the other inputs then do the held one's share of each task. An input is held only while the levels
  // still solve and the EE level stays as undamped as it was without it (else the EE task would give
  // way); what still does not fit is scaled as by Scale. At most one re-solve per input. Holding an input
  // in every level gives, while the levels are undamped, the command of the per-level saturation of the
  // multi-task SNS (the level that takes the input past its bound holds it just above itself, and the
  // levels above keep their solution): both meet the levels above, the hold and the rest in that order,
  // least-norm in what is left.
  SaturateInNullSpace,
};

// A LimitHandling read from a configuration must be one of its values (a cast integer may be neither).
inline Validation validate_limit_handling(LimitHandling handling) noexcept {
  if (handling != LimitHandling::Scale && handling != LimitHandling::SaturateInNullSpace)
    return Validation::failure("limit_handling", static_cast<double>(handling),
                               "must be Scale or SaturateInNullSpace");
  return {};
}

// Configuration of the two-level resolution of eq. 6: EE task first, base task second.
template <typename Scalar_, int Inputs_>
struct PrioritizedResolutionConfig {
  using Scalar = Scalar_;
  AdaptiveDamping<Scalar> ee_damping = default_ee_damping<Scalar>();
  AdaptiveDamping<Scalar> base_damping = default_base_damping<Scalar>();
  // |v_i| limit of every input (wheel rad/s, then arm joint rad/s); +inf means unlimited.
  Eigen::Matrix<Scalar, Inputs_, 1> velocity_limits;
  LimitHandling limit_handling = LimitHandling::Scale;

  explicit PrioritizedResolutionConfig(Eigen::Index inputs = Inputs_ == Eigen::Dynamic ? 0 : Inputs_)
      : velocity_limits(
            Eigen::Matrix<Scalar, Inputs_, 1>::Constant(inputs, std::numeric_limits<Scalar>::infinity())) {}

  Validation validate() const noexcept {
    const Validation ee = ee_damping.validate("ee_damping.threshold", "ee_damping.max_damping");
    if (!ee) return ee;
    const Validation base = base_damping.validate("base_damping.threshold", "base_damping.max_damping");
    if (!base) return base;
    for (Eigen::Index i = 0; i < velocity_limits.size(); ++i)
      if (!(velocity_limits(i) > Scalar(0)))
        return Validation::failure("velocity_limits", static_cast<double>(velocity_limits(i)), "must be > 0");
    return validate_limit_handling(limit_handling);
  }
};

// The result of one two-level resolution.
template <typename Scalar_, int Inputs_>
struct PrioritizedResult {
  Eigen::Matrix<Scalar_, Inputs_, 1> velocity;  // v = [v_b; v_m] (wheel speeds, then arm joint speeds)
  LevelReport<Scalar_> ee;
  LevelReport<Scalar_> base;
  LevelReport<Scalar_> secondary;  // the null-space level, when solve() is given one (else default)
  bool velocity_limited = false;   // true if the bounds changed the command (scaled or held inputs)
  int held_inputs = 0;             // inputs held at a bound by LimitHandling::SaturateInNullSpace
};

// Eq. 6 with adaptive damping on both levels and velocity limits. The task dimensions (n_1 = 6 for the
// full EE pose, n_2 = 2 for base x, y or 3 with theta) come from the Jacobians passed to solve().
template <typename Scalar_, int Inputs_>
class PrioritizedResolution {
 public:
  using Scalar = Scalar_;
  using Config = PrioritizedResolutionConfig<Scalar, Inputs_>;
  using Result = PrioritizedResult<Scalar, Inputs_>;
  using Velocity = Eigen::Matrix<Scalar, Inputs_, 1>;

  explicit PrioritizedResolution(const Config& config)
      : config_(config),
        validation_(config.validate()),
        stack_(config.velocity_limits.size()),
        lower_(-config.velocity_limits),
        upper_(config.velocity_limits),
        held_velocity_(Velocity::Zero(config.velocity_limits.size())),
        free_inputs_(Velocity::Ones(config.velocity_limits.size())) {
    result_.velocity.setZero(config.velocity_limits.size());
    require(validation_);
  }

  Validation validate() const noexcept { return validation_; }
  const Config& config() const noexcept { return config_; }
  const Result& result() const noexcept { return result_; }
  const TaskStack<Scalar, Inputs_, 3>& stack() const noexcept { return stack_; }
  const Velocity& lower_bounds() const noexcept { return lower_; }
  const Velocity& upper_bounds() const noexcept { return upper_; }

  // Bounds lower_i <= v_i <= upper_i for the solves that follow, within the configured limits (each is
  // intersected with [-limit_i, limit_i]), e.g. from the joints' distance to their position limits
  // (joint_limits.hpp). They must hold v = 0: lower_i <= 0 <= upper_i (+-inf allowed). On a NaN or a
  // bound that excludes 0, the bounds stay as they were and NonFiniteInput or InvalidConfiguration is
  // returned.
  template <typename DerivedLo, typename DerivedUp>
  Status set_velocity_bounds(const Eigen::MatrixBase<DerivedLo>& lower,
                             const Eigen::MatrixBase<DerivedUp>& upper) noexcept {
    if (lower.size() != lower_.size() || upper.size() != upper_.size()) return Status::InvalidConfiguration;
    if (lower.hasNaN() || upper.hasNaN()) return Status::NonFiniteInput;
    if ((lower.array() > Scalar(0)).any() || (upper.array() < Scalar(0)).any())
      return Status::InvalidConfiguration;
    lower_ = lower.cwiseMax(-config_.velocity_limits);
    upper_ = upper.cwiseMin(config_.velocity_limits);
    return Status::Ok;
  }

  // v = J^+ x'_e + N (J_b N)^+ (x'_b - J_b J^+ x'_e), then limited. J: n_1 x inputs (eq. 1),
  // base_jacobian: n_2 x inputs (eq. 3). Any error leaves v = 0.
  template <typename DerivedJ, typename DerivedJb, typename DerivedXe, typename DerivedXb>
  Status solve(const Eigen::MatrixBase<DerivedJ>& jacobian, const Eigen::MatrixBase<DerivedJb>& base_jacobian,
               const Eigen::MatrixBase<DerivedXe>& ee_velocity,
               const Eigen::MatrixBase<DerivedXb>& base_velocity) noexcept {
    return solve_levels(jacobian, base_jacobian, ee_velocity, base_velocity,
                        static_cast<const Velocity*>(nullptr));
  }

  // Beyond eq. 6, a third level: v + N_2 v_0, the secondary velocity v_0 (one entry per input) projected
  // into the null space of both tasks (TaskStack::push_null_space); it yields first to the limits.
  template <typename DerivedJ, typename DerivedJb, typename DerivedXe, typename DerivedXb, typename DerivedV>
  Status solve(const Eigen::MatrixBase<DerivedJ>& jacobian, const Eigen::MatrixBase<DerivedJb>& base_jacobian,
               const Eigen::MatrixBase<DerivedXe>& ee_velocity,
               const Eigen::MatrixBase<DerivedXb>& base_velocity,
               const Eigen::MatrixBase<DerivedV>& secondary_velocity) noexcept {
    return solve_levels(jacobian, base_jacobian, ee_velocity, base_velocity, &secondary_velocity);
  }

 private:
  template <typename DerivedJ, typename DerivedJb, typename DerivedXe, typename DerivedXb,
            typename Secondary>
  Status solve_levels(const Eigen::MatrixBase<DerivedJ>& jacobian,
                      const Eigen::MatrixBase<DerivedJb>& base_jacobian,
                      const Eigen::MatrixBase<DerivedXe>& ee_velocity,
                      const Eigen::MatrixBase<DerivedXb>& base_velocity,
                      const Secondary* secondary) noexcept {
    result_.velocity.setZero();
    if (!validation_) return Status::InvalidConfiguration;
    // All inputs first, so that a NaN is reported as such even when the EE level would fail anyway.
    if (!detail::all_finite(jacobian) || !detail::all_finite(base_jacobian) ||
        !detail::all_finite(ee_velocity) || !detail::all_finite(base_velocity) ||
        (secondary && !detail::all_finite(*secondary)))
      return Status::NonFiniteInput;
    held_velocity_.setZero();
    free_inputs_.setOnes();
    Status status = push_levels(jacobian, base_jacobian, ee_velocity, base_velocity, secondary, false);
    if (!ok(status)) return status;
    int held = 0;
    if (config_.limit_handling == LimitHandling::SaturateInNullSpace)
      held = saturate_in_null_space(jacobian, base_jacobian, ee_velocity, base_velocity, secondary);
    const bool scaled = stack_.limit_velocity(lower_ - held_velocity_, upper_ - held_velocity_);
    result_.velocity = held_velocity_ + stack_.velocity();
    result_.velocity_limited = scaled || held > 0;
    result_.held_inputs = held;
    result_.ee = stack_.report(0);
    result_.base = stack_.report(1);
    result_.secondary = secondary ? stack_.report(2) : LevelReport<Scalar>{};
    return Status::Ok;
  }

  // The levels into a cleared stack. With inputs held, for the others only: the held inputs' Jacobian
  // columns masked, their velocities' effect J v_held taken off each task velocity and v_0 masked too.
  // With none held, the inputs go in unchanged.
  template <typename DerivedJ, typename DerivedJb, typename DerivedXe, typename DerivedXb,
            typename Secondary>
  Status push_levels(const Eigen::MatrixBase<DerivedJ>& jacobian,
                     const Eigen::MatrixBase<DerivedJb>& base_jacobian,
                     const Eigen::MatrixBase<DerivedXe>& ee_velocity,
                     const Eigen::MatrixBase<DerivedXb>& base_velocity, const Secondary* secondary,
                     bool any_held) noexcept {
    stack_.clear();
    Status status = Status::Ok;
    if (!any_held) {
      status = stack_.push(jacobian, ee_velocity, config_.ee_damping);
      if (ok(status)) status = stack_.push(base_jacobian, base_velocity, config_.base_damping);
      if (ok(status) && secondary) status = stack_.push_null_space(*secondary);
      return status;
    }
    // Plain copies: fixed sizes keep them on the stack.
    const typename DerivedJ::PlainObject ee_jacobian = jacobian * free_inputs_.asDiagonal();
    const typename DerivedXe::PlainObject ee_task = ee_velocity - jacobian * held_velocity_;
    const typename DerivedJb::PlainObject free_base_jacobian = base_jacobian * free_inputs_.asDiagonal();
    const typename DerivedXb::PlainObject base_task = base_velocity - base_jacobian * held_velocity_;
    status = stack_.push(ee_jacobian, ee_task, config_.ee_damping);
    if (ok(status)) status = stack_.push(free_base_jacobian, base_task, config_.base_damping);
    if (ok(status) && secondary) status = stack_.push_null_space(secondary->cwiseProduct(free_inputs_));
    return status;
  }

  // LimitHandling::SaturateInNullSpace on a stack solved with no input held: holds inputs at their bounds
  // one at a time, the most critical first, and re-solves, until v fits or the next hold would fail a
  // level or damp the EE level more than the unheld solve did. Leaves the stack solved for the inputs
  // held (held_velocity_, free_inputs_) and returns their count. The held velocities are at their
  // bounds, so the scaling that follows only ever scales the rest.
  template <typename DerivedJ, typename DerivedJb, typename DerivedXe, typename DerivedXb,
            typename Secondary>
  int saturate_in_null_space(const Eigen::MatrixBase<DerivedJ>& jacobian,
                             const Eigen::MatrixBase<DerivedJb>& base_jacobian,
                             const Eigen::MatrixBase<DerivedXe>& ee_velocity,
                             const Eigen::MatrixBase<DerivedXb>& base_velocity,
                             const Secondary* secondary) noexcept {
    const Scalar unheld_ee_damping = stack_.report(0).damping;
    int held = 0;
    while (held < held_velocity_.size()) {
      const Velocity velocity = held_velocity_ + stack_.velocity();
      const Eigen::Index input = most_critical_input(velocity);
      if (input < 0) break;  // v fits
      held_velocity_(input) = std::clamp(velocity(input), lower_(input), upper_(input));
      free_inputs_(input) = Scalar(0);
      const Status status = push_levels(jacobian, base_jacobian, ee_velocity, base_velocity, secondary, true);
      if (!ok(status) || stack_.report(0).damping > unheld_ee_damping) {
        // Holding this input would cost the EE task: undo it and leave the rest to the scaling.
        held_velocity_(input) = Scalar(0);
        free_inputs_(input) = Scalar(1);
        // This set of holds solved before.
        push_levels(jacobian, base_jacobian, ee_velocity, base_velocity, secondary, held > 0);
        break;
      }
      ++held;
    }
    return held;
  }

  // The free input whose velocity is furthest beyond its bound relative to it (v_i / bound_i, infinite
  // for a bound of 0), or -1 if every free input is within its bounds.
  Eigen::Index most_critical_input(const Velocity& velocity) const noexcept {
    constexpr Scalar kInfinity = std::numeric_limits<Scalar>::infinity();
    Eigen::Index critical = -1;
    Scalar worst = Scalar(0);
    for (Eigen::Index i = 0; i < velocity.size(); ++i) {
      if (free_inputs_(i) == Scalar(0)) continue;
      Scalar ratio = Scalar(0);
      if (velocity(i) > upper_(i))
        ratio = upper_(i) > Scalar(0) ? velocity(i) / upper_(i) : kInfinity;
      else if (velocity(i) < lower_(i))
        ratio = lower_(i) < Scalar(0) ? velocity(i) / lower_(i) : kInfinity;
      if (ratio > worst) {
        worst = ratio;
        critical = i;
      }
    }
    return critical;
  }

  Config config_;
  Validation validation_;
  TaskStack<Scalar, Inputs_, 3> stack_;
  Velocity lower_, upper_;  // the bounds in force: -limits and limits unless set_velocity_bounds()
  Velocity held_velocity_;  // v_i of the inputs held at a bound, 0 elsewhere
  Velocity free_inputs_;    // 1 for an input the levels resolve, 0 for one held
  Result result_;
};

}  // namespace vamm
