#pragma once
// PivotedQR: Householder QR with column pivoting (Businger & Golub 1965;
// Golub & Van Loan, Alg. 5.4.1) for the small bounded matrices of the WBC,
//
//   A P = Q R,   Q = H_0 H_1 ... H_{k-1},  H_j = I - tau_j v_j v_j^T,
//
// stopped at the numerical rank k: the first column whose remaining norm
// is <= tol_abs ends the factorisation (that norm is |R_kk| of the next
// pivot, so this is the usual "|R_ii| > tol" rank rule). Written with plain
// column loops (dot + axpy on contiguous columns): at these sizes (<= 60 x 30)
// the per-call overhead of a general library kernel dominates the
// arithmetic, and this is ~2x faster than Eigen's ColPivHouseholderQR here.
// Column norms are downdated and recomputed when cancellation makes the
// downdate unreliable (LAPACK xGEQP3's rule). Never allocates.
#include <algorithm>
#include <array>
#include <cmath>

#include "quadctl/math/bounded.hpp"

namespace quadctl::wbc {

/// Householder QR with column pivoting, stopped at the numerical rank, on
/// bounded storage (file comment). Never allocates.
template <int MaxRows, int MaxCols>
class PivotedQR {
 public:
  using Matrix = BoundedMatrix<MaxRows, MaxCols>;  ///< bounded storage of the factorised matrix

  /// Factorises A (m x n) in place of an internal copy.
  template <class Derived>
  void compute(const Eigen::MatrixBase<Derived>& A, double tol_abs) {
    qr_ = A;
    factorize(tol_abs);
  }
  /// Factorises the transpose of A (n x m).
  template <class Derived>
  void computeTransposed(const Eigen::MatrixBase<Derived>& A, double tol_abs) {
    qr_ = A.transpose();
    factorize(tol_abs);
  }

  int rows() const { return m_; }  ///< m of the factorised matrix
  int cols() const { return n_; }  ///< n of the factorised matrix
  int rank() const { return k_; }  ///< numerical rank k (pivots above tol_abs)
  /// R (upper triangle of the first rank() rows), Householder vectors below.
  const Matrix& matrixQR() const { return qr_; }
  double R(int i, int j) const { return qr_(i, j); }  ///< entry (i, j) of R, i <= j < cols(), i < rank()
  /// Column j of A P is column perm(j) of A.
  int perm(int j) const { return perm_[j]; }

  /// x <- Q^T x (x: m x c, any column count).
  template <class X>
  void applyQt(X& x) const {
    for (int j = 0; j < k_; ++j) reflectLeft(j, x);
  }
  /// x <- Q x.
  template <class X>
  void applyQ(X& x) const {
    for (int j = k_ - 1; j >= 0; --j) reflectLeft(j, x);
  }
  /// x <- x Q (x: c x m).
  template <class X>
  void applyQOnTheRight(X& x) const {
    const int rows = static_cast<int>(x.rows());
    w_.resize(rows);
    for (int j = 0; j < k_; ++j) {
      if (tau_[j] == 0.0) continue;
      // w = x(:, j:m) v  (v_j = 1), then x(:, j:m) -= tau w v^T.
      w_ = x.col(j);
      for (int i = j + 1; i < m_; ++i) w_ += qr_(i, j) * x.col(i);
      w_ *= tau_[j];
      x.col(j) -= w_;
      for (int i = j + 1; i < m_; ++i) x.col(i) -= qr_(i, j) * w_;
    }
  }

 private:
  template <class X>
  void reflectLeft(int j, X& x) const {
    const double t = tau_[j];
    if (t == 0.0) return;
    const int len = m_ - j - 1;
    const auto v = qr_.col(j).segment(j + 1, len);
    for (int c = 0; c < x.cols(); ++c) {
      auto xc = x.col(c);
      const double w = t * (xc[j] + v.dot(xc.segment(j + 1, len)));
      xc[j] -= w;
      xc.segment(j + 1, len) -= w * v;
    }
  }

  void factorize(double tol_abs) {
    m_ = static_cast<int>(qr_.rows());
    n_ = static_cast<int>(qr_.cols());
    k_ = 0;
    for (int j = 0; j < n_; ++j) {
      perm_[j] = j;
      norm2_[j] = qr_.col(j).squaredNorm();
      ref2_[j] = norm2_[j];
    }
    const double tol2 = tol_abs * tol_abs;
    const int t = std::min(m_, n_);
    for (int k = 0; k < t; ++k) {
      // Pivot: the column with the largest remaining norm.
      int p = k;
      for (int j = k + 1; j < n_; ++j)
        if (norm2_[j] > norm2_[p]) p = j;
      if (!(norm2_[p] > tol2)) break;  // numerical rank reached (also stops on NaN)
      if (p != k) {
        qr_.col(k).head(m_).swap(qr_.col(p).head(m_));
        std::swap(norm2_[k], norm2_[p]);
        std::swap(ref2_[k], ref2_[p]);
        std::swap(perm_[k], perm_[p]);
      }
      // Householder vector of qr(k:m, k).
      const int len = m_ - k - 1;
      auto col = qr_.col(k);
      const double alpha = col[k];
      const double xnorm2 = len > 0 ? col.segment(k + 1, len).squaredNorm() : 0.0;
      if (xnorm2 == 0.0) {
        tau_[k] = 0.0;
      } else {
        const double beta = alpha >= 0.0 ? -std::sqrt(alpha * alpha + xnorm2) : std::sqrt(alpha * alpha + xnorm2);
        tau_[k] = (beta - alpha) / beta;
        col.segment(k + 1, len) /= (alpha - beta);
        col[k] = beta;
        // Apply to the remaining columns.
        const auto v = qr_.col(k).segment(k + 1, len);
        const double tk = tau_[k];
        for (int c = k + 1; c < n_; ++c) {
          auto xc = qr_.col(c);
          const double w = tk * (xc[k] + v.dot(xc.segment(k + 1, len)));
          xc[k] -= w;
          xc.segment(k + 1, len) -= w * v;
        }
      }
      // Downdate the remaining column norms; recompute after cancellation.
      for (int c = k + 1; c < n_; ++c) {
        if (norm2_[c] == 0.0) continue;
        const double r = qr_(k, c);
        double nn = norm2_[c] - r * r;
        if (nn <= 0.05 * ref2_[c] || !(nn > 0.0)) {
          nn = len > 0 ? qr_.col(c).segment(k + 1, len).squaredNorm() : 0.0;
          ref2_[c] = nn;
        }
        norm2_[c] = nn;
      }
      k_ = k + 1;
    }
  }

  Matrix qr_;
  int m_ = 0, n_ = 0, k_ = 0;
  std::array<double, MaxCols> tau_{}, norm2_{}, ref2_{};
  std::array<int, MaxCols> perm_{};
  mutable BoundedVector<(MaxRows > MaxCols ? MaxRows : MaxCols)> w_;  // rows of x in applyQOnTheRight (<= MaxRows)
};

}  // namespace quadctl::wbc
