#pragma once
// NullSpaceDecomposition: rank, orthonormal null-space basis and minimum-norm
// least-squares solution of one priority level's stacked rows B (m x r,
// already expressed on the free directions of the higher levels, B = A_p Z).
//
// Method: Householder QR with column pivoting of B^T (Businger-Golub,
// pivoted_qr.hpp),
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
// Tall blocks (m > r, e.g. Table 3's priority 2: 18 rows on 12 free
// directions) are first decomposed directly, B P = Q R: when that shows full
// column rank (the usual case) the null space is empty and the unique
// least-squares u = P R^-1 Q^T rhs costs one QR instead of two; otherwise
// the B^T route above is taken.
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

#include "quadctl/math/bounded.hpp"
#include "quadctl/wbc/pivoted_qr.hpp"

namespace quadctl::wbc {

/// Rank, orthonormal null-space basis and minimum-norm solution of one
/// priority level's rows B (file comment). Never allocates.
template <int RowsMax, int ColsMax>
class NullSpaceDecomposition {
 public:
  /// Decomposes B (m x r). tol_abs: absolute pivot threshold (see above).
  template <class Derived>
  void compute(const Eigen::MatrixBase<Derived>& B, double tol_abs) {
    m_ = static_cast<int>(B.rows());
    r_ = static_cast<int>(B.cols());
    rank_ = 0;
    tall_full_rank_ = false;
    if (m_ == 0 || r_ == 0) return;
    if (m_ > r_) {
      second_.compute(B, tol_abs);
      if (second_.rank() == r_) {
        tall_full_rank_ = true;
        rank_ = r_;
        return;
      }
    }
    wide_.computeTransposed(B, tol_abs);
    rank_ = wide_.rank();
  }

  int rows() const { return m_; }  ///< m, rows of B
  int cols() const { return r_; }  ///< r, columns of B (free directions left by the higher levels)
  int rank() const { return rank_; }  ///< numerical rank of B
  int nullity() const { return r_ - rank_; }  ///< r - rank: directions left for the lower levels

  /// Z_out = Z * N with N an orthonormal basis of null(B): the basis of the
  /// free directions after this level (n x (r - rank)). Z: n x r with
  /// n <= ColsMax. Z_out may not alias Z.
  template <class ZIn, class ZOut>
  void projectBasis(const ZIn& Z, ZOut& Z_out) {
    if (rank_ == r_) {
      Z_out.resize(Z.rows(), 0);
      return;
    }
    if (rank_ == 0) {
      Z_out = Z;
      return;
    }
    work_ = Z;                        // n x r
    wide_.applyQOnTheRight(work_);    // Z H_0 ... H_{k-1}
    Z_out = work_.rightCols(r_ - rank_);
  }

  /// Orthonormal null-space basis N (r x (r - rank)).
  template <class NOut>
  void nullSpaceBasis(NOut& N) const {
    N.setZero(r_, r_ - rank_);
    if (rank_ == r_) return;
    N.bottomRows(r_ - rank_).setIdentity();
    if (rank_ > 0) wide_.applyQ(N);
  }

  /// Minimum-norm least-squares solution u (r) of B u = rhs (m).
  template <class Rhs, class Out>
  void solve(const Rhs& rhs, Out& u) {
    u.setZero(r_);
    if (rank_ == 0) return;
    if (tall_full_rank_) {
      // B P = Q R, full column rank: u = P R^-1 (Q^T rhs)_{0:r}.
      c_ = rhs;
      second_.applyQt(c_);
      backSubstitute(second_, r_, c_);
      for (int i = 0; i < r_; ++i) u[second_.perm(i)] = c_[i];
      return;
    }
    // B^T P = Q R: R_k^T y = P^T rhs, u = Q [y; 0].
    c_.resize(m_);
    for (int j = 0; j < m_; ++j) c_[j] = rhs[wide_.perm(j)];
    if (rank_ == m_) {
      // Consistent (full row rank): forward substitution with R11^T.
      for (int i = 0; i < rank_; ++i) {
        double s = c_[i];
        for (int j = 0; j < i; ++j) s -= wide_.R(j, i) * c_[j];
        c_[i] = s / wide_.R(i, i);
      }
      u.head(rank_) = c_.head(rank_);
    } else {
      // K = R_k^T (m x k), full column rank: least squares by a second QR.
      K_.setZero(m_, rank_);
      for (int i = 0; i < rank_; ++i)
        for (int j = i; j < m_; ++j) K_(j, i) = wide_.R(i, j);
      second_.compute(K_, 0.0);
      second_.applyQt(c_);
      const int kk = second_.rank();
      backSubstitute(second_, kk, c_);
      for (int i = 0; i < kk; ++i) u[second_.perm(i)] = c_[i];
    }
    wide_.applyQ(u);  // u = H_0 ... H_{k-1} [y; 0]
  }

 private:
  template <class QR, class V>
  static void backSubstitute(const QR& qr, int k, V& c) {
    for (int i = k - 1; i >= 0; --i) {
      double s = c[i];
      for (int j = i + 1; j < k; ++j) s -= qr.R(i, j) * c[j];
      c[i] = s / qr.R(i, i);
    }
  }

  int m_ = 0, r_ = 0, rank_ = 0;
  bool tall_full_rank_ = false;
  PivotedQR<ColsMax, RowsMax> wide_;  // B^T: r x m
  // B itself (m x r, m > r) in compute(), or K = R_k^T (m x k) in solve():
  // one object, since K is factorised only when B was not of full column
  // rank, and B's factors are then no longer needed (saves RowsMax x ColsMax).
  PivotedQR<RowsMax, ColsMax> second_;
  BoundedMatrix<RowsMax, ColsMax> K_;
  BoundedMatrix<ColsMax, ColsMax> work_;
  BoundedVector<(RowsMax > ColsMax ? RowsMax : ColsMax)> c_;
};

}  // namespace quadctl::wbc
