#pragma once
// quadctl::qp::Result -- Solution (x and multipliers) and Info (status,
// residuals, counts) of a QP solve.
//
// Sign convention (Lagrangian L = 1/2 x'Hx + g'x + y'(Ax - b) + z'(Cx - .)):
//   stationarity      H x + g + A'y + C'z = 0
//   z_i > 0           upper bound u_i active  (C_i x = u_i), active[i] = +1
//   z_i < 0           lower bound l_i active  (C_i x = l_i), active[i] = -1
//   z_i = 0           row inactive,                          active[i] =  0
//   y                 free sign; 0 for an equality row dropped as linearly
//                     dependent (and consistent) on the others.
// For l_i == u_i the sign of z_i tells which side the solver kept.
#include <array>
#include <limits>

#include "quadctl/math/bounded.hpp"
#include "quadctl/qp/problem.hpp"
#include "quadctl/qp/status.hpp"

namespace quadctl::qp {

/// The answer of a solve (OSQP's "result"): primal and dual variables.
template <int NMax, int MEqMax, int MInMax>
struct Solution {
  BoundedVector<NMax> x;                 ///< primal solution (size n)
  BoundedVector<detail::cap(MEqMax)> y;  ///< equality multipliers (size meq)
  BoundedVector<detail::cap(MInMax)> z;  ///< inequality multipliers (size min; sign: see above)
  std::array<signed char, MInMax> active{};  ///< +1 upper, -1 lower, 0 inactive
  /// Unbounded only: unit direction d with H d = 0, g'd < 0, A d = 0 and
  /// every bounded row of C non-blocking (size n); empty otherwise.
  BoundedVector<NMax> ray;
};

/// How the solve went (OSQP's "info"): small, cheap to copy into diagnostics.
struct Info {
  Status status = Status::InvalidInput;  ///< outcome of the solve (status.hpp); InvalidInput until solved
  int num_active = 0;        ///< number of active inequality rows
  int iterations = 0;        ///< active-set changes (see Settings::max_iterations)
  bool warm_started = false; ///< true if the warm-start guess was used and succeeded
  /// max(|Ax - b|_inf, max_i max(l_i - C_i x, C_i x - u_i, 0)), absolute.
  double primal_residual = std::numeric_limits<double>::infinity();
  /// |H x + g + A'y + C'z|_inf with the ORIGINAL (unregularised) H.
  double dual_residual = std::numeric_limits<double>::infinity();
  /// 1/2 x'Hx + g'x with the original H (NaN for InvalidInput).
  double objective = std::numeric_limits<double>::quiet_NaN();
};

/// What Solver::solve fills: the Solution and the Info (r.x, r.status, ...;
/// r.solution() and r.info() for either part alone).
template <int NMax, int MEqMax, int MInMax>
struct Result : Solution<NMax, MEqMax, MInMax>, Info {
  using SolutionType = Solution<NMax, MEqMax, MInMax>;  ///< the primal / dual part
  SolutionType& solution() { return *this; }  ///< the Solution part
  const SolutionType& solution() const { return *this; }  ///< the Solution part
  Info& info() { return *this; }  ///< the Info part
  const Info& info() const { return *this; }  ///< the Info part
};

}  // namespace quadctl::qp
