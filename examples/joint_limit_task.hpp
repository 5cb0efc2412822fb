#pragma once
// JointLimitAvoidance<ModelT>: a WBC task added from outside the library
// (wbc/task_context.hpp is the whole interface). One inequality row per
// joint on its acceleration: starting from (q, qd) with constant qdd, the
// joint stays inside its range over the look-ahead `horizon`,
//
//   q + qd h + qdd h^2 / 2 in [lo, hi]
//   <=>  2 (lo - q - qd h) / h^2 <= qdd <= 2 (hi - q - qd h) / h^2,
//
// with [lo, hi] the URDF limits shrunk by `margin` and optionally tightened
// per joint (range_lo / range_hi). It only reads q, v and the model, so it
// works in any stance; its priority and weight come from the WBC config
// (cfg.extra_tasks[i]), like the paper's tasks.
#include <algorithm>
#include <limits>

#include "quadctl/wbc/task_context.hpp"

template <class ModelT>
struct JointLimitAvoidance {
  static constexpr const char* kName = "joint-limit-avoidance";
  static constexpr int kRowsEq = 0;
  static constexpr int kRowsIn = ModelT::nj;
  using JointVector = typename ModelT::JointVector;

  double horizon = 0.05;  ///< s, look-ahead h (> 0)
  double margin = 0.02;   ///< rad kept clear of the URDF limits
  /// Optional tighter range per joint (rad); +-inf: the URDF limits only.
  JointVector range_lo = JointVector::Constant(-std::numeric_limits<double>::infinity());
  JointVector range_hi = JointVector::Constant(std::numeric_limits<double>::infinity());

  template <class Rows>
  void fill(const quadctl::wbc::TaskContext<ModelT>& c, Rows& t) const {
    constexpr int nj = ModelT::nj;
    t.resize(c.n, 0, nj);
    const double h = horizon > 0.0 ? horizon : 0.05;  // a bad setting falls back, never divides by zero
    const double k = 2.0 / (h * h);
    for (int i = 0; i < nj; ++i) {
      double lo = std::max(c.model.q_min[i] + margin, range_lo[i]);
      double hi = std::min(c.model.q_max[i] - margin, range_hi[i]);
      if (lo > hi) lo = hi = 0.5 * (lo + hi);  // an empty range: aim at its middle
      const double drift = c.q[7 + i] + c.v[6 + i] * h;
      t.C(i, 6 + i) = 1.0;  // z = [vdot; lambda]: joint i's acceleration is column 6 + i
      t.lower[i] = k * (lo - drift);
      t.upper[i] = k * (hi - drift);
    }
  }
};
