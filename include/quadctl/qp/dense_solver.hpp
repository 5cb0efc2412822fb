#pragma once
// quadctl::qp::Solver -- fixed-size, heap-free dense convex QP solver.
//
// Method: dual active-set method of Goldfarb & Idnani (Math. Prog. 27, 1983),
// in the product form of quadprog: H + eps I = L L', J = L^-T Q, J'N = [R; 0]
// with N the normals of the working set.
//
// Why this method (and not a primal active-set, ADMM or interior point):
//  * the problems are small (12..75 variables, <= ~80 rows) and dense, and
//    need exact (1e-9) answers at 500 Hz+: active-set methods finish in a
//    handful of O(n^2) steps, where ADMM (OSQP) needs many iterations for
//    1e-9 and interior points need an O(n^3) factorisation per iteration;
//  * a dual method needs no feasible starting point (no phase 1): it starts
//    from the unconstrained minimum and adds violated constraints, so it is
//    cheap when few constraints are active (the usual case here) and it
//    detects infeasibility by a certificate (a violated row that is a
//    non-positive combination of the active ones);
//  * the only factorisation is one Cholesky per solve; adding a constraint is
//    one Householder reflection on J (cheaper than quadprog's n-q Givens
//    rotations), dropping one is a few Givens rotations on R and J;
//  * warm starting is natural: the previous active set is factorised directly
//    (no x update per constraint), made dual feasible by dropping negative
//    multipliers, and the dual loop then only fixes what changed.
// The price is that H^-1 must exist: positive SEMIdefinite H is handled by
// factorising H + eps I (Settings::regularisation) and then removing the bias
// with proximal-point refinement passes (Settings::refinement_steps), which
// reuse the factorisation and active set and cost O(n^2) each.
//
// Constraint handling. Internally every constraint is n'x >= b with a GI
// multiplier u >= 0 (equalities: any sign):
//    equality row i   n =  A_i,  b =  b_i      (y_i = -u)
//    lower side of i  n =  C_i,  b =  l_i      (z_i = -u)
//    upper side of i  n = -C_i,  b = -u_i      (z_i = +u)
// A two-sided row is two constraints that share the row of C (no duplicated
// storage); at most one side of a row is in the working set. Linearly
// dependent equalities are skipped (and checked for consistency), all-zero
// rows work naturally (violated => infeasible).
//
// Real-time properties: solve() never allocates (all workspace is inline in
// the Solver object, which is therefore large: keep it static or a member,
// not on a small stack) and never throws; it is bounded by the iteration cap.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "quadctl/math/bounded.hpp"
#include "quadctl/qp/problem.hpp"
#include "quadctl/qp/result.hpp"
#include "quadctl/qp/settings.hpp"
#include "quadctl/qp/status.hpp"

namespace quadctl::qp {

/// Dense dual active-set QP solver (Goldfarb-Idnani, file comment) for a Problem of
/// the same bounds; heap-free, never throws, warm-started from the last active set.
template <int NMax, int MEqMax, int MInMax>
class Solver {
 public:
  using ProblemType = Problem<NMax, MEqMax, MInMax>;  ///< the problem it solves
  using ResultType = Result<NMax, MEqMax, MInMax>;  ///< what solve() fills

  Settings settings;  ///< may be changed between solves (validated by each solve)

  Solver() = default;
  explicit Solver(const Settings& s) : settings(s) {}  ///< With the given settings.

  /// Solves p into r. Never allocates, never throws. Returns r.status.
  Status solve(const ProblemType& p, ResultType& r) noexcept;

  /// Forgets the stored active set: the next solve starts cold.
  void resetWarmStart() noexcept { warm_count_ = 0; }

  /// Sets the warm-start guess explicitly: active[i] = -1 (lower), +1 (upper),
  /// 0 for rows 0..min-1 (same convention as Result::active).
  void setWarmStart(const std::array<signed char, MInMax>& active, int min) noexcept {
    warm_count_ = 0;
    for (int i = 0; i < std::min(min, MInMax); ++i) {
      if (active[i] != 0 && warm_count_ < NMax) {
        warm_row_[warm_count_] = i;
        warm_side_[warm_count_] = active[i] > 0 ? 1 : -1;
        ++warm_count_;
      }
    }
  }

