#pragma once
// NullSpaceDecomposition: rank, orthonormal null-space basis and minimum-norm
// least-squares solution of one priority level's stacked rows B (m x r,
// already expressed on the free directions of the higher levels, B = A_p Z).
//
// Method: Householder QR with column pivoting of B^T (Businger-Golub),
//   B^T P = Q R,   Q = H_0 H_1 ... (orthogonal, r x r),  |R_00| >= |R_11| >= ...
// The rank k is the number of leading pivots |R_ii| above an absolute
// tolerance (see below). Then, with H_0 ... H_{k-1} only (the reflectors
// past the rank act on noise):
//   range(B^T) = span of the first k columns of H_0...H_{k-1},
//   null(B)    = span of the last r-k columns (orthonormal: the basis Z of
//                NOTES and of z = zbar + Z u),
// and since B = P R^T Q^T, a least-squares solution in the row space is
// u = Q [y; 0] with y = argmin |R_k^T y - P^T rhs| (R_k: first k rows of R),
// a triangular solve when k = m (consistent rows), a small Householder QR
// (m x k, full column rank) otherwise. This u is the minimum-norm solution.
//
// Why not the SVD pseudo-inverse of eqs. 51-54: the same rank information
// and an orthonormal basis at a fraction of the cost (the SVD of a 30 x 30
// costs ~410 us here against ~12 us for a COD/QR; this pivoted QR on the
// WBC's 6..18 x 12..30 blocks costs a few us) and no square projector
// I - A^+ A, which would keep the full variable and make every lower QP's
// Hessian singular (NOTES, "Hierarchy"). Column pivoting makes the rank
// decision reliable (rank-revealing in practice; the tolerance below is
// relative to the level's own row scale, so a block that is pure round-off
// because its rows lie in the span of higher tasks is seen as rank 0).
//
// Rank tolerance: pivot i counts iff |R_ii| > tol_abs, where the caller
// passes tol_abs = rank_tolerance * scale, scale = the largest row norm of
// the level's weighted rows BEFORE projection (|A_p Z| <= |A_p| since Z is
// orthonormal). Default rank_tolerance 1e-9 (WbcConfig): far above the
// ~1e-15 round-off of the projections, far below any physical singular
// value of the A1's task blocks away from exact kinematic singularities.
//
// Never allocates: all storage is bounded (RowsMax x ColsMax).
#include <algorithm>
#include <cmath>

#include <Eigen/Householder>
#include <Eigen/QR>

#include "quadctl/math/bounded.hpp"

namespace quadctl::wbc {

template <int RowsMax, int ColsMax>
class NullSpaceDecomposition {
 public:
  using TransposedMatrix = BoundedMatrix<ColsMax, RowsMax>;  // B^T: r x m

  NullSpaceDecomposition() : qr_(ColsMax, RowsMax), ls_(RowsMax, ColsMax) {}

  /// Decomposes B (m x r). tol_abs: absolute pivot threshold (see above).
  template <class Derived>
  void compute(const Eigen::MatrixBase<Derived>& B, double tol_abs) {
    m_ = static_cast<int>(B.rows());
    r_ = static_cast<int>(B.cols());
    rank_ = 0;
    if (m_ == 0 || r_ == 0) return;
    qr_.compute(B.transpose());
    const int t = std::min(m_, r_);
    const auto& R = qr_.matrixQR();
    while (rank_ < t && std::abs(R(rank_, rank_)) > tol_abs) ++rank_;
  }

  int rows() const { return m_; }
  int cols() const { return r_; }
  int rank() const { return rank_; }
  int nullity() const { return r_ - rank_; }

  /// Z_out = Z * N with N an orthonormal basis of null(B): the basis of the
  /// free directions after this level (n x (r - rank)). Z: n x r with
  /// n <= ColsMax. Z_out may not alias Z.
  template <class ZIn, class ZOut>
  void projectBasis(const ZIn& Z, ZOut& Z_out) {
    if (rank_ == 0) {
      Z_out = Z;
      return;
    }
    work_ = Z;  // n x r
    auto Q = qr_.householderQ();
    Q.setLength(rank_);
    work_.applyOnTheRight(Q);  // Z H_0 ... H_{k-1}
    Z_out = work_.rightCols(r_ - rank_);
  }

  /// Orthonormal null-space basis N (r x (r - rank)).
  template <class NOut>
  void nullSpaceBasis(NOut& N) const {
    N.setZero(r_, r_ - rank_);
    N.bottomRows(r_ - rank_).setIdentity();
    if (rank_ == 0) return;
    auto Q = qr_.householderQ();
    Q.setLength(rank_);
    N.applyOnTheLeft(Q);
  }

  /// Minimum-norm least-squares solution u (r) of B u = rhs (m).
  template <class Rhs, class Out>
  void solve(const Rhs& rhs, Out& u) {
    u.setZero(r_);
    if (rank_ == 0) return;
    const auto& R = qr_.matrixQR();
    const auto& perm = qr_.colsPermutation().indices();
    rhs_p_.resize(m_);
    for (int j = 0; j < m_; ++j) rhs_p_[j] = rhs[perm[j]];  // P^T rhs
    y_.resize(rank_);
    if (rank_ == m_) {
      // Consistent: R11^T y = P^T rhs exactly (R11 upper triangular, m x m).
      y_ = rhs_p_;
      R.topLeftCorner(rank_, rank_).template triangularView<Eigen::Upper>().transpose().solveInPlace(y_);
    } else {
      // K = R_k^T (m x k), full column rank: least squares by Householder QR.
      K_.setZero(m_, rank_);
      for (int i = 0; i < rank_; ++i)
        for (int j = i; j < m_; ++j) K_(j, i) = R(i, j);
      ls_.compute(K_);
      y_ = ls_.solve(rhs_p_);
    }
    u.head(rank_) = y_;
    auto Q = qr_.householderQ();
    Q.setLength(rank_);
    u.applyOnTheLeft(Q);  // u = H_0 ... H_{k-1} [y; 0]
  }

 private:
  int m_ = 0, r_ = 0, rank_ = 0;
  BoundedMatrix<ColsMax, ColsMax> work_;
  Eigen::ColPivHouseholderQR<TransposedMatrix> qr_;
  BoundedMatrix<RowsMax, ColsMax> K_;
  Eigen::HouseholderQR<BoundedMatrix<RowsMax, ColsMax>> ls_;
  BoundedVector<RowsMax> rhs_p_;
  BoundedVector<ColsMax> y_;
};

}  // namespace quadctl::wbc
