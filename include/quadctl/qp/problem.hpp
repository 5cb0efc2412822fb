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

template <int NMax, int MEqMax, int MInMax>
struct Problem {
  static_assert(NMax >= 1 && MEqMax >= 0 && MInMax >= 0, "invalid QP bounds");
  static constexpr int kNMax = NMax;
  static constexpr int kMEqMax = MEqMax;
  static constexpr int kMInMax = MInMax;

  BoundedMatrix<NMax, NMax> H;
  BoundedVector<NMax> g;
  BoundedMatrix<detail::cap(MEqMax), NMax> A;  // = BoundedMatrix<MEqMax, NMax> for MEqMax >= 2
  BoundedVector<detail::cap(MEqMax)> b;
  BoundedMatrix<detail::cap(MInMax), NMax> C;  // = BoundedMatrix<MInMax, NMax> for MInMax >= 2
  BoundedVector<detail::cap(MInMax)> l, u;

  Problem() { resize(0, 0, 0); }
  Problem(int n, int meq, int min) { resize(n, meq, min); }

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

  int n() const { return static_cast<int>(g.size()); }
  int meq() const { return static_cast<int>(b.size()); }
  int min() const { return static_cast<int>(l.size()); }
};

}  // namespace quadctl::qp