  /// Number of inequality constraints in the stored warm-start guess.
  int warmStartSize() const noexcept { return warm_count_; }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  enum : signed char { kEq = 0, kLower = -1, kUpper = 1 };

  // ---- per-solve data -------------------------------------------------------
  const ProblemType* p_ = nullptr;
  int n_ = 0, meq_ = 0, min_ = 0;
  int q_ = 0;         // working-set size
  int iter_ = 0, max_iter_ = 0;
  double eps_ = 0.0;  // absolute regularisation
  double normJ_ = 0.0;
  double ftol_ = 0.0, dep_tol_ = 0.0;

  // ---- workspace (inline, no heap) ------------------------------------------
  BoundedMatrix<NMax, NMax> L_;  // Cholesky factor of H + eps I (lower)
  BoundedMatrix<NMax, NMax> J_;  // L^-T Q
  BoundedMatrix<NMax, NMax> R_;  // upper triangular, q x q used
  BoundedVector<NMax> x_, d_, z_, r_, np_, e_, w_, u_, v_, gk_, xs_, us_;
  BoundedVector<detail::cap(MInMax)> cx_, rowscale_, rowinv_;
  BoundedVector<detail::cap(MEqMax)> eqscale_;
  std::array<int, NMax> act_row_{}, sv_row_{};
  std::array<signed char, NMax> act_type_{}, sv_type_{};
  std::array<signed char, MInMax> row_state_{};  // side of row in working set
  std::array<signed char, MEqMax> eq_in_{};      // equality in working set
  std::array<int, MInMax> warm_row_{};
  std::array<signed char, MInMax> warm_side_{};
  int warm_count_ = 0;

