#pragma once
// Task: linear equality and/or inequality rows on the WBC variable (paper
// eq. 34),
//
//   equality      A z = b            (residual s_eq = A z - b is minimised)
//   inequality    lower <= C z <= upper   (violation s_in is minimised)
//
// z = [vdot; lambda_stance] (eq. 33, see contact_set.hpp). The paper writes
// inequalities one-sided (C z - d <= s_in); two-sided rows are the same
// thing with fewer rows (lower = -inf gives the paper's form, and at most
// one side of a row can be violated when lower <= upper, so one slack per
// row is equivalent to one per side, see hierarchy.hpp).
//
// A task also carries its place in the hierarchy: `priority` (0 highest,
// negative = disabled) and `weight`, the scale of its rows within its
// priority (NOTES: "task rows are scaled by their weight before stacking",
// so the cost is weight^2 |A z - b|^2).
//
// Storage is bounded (inline, no heap): at most EqMax equality and InMax
// inequality rows on at most NZ columns; sizes are set at run time.
#include <algorithm>
#include <cmath>
#include <limits>

#include "quadctl/math/bounded.hpp"

namespace quadctl::wbc {

inline constexpr double kInf = std::numeric_limits<double>::infinity();  ///< an open side of an inequality row

/// Rows A z = b and lower <= C z <= upper of one task on z = [vdot; lambda]
/// (eq. 34; file comment). Units of a row are its task's: accelerations
/// (m/s^2, rad/s^2), forces (N) or torques (N m).
template <int NZ, int EqMax, int InMax>
struct Task {
  static constexpr int kNZ = NZ;  ///< most columns (nv + 3 Legs)
  static constexpr int kEqMax = EqMax;  ///< most equality rows
  static constexpr int kInMax = InMax;  ///< most inequality rows

  const char* name = "";  ///< for reports and logs
  int priority = 0;     ///< 0 is the highest; < 0 disables the task
  double weight = 1.0;  ///< row scale within the priority (> 0, finite)

  BoundedMatrix<EqMax, NZ> A;  ///< equality rows (rowsEq() x cols())
  BoundedVector<EqMax> b;  ///< equality targets
  BoundedMatrix<InMax, NZ> C;  ///< inequality rows (rowsIn() x cols())
  ///@{
  BoundedVector<InMax> lower, upper;  ///< inequality bounds (-kInf / +kInf: open)
  ///@}

  Task() { resize(0, 0, 0); }  ///< No rows.

  /// n columns, meq equality rows, min inequality rows; everything zeroed,
  /// inequality rows inactive (lower = -inf, upper = +inf).
  void resize(int n, int meq, int min) {
    A.setZero(meq, n);
    b.setZero(meq);
    C.setZero(min, n);
    lower.setConstant(min, -kInf);
    upper.setConstant(min, kInf);
  }

  int cols() const { return static_cast<int>(A.cols()); }  ///< n, columns (= variables of z)
  int rowsEq() const { return static_cast<int>(b.size()); }  ///< equality rows in use
  int rowsIn() const { return static_cast<int>(lower.size()); }  ///< inequality rows in use
  // A non-finite weight (a bad live setting) turns the task off rather than
  // poisoning the stacked rows with NaN.
  /// Priority >= 0, a positive finite weight and at least one row.
  bool enabled() const {
    return priority >= 0 && weight > 0.0 && std::isfinite(weight) && (rowsEq() > 0 || rowsIn() > 0);
  }

  /// |A z - b|_2 (unweighted); 0 without equality rows.
  template <class Vec>
  double equalityResidual(const Vec& z) const {
    if (rowsEq() == 0) return 0.0;
    BoundedVector<EqMax> r;
    r.noalias() = A * z;  // column-major GEMV (vectorised), bounded temporary
    r -= b;
    return r.norm();
  }

  /// max_i max(lower_i - C_i z, C_i z - upper_i, 0) (unweighted).
  template <class Vec>
  double inequalityViolation(const Vec& z) const {
    if (rowsIn() == 0) return 0.0;
    BoundedVector<InMax> c;
    c.noalias() = C * z;
    double v = 0.0;
    for (int i = 0; i < rowsIn(); ++i) v = std::max(v, std::max(lower[i] - c[i], c[i] - upper[i]));
    return v;
  }

  /// |[A z - b; s_in]|_2 with s_in the per-row violation: the task's part of
  /// the objective of eq. 48 (unweighted).
  template <class Vec>
  double residual(const Vec& z) const {
    double s = 0.0;
    if (rowsEq() > 0) {
      BoundedVector<EqMax> r;
      r.noalias() = A * z;
      r -= b;
      s = r.squaredNorm();
    }
    if (rowsIn() > 0) {
      BoundedVector<InMax> c;
      c.noalias() = C * z;
      for (int i = 0; i < rowsIn(); ++i) {
        const double v = std::max(0.0, std::max(lower[i] - c[i], c[i] - upper[i]));
        s += v * v;
      }
    }
    return std::sqrt(s);
  }
};

}  // namespace quadctl::wbc
