#pragma once
// quadctl::qp::Problem -- dense convex QP with bounded (heap-free) storage:
//
//   minimise   1/2 x'Hx + g'x
//   subject to A x  = b            (meq rows)
//              l <= C x <= u       (min rows; l_i = -inf / u_i = +inf for
//                                   one-sided rows, l_i == u_i allowed)
//
// n <= NMax, meq <= MEqMax, min <= MInMax are chosen at run time. Only the
// used top-left parts exist (Eigen run-time size with inline storage), so
// unused rows cost nothing. H must be symmetric positive semidefinite; only
// its lower triangle is factorised (symmetry is checked).
#include <limits>

#include "quadctl/math/bounded.hpp"

namespace quadctl::qp {

namespace detail {
/// Storage capacity for a row bound. Eigen rejects bounded matrices with at
/// most 0 rows (size bug) or at most 1 row (must then be RowMajor), so
/// MEqMax / MInMax of 0 or 1 store capacity 2. The run-time sizes are still
/// limited to the template bounds (checked by Solver::solve).
constexpr int cap(int m) { return m > 2 ? m : 2; }
}  // namespace detail

/// A dense convex QP (file comment) with run-time sizes n <= NMax, meq <= MEqMax,
/// min <= MInMax and inline storage (no heap).
template <int NMax, int MEqMax, int MInMax>
struct Problem {
  static_assert(NMax >= 1 && MEqMax >= 0 && MInMax >= 0, "invalid QP bounds");
  static constexpr int kNMax = NMax;  ///< most variables
  static constexpr int kMEqMax = MEqMax;  ///< most equality rows
  static constexpr int kMInMax = MInMax;  ///< most inequality rows

  BoundedMatrix<NMax, NMax> H;  ///< n x n Hessian, symmetric positive semidefinite
  BoundedVector<NMax> g;  ///< n, linear cost
  BoundedMatrix<detail::cap(MEqMax), NMax> A;  ///< meq x n equality matrix (A x = b); capacity = MEqMax for MEqMax >= 2
  BoundedVector<detail::cap(MEqMax)> b;  ///< meq, equality right-hand side
  BoundedMatrix<detail::cap(MInMax), NMax> C;  ///< min x n inequality matrix (l <= C x <= u); capacity = MInMax for MInMax >= 2
  ///@{
  BoundedVector<detail::cap(MInMax)> l, u;  ///< min, lower and upper bounds (-inf / +inf: that side is open)
  ///@}

  Problem() { resize(0, 0, 0); }  ///< Empty (n = meq = min = 0).
  Problem(int n, int meq, int min) { resize(n, meq, min); }  ///< Sized and zeroed as by resize().

  /// Sets the sizes and zeroes everything; l = -inf, u = +inf (rows inactive).
  /// Sizes must be within the template bounds (Eigen asserts otherwise).
  void resize(int n, int meq, int min) {
    const double inf = std::numeric_limits<double>::infinity();
    H.setZero(n, n);
    g.setZero(n);
    A.setZero(meq, n);
    b.setZero(meq);
    C.setZero(min, n);
    l.setConstant(min, -inf);
    u.setConstant(min, inf);
  }

  int n() const { return static_cast<int>(g.size()); }  ///< number of variables
  int meq() const { return static_cast<int>(b.size()); }  ///< number of equality rows
  int min() const { return static_cast<int>(l.size()); }  ///< number of inequality rows
};

}  // namespace quadctl::qp