  // ---- helpers ----------------------------------------------------------------
  Status validate(const ProblemType& p) const noexcept;
  bool factorize() noexcept;  // Cholesky of H + eps I into L_
  void resetJ() noexcept;     // J = L^-T, q = 0
  // Loads normal and rhs of a constraint into np_; returns the rhs.
  double loadNormal(int row, signed char type) noexcept {
    if (type == kEq) {
      np_.noalias() = p_->A.row(row).transpose();
      return p_->b[row];
    }
    if (type == kLower) {
      np_.noalias() = p_->C.row(row).transpose();
      return p_->l[row];
    }
    np_.noalias() = -p_->C.row(row).transpose();
    return -p_->u[row];
  }
  double activeRhs(int k) const noexcept {
    const int row = act_row_[k];
    const signed char t = act_type_[k];
    return t == kEq ? p_->b[row] : (t == kLower ? p_->l[row] : -p_->u[row]);
  }
  // d_ = J' np_; returns ||d_(q:n)|| and sets dependent.
  double computeD(bool& dependent) noexcept {
    d_.noalias() = J_.transpose() * np_;
    const double d2 = d_.segment(q_, n_ - q_).norm();
    dependent = !(d2 > dep_tol_ * normJ_ * np_.norm());
    return d2;
  }
  // Appends a constraint (normal already in d_ = J'n); keeps e_ = J'gk_ and
  // w_ = R^-T b_W up to date.
  void addConstraint(int row, signed char type, double rhs) noexcept;
  void dropConstraint(int k) noexcept;
  void solveR(int q) noexcept;  // r_ = R^-1 d_(0:q)
  // Working-set solution for linear term gk_; drops negative multipliers.
  // Counts drops as iterations; returns false if the cap is hit.
  bool workingSetSolution() noexcept;
  Status dualLoop() noexcept;
  // x = J [w; -e2]: minimiser of 1/2 x'(H+eps I)x + gk'x on the working set.
  void workingSetX() noexcept {
    const int q = q_, n = n_;
    v_.head(q) = w_.head(q);
    v_.segment(q, n - q) = -e_.segment(q, n - q);
    x_.noalias() = J_ * v_.head(n);
  }
  // u = R^-1 (w + e1), inequality multipliers clamped at >= 0 (rounding).
  void workingSetU() noexcept {
    const int q = q_;
    d_.head(q) = w_.head(q) + e_.head(q);
    solveR(q);
    u_.head(q) = r_.head(q);
  }
  Status runFromScratch(bool warm) noexcept;
  void saveState() noexcept {
    xs_ = x_;
    us_.head(q_) = u_.head(q_);
    for (int k = 0; k < q_; ++k) {
      sv_row_[k] = act_row_[k];
      sv_type_[k] = act_type_[k];
    }
  }
  int saved_q_ = 0;
  void fillResult(ResultType& r, Status s) noexcept;
  bool unboundedRay() noexcept;  // d_ = unit (x_ - xs_) if it is a direction of unbounded descent
};

// =============================================================================

template <int NMax, int MEqMax, int MInMax>
Status Solver<NMax, MEqMax, MInMax>::validate(const ProblemType& p) const noexcept {
  const int n = p.n(), meq = p.meq(), min = p.min();
  if (n < 1 || n > NMax || meq < 0 || meq > MEqMax || min < 0 || min > MInMax) return Status::InvalidInput;
  if (p.H.rows() != n || p.H.cols() != n) return Status::InvalidInput;
  if (p.A.rows() != meq || (meq > 0 && p.A.cols() != n)) return Status::InvalidInput;
  if (p.C.rows() != min || (min > 0 && p.C.cols() != n)) return Status::InvalidInput;
  if (p.u.size() != min) return Status::InvalidInput;
  if (!(settings.regularisation >= 0.0) || !std::isfinite(settings.regularisation)) return Status::InvalidInput;
  if (!(settings.feasibility_tol > 0.0) || !(settings.dependency_tol >= 0.0)) return Status::InvalidInput;
  // x * 0 is 0 for finite x and NaN for +-inf / NaN (needs IEEE semantics,
  // i.e. no -ffast-math): one vectorised sum per matrix.
  auto finite = [](const auto& m) { return !std::isnan((m.array() * 0.0).sum()); };
  if (!finite(p.H) || !finite(p.g)) return Status::InvalidInput;
  if (meq > 0 && (!finite(p.A) || !finite(p.b))) return Status::InvalidInput;
  if (min > 0 && !finite(p.C)) return Status::InvalidInput;
  for (int i = 0; i < min; ++i)
    if (std::isnan(p.l[i]) || std::isnan(p.u[i])) return Status::InvalidInput;
  // Symmetry: |H_ij - H_ji| <= 1e-9 * max|H|.
  const double hmax = p.H.cwiseAbs().maxCoeff();
  const double* h = p.H.data();
  double asym = 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = j + 1; i < n; ++i) asym = std::max(asym, std::abs(h[i + j * n] - h[j + i * n]));
  if (asym > 1e-9 * hmax) return Status::InvalidInput;
  return Status::Optimal;
}

template <int NMax, int MEqMax, int MInMax>
bool Solver<NMax, MEqMax, MInMax>::factorize() noexcept {
  const int n = n_;
  double s = 0.0;
  for (int i = 0; i < n; ++i) s = std::max(s, p_->H(i, i));
  if (!(s > 0.0)) s = 1.0;
  eps_ = settings.regularisation * s;
  const double piv_min = std::max(0.5 * eps_, 16.0 * n * std::numeric_limits<double>::epsilon() * s);
  L_.resize(n, n);
  L_.template triangularView<Eigen::Lower>() = p_->H.template triangularView<Eigen::Lower>();
  L_.diagonal().array() += eps_;
  // Right-looking column Cholesky (column-major, contiguous axpys).
  for (int k = 0; k < n; ++k) {
    const double piv = L_(k, k);
    if (!(piv > piv_min)) return false;
    const double lkk = std::sqrt(piv);
    L_(k, k) = lkk;
    const int m = n - k - 1;
    if (m == 0) break;
    double* __restrict__ lk = L_.col(k).data();
    const double inv = 1.0 / lkk;
    for (int i = k + 1; i < n; ++i) lk[i] *= inv;
    for (int j = k + 1; j < n; ++j) {
      const double ljk = lk[j];
      if (ljk == 0.0) continue;
      double* __restrict__ lj = L_.col(j).data();
      for (int i = j; i < n; ++i) lj[i] -= ljk * lk[i];
    }
  }
  return true;
}

