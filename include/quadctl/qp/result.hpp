#pragma once
// quadctl::qp::Result -- solution and multipliers of a QP solve.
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

template <int NMax, int MEqMax, int MInMax>
struct Result {
  BoundedVector<NMax> x;
  BoundedVector<detail::cap(MEqMax)> y;  ///< equality multipliers (size meq)
  BoundedVector<detail::cap(MInMax)> z;  ///< inequality multipliers (size min; sign: see above)
  std::array<signed char, MInMax> active{};  ///< +1 upper, -1 lower, 0 inactive
  int num_active = 0;        ///< number of active inequality rows
  int iterations = 0;        ///< active-set changes (see Settings::max_iterations)
  Status status = Status::InvalidInput;
  bool warm_started = false; ///< true if the warm-start guess was used and succeeded
  /// max(|Ax - b|_inf, max_i max(l_i - C_i x, C_i x - u_i, 0)), absolute.
  double primal_residual = std::numeric_limits<double>::infinity();
  /// |H x + g + A'y + C'z|_inf with the ORIGINAL (unregularised) H.
  double dual_residual = std::numeric_limits<double>::infinity();
  /// 1/2 x'Hx + g'x with the original H (NaN for InvalidInput).
  double objective = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace quadctl::qp