template <int NMax, int MEqMax, int MInMax>
void Solver<NMax, MEqMax, MInMax>::resetJ() noexcept {
  const int n = n_;
  // Y = L^-1 (lower) by column-oriented forward substitution (contiguous
  // axpys, vectorised), then J = L^-T = Y' (upper triangular).
  J_.setZero(n, n);
  for (int k = 0; k < n; ++k) {
    double* __restrict__ y = J_.col(k).data();
    y[k] = 1.0;
    for (int j = k; j < n; ++j) {
      const double yj = y[j] / L_(j, j);
      y[j] = yj;
      if (yj == 0.0) continue;
      const double* __restrict__ lj = L_.col(j).data();
      for (int i = j + 1; i < n; ++i) y[i] -= yj * lj[i];
    }
  }
  J_.transposeInPlace();
  normJ_ = J_.norm();
  q_ = 0;
  for (int i = 0; i < min_; ++i) row_state_[i] = 0;
  for (int i = 0; i < meq_; ++i) eq_in_[i] = 0;
}

template <int NMax, int MEqMax, int MInMax>
void Solver<NMax, MEqMax, MInMax>::addConstraint(int row, signed char type, double rhs) noexcept {
  const int n = n_, q = q_, m2 = n - q;
  double alpha = d_[q];
  if (m2 > 1) {
    const double tail = d_.segment(q + 1, m2 - 1).squaredNorm();
    if (tail > 0.0) {
      // Householder reflection P with P d2 = alpha e0 applied to J2 = J(:, q:n).
      const double d0 = d_[q];
      const double nrm = std::sqrt(d0 * d0 + tail);
      alpha = d0 > 0.0 ? -nrm : nrm;
      v_.head(m2) = d_.segment(q, m2);
      v_[0] -= alpha;
      const double beta = 1.0 / (nrm * (nrm + std::abs(d0)));
      z_.noalias() = J_.middleCols(q, m2) * v_.head(m2);
      const double* __restrict__ zz = z_.data();
      for (int k = 0; k < m2; ++k) {
        const double c = beta * v_[k];
        if (c == 0.0) continue;
        double* __restrict__ jc = J_.col(q + k).data();
        for (int i = 0; i < n; ++i) jc[i] -= c * zz[i];
      }
      e_.segment(q, m2) -= (beta * v_.head(m2).dot(e_.segment(q, m2))) * v_.head(m2);
    }
  }
  R_.col(q).head(q) = d_.head(q);
  R_(q, q) = alpha;
  w_[q] = (rhs - (q > 0 ? R_.col(q).head(q).dot(w_.head(q)) : 0.0)) / alpha;
  act_row_[q] = row;
  act_type_[q] = type;
  if (type == kEq)
    eq_in_[row] = 1;
  else
    row_state_[row] = type;
  q_ = q + 1;
}

template <int NMax, int MEqMax, int MInMax>
void Solver<NMax, MEqMax, MInMax>::dropConstraint(int l) noexcept {
  const int n = n_;
  if (act_type_[l] == kEq)
    eq_in_[act_row_[l]] = 0;
  else
    row_state_[act_row_[l]] = 0;
  const int qold = q_;
  for (int j = l; j < qold - 1; ++j) {
    R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
    act_row_[j] = act_row_[j + 1];
    act_type_[j] = act_type_[j + 1];
    u_[j] = u_[j + 1];
  }
  const int q = qold - 1;
  for (int j = l; j < q; ++j) {
    const double a = R_(j, j), b = R_(j + 1, j);
    if (b == 0.0) continue;
    const double h = std::sqrt(a * a + b * b);
    const double c = a / h, s = b / h;
    R_(j, j) = h;
    R_(j + 1, j) = 0.0;
    for (int k = j + 1; k < q; ++k) {
      const double r1 = R_(j, k), r2 = R_(j + 1, k);
      R_(j, k) = c * r1 + s * r2;
      R_(j + 1, k) = -s * r1 + c * r2;
    }
    double* __restrict__ p1 = J_.col(j).data();
    double* __restrict__ p2 = J_.col(j + 1).data();
    for (int i = 0; i < n; ++i) {
      const double a1 = p1[i], a2 = p2[i];
      p1[i] = c * a1 + s * a2;
      p2[i] = -s * a1 + c * a2;
    }
    const double e1 = e_[j], e2 = e_[j + 1];
    e_[j] = c * e1 + s * e2;
    e_[j + 1] = -s * e1 + c * e2;
  }
  q_ = q;
  for (int i = l; i < q; ++i) {
    const double sum = i > 0 ? R_.col(i).head(i).dot(w_.head(i)) : 0.0;
    w_[i] = (activeRhs(i) - sum) / R_(i, i);
  }
}

template <int NMax, int MEqMax, int MInMax>
void Solver<NMax, MEqMax, MInMax>::solveR(int q) noexcept {
  r_.head(q) = d_.head(q);
  for (int j = q - 1; j >= 0; --j) {
    const double rj = r_[j] / R_(j, j);
    r_[j] = rj;
    if (j > 0) r_.head(j) -= rj * R_.col(j).head(j);
  }
}

template <int NMax, int MEqMax, int MInMax>
bool Solver<NMax, MEqMax, MInMax>::workingSetSolution() noexcept {
  e_.noalias() = J_.transpose() * gk_;
  for (int i = 0; i < q_; ++i) {  // w = R^-T b_W (forward substitution with R')
    const double s = i > 0 ? R_.col(i).head(i).dot(w_.head(i)) : 0.0;
    w_[i] = (activeRhs(i) - s) / R_(i, i);
  }
  for (;;) {
    workingSetU();
    int worst = -1;
    double wv = 0.0;
    for (int k = 0; k < q_; ++k)
      if (act_type_[k] != kEq && u_[k] < wv) {
        wv = u_[k];
        worst = k;
      }
    if (worst < 0) break;
    if (iter_ >= max_iter_) return false;
    ++iter_;
    dropConstraint(worst);  // keeps e_ and w_ up to date
  }
  workingSetX();
  return true;
}

template <int NMax, int MEqMax, int MInMax>
Status Solver<NMax, MEqMax, MInMax>::dualLoop() noexcept {
  const int n = n_, min = min_;
  const auto& C = p_->C;
  const auto& lo = p_->l;
  const auto& up = p_->u;
  for (;;) {
    // ---- pick the most violated constraint (distance to its hyperplane) ----
    int best = -1;
    signed char side = 0;
    if (min > 0) {
      cx_.noalias() = C * x_;
      const double xinf = x_.template lpNorm<Eigen::Infinity>();
      double bestv = 0.0;
      for (int i = 0; i < min; ++i) {
        if (row_state_[i] != 0) continue;
        const double v = cx_[i];
        const double tol = ftol_ * std::max(1.0, rowscale_[i] * xinf);
        const double vl = lo[i] - v, vu = v - up[i];
        if (vl > tol) {
          const double s = vl * rowinv_[i];
          if (s > bestv) {
            bestv = s;
            best = i;
            side = kLower;
          }
        } else if (vu > tol) {
          const double s = vu * rowinv_[i];
          if (s > bestv) {
            bestv = s;
            best = i;
            side = kUpper;
          }
        }
      }
    }
    if (best < 0) return Status::Optimal;

    const double bp = loadNormal(best, side);
    double unew = 0.0;
    for (;;) {
      bool dependent = false;
      const int q = q_;
      const double d2 = computeD(dependent);
      solveR(q);
      // Partial (dual) step: largest step keeping inequality multipliers >= 0.
      double t1 = kInf;
      int lidx = -1;
      for (int k = 0; k < q; ++k) {
        if (act_type_[k] == kEq) continue;
        if (r_[k] > 0.0) {
          const double ratio = u_[k] / r_[k];
          if (ratio < t1) {
            t1 = ratio;
            lidx = k;
          }
        }
      }
      // Full (primal) step: makes the constraint active.
      double t2 = kInf;
      if (!dependent) {
        const double sp = np_.dot(x_) - bp;  // < 0
        t2 = std::max(0.0, -sp / (d2 * d2));
      }
      if (t1 == kInf && t2 == kInf) return Status::Infeasible;
      if (iter_ >= max_iter_) return Status::MaxIterations;
      ++iter_;
      if (t2 == kInf) {  // dependent: pure dual step, then drop
        u_.head(q) -= t1 * r_.head(q);
        unew += t1;
        u_[lidx] = 0.0;
        dropConstraint(lidx);
        continue;
      }
      const double t = std::min(t1, t2);
      u_.head(q) -= t * r_.head(q);
      unew += t;
      for (int k = 0; k < q; ++k)
        if (act_type_[k] != kEq && u_[k] < 0.0) u_[k] = 0.0;
      if (t2 <= t1) {  // full step: add the constraint
        addConstraint(best, side, bp);
        u_[q] = unew;
        // x is the minimiser on the new working set: recompute it from the
        // factorisation (exact to rounding; x += t z would accumulate the
        // cancellation of large steps on ill-conditioned H).
        workingSetX();
        break;
      }
      z_.noalias() = J_.middleCols(q, n - q) * d_.segment(q, n - q);
      x_ += t * z_;
      u_[lidx] = 0.0;
      dropConstraint(lidx);
    }
  }
}

template <int NMax, int MEqMax, int MInMax>
Status Solver<NMax, MEqMax, MInMax>::runFromScratch(bool warm) noexcept {
  resetJ();
  // Equalities first, factorisation only (x is computed once afterwards).
  for (int i = 0; i < meq_; ++i) {
    if (q_ >= n_) break;
    const double rhs = loadNormal(i, kEq);
    bool dep = false;
    computeD(dep);
    if (!dep) addConstraint(i, kEq, rhs);
  }
  if (warm) {
    for (int k = 0; k < warm_count_; ++k) {
      if (q_ >= n_) break;
      const int row = warm_row_[k];
      const signed char side = warm_side_[k];
      if (row >= min_ || row_state_[row] != 0) continue;
      if (side == kLower ? !std::isfinite(p_->l[row]) : !std::isfinite(p_->u[row])) continue;
      const double rhs = loadNormal(row, side);
      bool dep = false;
      computeD(dep);
      if (!dep) addConstraint(row, side, rhs);
    }
  }
  gk_ = p_->g;
  if (!workingSetSolution()) return Status::MaxIterations;
  // Equalities skipped as dependent must be consistent.
  const double xinf = x_.template lpNorm<Eigen::Infinity>();
  for (int i = 0; i < meq_; ++i) {
    if (eq_in_[i]) continue;
    const double res = std::abs(p_->A.row(i).dot(x_) - p_->b[i]);
    if (res > ftol_ * std::max(1.0, eqscale_[i] * xinf)) return Status::Infeasible;
  }
  return dualLoop();
}

template <int NMax, int MEqMax, int MInMax>
Status Solver<NMax, MEqMax, MInMax>::solve(const ProblemType& p, ResultType& r) noexcept {
  p_ = &p;
  q_ = 0;
  iter_ = 0;
  r.iterations = 0;
  r.warm_started = false;
  Status st = validate(p);
  n_ = p.n();
  meq_ = p.meq();
  min_ = p.min();
  if (st != Status::Optimal) {
    fillResult(r, st);
    return st;
  }
  for (auto* v : {&x_, &d_, &z_, &r_, &np_, &e_, &w_, &u_, &v_, &gk_, &xs_, &us_}) v->setZero(n_);
  cx_.setZero(min_);
  R_.resize(n_, n_);
  for (int i = 0; i < min_; ++i) {
    if (p.l[i] > p.u[i] || p.l[i] == kInf || p.u[i] == -kInf) {
      fillResult(r, Status::Infeasible);
      return Status::Infeasible;
    }
  }
  if (!factorize()) {
    fillResult(r, Status::InvalidInput);
    return Status::InvalidInput;
  }
  ftol_ = settings.feasibility_tol;
  dep_tol_ = settings.dependency_tol;
  // row norms column by column (C is column-major)
  rowscale_.setZero(min_);
  rowinv_.setZero(min_);
  for (int j = 0; j < n_ && min_ > 0; ++j) {
    rowscale_.array() += p.C.col(j).array().abs();
    rowinv_.array() += p.C.col(j).array().square();
  }
  for (int i = 0; i < min_; ++i) rowinv_[i] = rowinv_[i] > 0.0 ? 1.0 / std::sqrt(rowinv_[i]) : 1.0;
  eqscale_.setZero(meq_);
  for (int j = 0; j < n_ && meq_ > 0; ++j) eqscale_.array() += p.A.col(j).array().abs();
  max_iter_ = settings.max_iterations > 0 ? settings.max_iterations : 3 * (n_ + meq_ + min_) + 10;
  iter_ = 0;

  bool warm = settings.warm_start && warm_count_ > 0;
  if (warm) {
    st = runFromScratch(true);
    if (st != Status::Optimal) warm = false;
  }
  if (!warm) st = runFromScratch(false);
  r.warm_started = warm;

  // Proximal refinement: removes the bias of the regularisation.
  bool restored = false, converged = true;
  if (st == Status::Optimal && eps_ > 0.0) {
    double prev_change = 0.0;
    converged = settings.refinement_steps <= 0;
    for (int k = 0; k < settings.refinement_steps; ++k) {
      saveState();
      saved_q_ = q_;
      gk_ = p.g - eps_ * x_;
      Status s2 = workingSetSolution() ? dualLoop() : Status::MaxIterations;
      if (s2 != Status::Optimal) {  // keep the regularised solution
        restored = true;
        x_ = xs_;
        q_ = saved_q_;
        for (int i = 0; i < min_; ++i) row_state_[i] = 0;
        for (int i = 0; i < meq_; ++i) eq_in_[i] = 0;
        for (int j = 0; j < q_; ++j) {
          act_row_[j] = sv_row_[j];
          act_type_[j] = sv_type_[j];
          u_[j] = us_[j];
          if (sv_type_[j] == kEq)
            eq_in_[sv_row_[j]] = 1;
          else
            row_state_[sv_row_[j]] = sv_type_[j];
        }
        break;
      }
      const double xn = 1.0 + x_.template lpNorm<Eigen::Infinity>();
      const double change = (x_ - xs_).template lpNorm<Eigen::Infinity>();
      const double rho = k == 0 ? change / xn : (prev_change > 0.0 ? change / prev_change : 0.0);
      prev_change = change;
      if (change * rho <= settings.refinement_tol * xn) {
        converged = true;
        break;
      }
    }
    // Passes that keep moving by the same step along a flat descent
    // direction are the signature of an unbounded problem: check that the
    // last step is a certificate (see status.hpp).
    if (!converged && !restored && unboundedRay()) st = Status::Unbounded;
  }
  if (st == Status::Optimal && !restored) {  // multipliers from the factorisation
    workingSetU();
    for (int k = 0; k < q_; ++k)
      if (act_type_[k] != kEq && u_[k] < 0.0) u_[k] = 0.0;
  }
  fillResult(r, st);
  if (st == Status::Unbounded) r.ray = d_;
  // Store the active set for the next warm start.
  warm_count_ = 0;
  if (st == Status::Optimal) {
    for (int k = 0; k < q_; ++k) {
      if (act_type_[k] == kEq) continue;
      warm_row_[warm_count_] = act_row_[k];
      warm_side_[warm_count_] = act_type_[k];
      ++warm_count_;
    }
  }
  return st;
}

template <int NMax, int MEqMax, int MInMax>
bool Solver<NMax, MEqMax, MInMax>::unboundedRay() noexcept {
  const ProblemType& p = *p_;
  d_ = x_ - xs_;
  const double dn = d_.norm();
  if (!(dn > 0.0) || !std::isfinite(dn)) return false;
  d_ /= dn;
  // Flat: curvature along d far below eps (curvature lambda makes the passes
  // contract by eps / (lambda + eps); a bounded problem's slow direction has
  // lambda ~ eps or more), or at the round-off of H d.
  const double hmax = p.H.diagonal().cwiseAbs().maxCoeff();
  w_.noalias() = p.H * d_;
  const double flat = std::max(1e-3 * eps_, 64.0 * std::numeric_limits<double>::epsilon() * hmax);
  if (w_.template lpNorm<Eigen::Infinity>() > flat) return false;
  // Descent, clearly above the round-off of g.
  if (!(p.g.dot(d_) < -1e-6 * p.g.norm())) return false;
  for (int i = 0; i < meq_; ++i)
    if (std::abs(p.A.row(i).dot(d_)) > ftol_ * std::max(1.0, eqscale_[i])) return false;
  for (int i = 0; i < min_; ++i) {
    const double c = p.C.row(i).dot(d_), tol = ftol_ * std::max(1.0, rowscale_[i]);
    if ((p.u[i] < kInf && c > tol) || (p.l[i] > -kInf && c < -tol)) return false;
  }
  return true;
}

template <int NMax, int MEqMax, int MInMax>
void Solver<NMax, MEqMax, MInMax>::fillResult(ResultType& r, Status s) noexcept {
  r.status = s;
  r.ray.resize(0);
  r.iterations = iter_;
  r.active.fill(0);
  r.num_active = 0;
  const bool sizes_ok = n_ >= 1 && n_ <= NMax && meq_ >= 0 && meq_ <= MEqMax && min_ >= 0 && min_ <= MInMax;
  if (!sizes_ok) {
    r.x.resize(0);
    r.y.resize(0);
    r.z.resize(0);
    r.iterations = 0;
    r.primal_residual = r.dual_residual = kInf;
    r.objective = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  r.y.setZero(meq_);
  r.z.setZero(min_);
  if (s == Status::InvalidInput) {
    r.x.setZero(n_);
    r.iterations = 0;
    r.primal_residual = r.dual_residual = kInf;
    r.objective = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  const ProblemType& p = *p_;
  if (x_.size() != n_) x_.setZero(n_);
  r.x = x_;
  for (int k = 0; k < q_; ++k) {
    const int row = act_row_[k];
    if (act_type_[k] == kEq) {
      r.y[row] = -u_[k];
    } else if (act_type_[k] == kLower) {
      r.z[row] = -u_[k];
      r.active[row] = -1;
      ++r.num_active;
    } else {
      r.z[row] = u_[k];
      r.active[row] = 1;
      ++r.num_active;
    }
  }
  double pres = 0.0;
  if (meq_ > 0) pres = (p.A * r.x - p.b).template lpNorm<Eigen::Infinity>();
  if (min_ > 0) {
    cx_.noalias() = p.C * r.x;
    for (int i = 0; i < min_; ++i) pres = std::max(pres, std::max(p.l[i] - cx_[i], cx_[i] - p.u[i]));
  }
  r.primal_residual = pres;
  w_.noalias() = p.H * r.x;
  r.objective = 0.5 * r.x.dot(w_) + p.g.dot(r.x);
  w_ += p.g;
  if (meq_ > 0) w_.noalias() += p.A.transpose() * r.y;
  if (min_ > 0) w_.noalias() += p.C.transpose() * r.z;
  r.dual_residual = w_.template lpNorm<Eigen::Infinity>();
}

}  // namespace quadctl::qp
