#pragma once
// HierarchicalSolver: strict prioritisation of tasks (paper Sect. 3.3,
// eqs. 48-58), on an orthonormal null-space basis.
//
// Tasks with the same priority form one level; within it their rows are
// scaled by the task weights and stacked. Level p solves
//
//   min_{u, s}  1/2 |B_p u - r_p|^2 + 1/2 sum_j w_j^2 s_j^2                    (eqs. 48, 56)
//   s.t.        lower_j - s_j <= C_j (zbar + Z u) <= upper_j + s_j    (own inequality rows)
//               frozen rows of all higher levels (bounds widened by their optimal slack s*)
//
// with z = zbar + Z u (eq. 55), B_p = A_p Z, r_p = b_p - A_p zbar, and Z an
// orthonormal basis of the null space of all higher equality rows (the
// recursive projector of eq. 54 in basis form, NOTES "Hierarchy"; see
// null_space.hpp). After the level, zbar <- zbar + Z u*, Z <- Z N(B_p),
// and its inequality rows are frozen with their optimal slack: a lower level
// can never make a higher inequality worse (eq. 56). A level whose Z has no
// columns left is skipped (nothing can move).
//
// The optimal value (B_p u*, s*) of each level is unique (strictly convex
// in those), so the optimal set of levels 0..p is exactly
// {z : A_k z = A_k z*_k, C_k z within frozen bounds, k <= p}; freezing is
// exact, not an approximation (the test checks the result against a
// sequential full-variable lexicographic solve).
//
// Deferred feasibility (NOTES, "Priority 0 ... hard constraints first").
// The hard rows are feasible in normal operation, so slacks are zero and the
// expensive eq. 48 QP with one slack per row is almost never needed. Each
// level is first processed optimistically in closed form: the least-squares
// u of its equality rows (minimum norm, one pivoted QR) and its inequality
// rows appended as hard rows with zero slack, tentatively. Whenever that
// tentative set intersected with the chosen affine set is non-empty the
// result is exactly the strict hierarchy's (each level then attains its
// unconstrained optimum on the feasible set, with zero slack, and the optimum
// is unique). Non-emptiness is established either by the final point
// satisfying every tentative row (checked at the end), or by a later QP that
// includes them being feasible. When the check fails, the deepest tentative
// level that still had free directions is re-solved as a QP with all higher
// rows hard (and so on upwards if that QP is infeasible); such a QP level
// first treats its own inequality rows as hard and only adds the slacks of
// eq. 56 when that is infeasible or when a multiplier of its own rows is not
// zero (then the slack optimum differs from the hard one). Each level is
// converted at most once, so a tick needs at most (levels) QPs plus their
// slack variants. With Table 3 on four feet the normal tick needs no QP at
// all; when a limit is active, one QP with 12 variables.
//
// Heap-free and exception-free; the object is large (bounded workspace for
// MaxTasks + 1 bases): keep it as a member.
#include <algorithm>
#include <array>
#include <cmath>

#include "quadctl/qp/qp.hpp"
#include "quadctl/qp/warm_start.hpp"
#include "quadctl/wbc/null_space.hpp"
#include "quadctl/wbc/task.hpp"

namespace quadctl::wbc {

/// QP settings of the hierarchy's levels: the solver defaults with three
/// proximal refinement passes instead of one. A level's Hessian B^T B is
/// singular whenever the level has fewer rows than free directions, and the
/// extra passes (O(n^2) each, only on the rare QP ticks) remove the
/// regularisation bias to ~1e-9 on ill-conditioned blocks as well.
inline qp::Settings hierarchyQpSettings() {
  qp::Settings s;
  s.refinement_steps = 3;
  return s;
}

/// Tolerances and options of the strict hierarchy (eqs. 48-58; file comment).
struct HierarchySettings {
  /// Pivot threshold relative to the largest weighted row norm of the level
  /// (see null_space.hpp).
  double rank_tolerance = 1e-9;
  /// A tentative (deferred) hard row i is accepted at the final z when its
  /// violation <= feasibility_tolerance * max(1, |C_i|_1 |z|_inf).
  double feasibility_tolerance = 1e-9;
  /// A QP level's hard solution is its slack solution when every multiplier
  /// of its own rows satisfies |mu_i| |C_i Z| <= multiplier_tolerance * max(1, |g|, |H u|).
  double multiplier_tolerance = 1e-9;
  /// false: no deferral, every level with inequalities below or at it is a QP
  /// (the plain scheme of eqs. 55-58; for comparison and tests).
  bool defer_feasibility = true;
  /// Decompose consecutive deferred levels together when their stacked rows
  /// have full row rank (exactly equivalent, see mergeEnd()).
  bool merge_levels = true;
  /// Fill LevelReport::objective at the end of solve() (one residual per
  /// task). The WBC turns it off in the tick and computes it only when its
  /// report is asked for (levelObjectives()).
  bool report_objectives = true;
  qp::Settings qp = hierarchyQpSettings();  ///< QP settings of the levels solved as QPs
};

/// How a level was solved.
enum class LevelStatus : int {
  NotRun = 0,    ///< not reached (an earlier level failed)
  Skipped,       ///< no free directions left (or no rows): nothing to optimise
  LeastSquares,  ///< closed form (pivoted QR), its inequality rows deferred and verified
  QpHard,        ///< QP, own inequality rows hard (their slacks are zero)
  QpSlack,       ///< QP with the slacks of eq. 56 on its own inequality rows
  Failed,        ///< the QP failed (see qp_status)
};

/// Name of a level status for logs.
inline const char* toString(LevelStatus s) {
  switch (s) {
    case LevelStatus::NotRun: return "not-run";
    case LevelStatus::Skipped: return "skipped";
    case LevelStatus::LeastSquares: return "least-squares";
    case LevelStatus::QpHard: return "qp-hard";
    case LevelStatus::QpSlack: return "qp-slack";
    case LevelStatus::Failed: return "failed";
  }
  return "unknown";
}

/// How one priority level was solved.
struct LevelReport {
  int priority = -1;  ///< the level's priority (0 highest)
  int tasks = 0;  ///< enabled tasks at this priority
  int rows_eq = 0;      ///< stacked equality rows
  int rows_in = 0;      ///< own inequality rows
  int free_before = 0;  ///< columns of Z entering the level
  int rank = 0;         ///< rank of B_p = A_p Z
  int free_after = 0;   ///< columns of Z leaving it
  LevelStatus status = LevelStatus::NotRun;  ///< how it was solved
  qp::Status qp_status = qp::Status::Optimal;  ///< of the last QP of this level (if any)
  int qp_iterations = 0;                       ///< summed over this level's QPs
  int qp_solves = 0;  ///< QPs solved for this level (backtracks re-solve)
  double objective = 0.0;  ///< sqrt(sum w^2 (|A z - b|^2 + |s_in|^2)) at the final z
  int frozen_widened = 0;  ///< times the frozen rows above had to be widened by the tolerance (solveLevelQp)
};

/// The last solve of a HierarchicalSolver (or WeightedSolver: one entry per priority).
template <int MaxLevels>
struct HierarchyReport {
  int num_levels = 0;  ///< priority levels with enabled tasks
  std::array<LevelReport, MaxLevels> levels{};  ///< per level, highest priority first (first num_levels used)
  int backtracks = 0;  ///< tentative levels re-solved as QPs
  int qp_solves = 0;  ///< QPs solved in total
  bool success = false;  ///< every level solved (z is the solution)
  int failed_level = -1;  ///< the level that failed, -1: none
  qp::Status failure_status = qp::Status::Optimal;  ///< the failed level's QP status (Optimal: none failed)
};

/// Strict task hierarchy on z (eqs. 48-58; file comment): orthonormal null-space
/// bases per level, least-squares levels where possible, QPs with frozen slacks
/// where inequalities bind. Heap-free, bounded by the template sizes.
template <int NZ, int EqMax, int InMax, int MaxTasks, int LevelEqMax, int InTotalMax>
class HierarchicalSolver {
 public:
  using TaskT = Task<NZ, EqMax, InMax>;  ///< rows of one task
  using Vector = BoundedVector<NZ>;  ///< z
  using Report = HierarchyReport<MaxTasks>;  ///< report of a solve
  static constexpr int kQpN = NZ + InTotalMax;  ///< most QP variables: u plus one slack per own row
  static constexpr int kQpIn = 2 * InTotalMax;  ///< most QP inequality rows: a two-sided row with slack is two rows
  using QpProblem = qp::Problem<kQpN, 0, kQpIn>;  ///< a level's QP
  using QpResult = qp::Result<kQpN, 0, kQpIn>;  ///< a level's QP solution and info
  using QpSolver = qp::Solver<kQpN, 0, kQpIn>;  ///< the level QP solver

  HierarchySettings settings;  ///< may be changed between solves

  HierarchicalSolver() = default;
  explicit HierarchicalSolver(const HierarchySettings& s) : settings(s) {}  ///< With the given settings.

  /// Solves the hierarchy of `count` tasks (disabled ones are ignored), all
  /// with n columns, into z (size n). `signature` identifies the problem
  /// structure for warm starts across calls (e.g. the contact mask); QP
  /// warm starts are used only when it and the sizes match. Returns
  /// report().success; on failure z holds the last iterate and the report says
  /// which level failed and why.
  bool solve(const TaskT* const* tasks, int count, int n, Vector& z, unsigned signature = 0);

  const Report& report() const { return report_; }  ///< the last solve's report
  /// LevelReport::objective of the last solve's levels at z into rep (the
  /// tasks passed to that solve must still be alive and unchanged).
  void levelObjectives(const Vector& z, Report& rep) const {
    for (int p = 0; p < L_; ++p) {
      double s = 0.0;
      for (int i = begin_[p]; i < end_[p]; ++i) {
        const double res = sorted_[i]->residual(z);
        s += sorted_[i]->weight * sorted_[i]->weight * res * res;
      }
      rep.levels[p].objective = std::sqrt(s);
    }
  }
  /// Number of levels of the last solve and the basis of the free directions
  /// after level p (n x free_after), for tests and analysis (for a level
  /// inside a merged group, only the group's last level has its basis).
  int numLevels() const { return L_; }
  const BoundedMatrix<NZ, NZ>& basisAfter(int p) const { return Z_[p + 1]; }  ///< Z after level p (n x free_after)

 private:
  enum class Mode : unsigned char { Deferred, Qp };
  enum class Step { Ok, Backtrack, Fail };

  // ---- levels ----------------------------------------------------------------
  void buildLevels(const TaskT* const* tasks, int count) {
    nt_ = 0;
    for (int i = 0; i < count; ++i) {
      const TaskT* t = tasks[i];
      if (!t || !t->enabled()) continue;
      // stable insertion by priority
      int k = nt_++;
      while (k > 0 && sorted_[k - 1]->priority > t->priority) {
        sorted_[k] = sorted_[k - 1];
        --k;
      }
      sorted_[k] = t;
    }
    L_ = 0;
    for (int i = 0; i < nt_; ++i) {
      if (L_ == 0 || sorted_[i]->priority != sorted_[begin_[L_ - 1]]->priority) {
        begin_[L_] = i;
        ++L_;
      }
      end_[L_ - 1] = i + 1;
    }
    report_.num_levels = L_;
  }
  int levelRowsEq(int p) const {
    int m = 0;
    for (int i = begin_[p]; i < end_[p]; ++i) m += sorted_[i]->rowsEq();
    return m;
  }

  // ---- one level ---------------------------------------------------------------
  /// Az_, bz_ = the weighted equality rows (z space) of levels p..q, m rows
  /// in all; returns the largest row norm (the rank tolerance's scale).
  double stackEqualities(int p, int q, int m) {
    Az_.resize(m, n_);
    bz_.resize(m);
    int row = 0;
    for (int j = p; j <= q; ++j)
      for (int i = begin_[j]; i < end_[j]; ++i) {
        const TaskT& t = *sorted_[i];
        const int mi = t.rowsEq();
        if (mi == 0) continue;
        Az_.middleRows(row, mi) = t.weight * t.A;
        bz_.segment(row, mi) = t.weight * t.b;
        row += mi;
      }
    double scale = 0.0;
    for (int i = 0; i < m; ++i) scale = std::max(scale, Az_.row(i).norm());
    return scale;
  }

  Step runLevel(int p) {
    LevelReport& rep = report_.levels[p];
    rep.priority = sorted_[begin_[p]]->priority;
    rep.tasks = end_[p] - begin_[p];
    const int r = static_cast<int>(Z_[p].cols());
    rep.free_before = r;
    // Stack the weighted equality rows (z space) and the own inequality rows.
    int m = 0, k = 0;
    for (int i = begin_[p]; i < end_[p]; ++i) {
      m += sorted_[i]->rowsEq();
      k += sorted_[i]->rowsIn();
    }
    rep.rows_eq = m;
    rep.rows_in = k;
    if (r == 0 || (m == 0 && k == 0)) {
      rep.status = LevelStatus::Skipped;
      rep.rank = 0;
      Z_[p + 1] = Z_[p];
      identity_[p + 1] = identity_[p];
      rep.free_after = r;
      return Step::Ok;
    }
    if (ncar_ + k > InTotalMax) {
      rep.qp_status = qp::Status::InvalidInput;
      rep.status = LevelStatus::Failed;
      return Step::Fail;
    }
    const double scale = stackEqualities(p, p, m);
    // Own inequality rows go straight into the carried storage after ncar_.
    const int own0 = ncar_;
    int row = own0;
    for (int i = begin_[p]; i < end_[p]; ++i) {
      const TaskT& t = *sorted_[i];
      for (int j = 0; j < t.rowsIn(); ++j, ++row) {
        G_.row(row).head(n_) = t.C.row(j);
        glo_[row] = t.lower[j];
        ghi_[row] = t.upper[j];
        gw_[row] = t.weight;
      }
    }
    // While no level has had rank yet, Z is the identity (level 0 of Table 3):
    // skip the products with it.
    const bool identity = identity_[p];
    if (identity)
      B_ = Az_;
    else
      B_.noalias() = Az_ * Z_[p];
    rhs_ = bz_;
    rhs_.noalias() -= Az_ * zbar_;
    dec_.compute(B_, settings.rank_tolerance * std::max(scale, 1e-300));
    rep.rank = dec_.rank();

    if (mode_[p] == Mode::Deferred) {
      dec_.solve(rhs_, u_);
      if (identity)
        zbar_ += u_;
      else
        zbar_.noalias() += Z_[p] * u_;
      ncar_ = own0 + k;  // tentative, zero slack
      rep.status = LevelStatus::LeastSquares;
    } else {
      const Step st = solveLevelQp(p, own0, k, r);
      if (st != Step::Ok) return st;
    }
    if (dec_.nullity() == 0)
      Z_[p + 1].resize(n_, 0);
    else if (identity)
      dec_.nullSpaceBasis(Z_[p + 1]);
    else
      dec_.projectBasis(Z_[p], Z_[p + 1]);
    identity_[p + 1] = identity && dec_.rank() == 0;
    rep.free_after = static_cast<int>(Z_[p + 1].cols());
    return Step::Ok;
  }

  // ---- consecutive deferred levels in one decomposition ----------------------
  // If the stacked equality rows of deferred levels p..q have full row rank
  // on the current free directions, every one of those levels reaches zero
  // residual and the sequential minimum-norm solutions and null spaces equal
  // those of the stacked system: one pivoted QR instead of q - p + 1 (Table
  // 3: dynamic consistency and contact motion, 6 + 3 nc rows on nv + 3 nc
  // directions). Rank-deficient stacks fall back to level by level.
  int mergeEnd(int p) const {
    if (!settings.merge_levels || mode_[p] != Mode::Deferred) return p;
    const int r = static_cast<int>(Z_[p].cols());
    int m = levelRowsEq(p);
    if (m == 0 || r == 0) return p;
    int q = p;
    while (q + 1 < L_ && mode_[q + 1] == Mode::Deferred) {
      const int mn = levelRowsEq(q + 1);
      if (mn == 0 || m + mn > r || m + mn > LevelEqMax) break;
      m += mn;
      ++q;
    }
    return q;
  }

  bool runMerged(int p, int q) {
    const int r = static_cast<int>(Z_[p].cols());
    int m = 0, k = 0;
    for (int j = p; j <= q; ++j)
      for (int i = begin_[j]; i < end_[j]; ++i) {
        m += sorted_[i]->rowsEq();
        k += sorted_[i]->rowsIn();
      }
    if (ncar_ + k > InTotalMax) return false;
    const double scale = stackEqualities(p, q, m);
    const bool identity = identity_[p];
    if (identity)
      B_ = Az_;
    else
      B_.noalias() = Az_ * Z_[p];
    dec_.compute(B_, settings.rank_tolerance * std::max(scale, 1e-300));
    if (dec_.rank() < m) return false;  // not full row rank: level by level
    rhs_ = bz_;
    rhs_.noalias() -= Az_ * zbar_;
    dec_.solve(rhs_, u_);
    if (identity)
      zbar_ += u_;
    else
      zbar_.noalias() += Z_[p] * u_;
    // Own inequality rows of all merged levels: tentative, zero slack.
    int row = ncar_;
    for (int j = p; j <= q; ++j)
      for (int i = begin_[j]; i < end_[j]; ++i) {
        const TaskT& t = *sorted_[i];
        for (int jj = 0; jj < t.rowsIn(); ++jj, ++row) {
          G_.row(row).head(n_) = t.C.row(jj);
          glo_[row] = t.lower[jj];
          ghi_[row] = t.upper[jj];
          gw_[row] = t.weight;
        }
      }
    ncar_ = row;
    if (dec_.nullity() == 0)
      Z_[q + 1].resize(n_, 0);
    else if (identity)
      dec_.nullSpaceBasis(Z_[q + 1]);
    else
      dec_.projectBasis(Z_[p], Z_[q + 1]);
    identity_[q + 1] = false;
    int free = r;
    for (int j = p; j <= q; ++j) {
      LevelReport& rep = report_.levels[j];
      rep.priority = sorted_[begin_[j]]->priority;
      rep.tasks = end_[j] - begin_[j];
      rep.rows_eq = levelRowsEq(j);
      rep.rows_in = 0;
      for (int i = begin_[j]; i < end_[j]; ++i) rep.rows_in += sorted_[i]->rowsIn();
      rep.free_before = free;
      rep.rank = rep.rows_eq;
      free -= rep.rows_eq;
      rep.free_after = free;
      rep.status = LevelStatus::LeastSquares;
      group_start_[j] = p;
    }
    return true;
  }

  // QP of level p. When every carried row is verified (frozen by an
  // accepted level) and the QP still reports them infeasible, the set is
  // empty only by round-off: rows frozen at their attained value (a used
  // slack, or an active bound) are implicit equalities that the basis does
  // not eliminate, and on the next level's basis they can miss each other
  // by 1e-16. Those rows are then widened by the feasibility tolerance (the
  // scale of the deferred-row check) and the level is tried once more; a
  // solve that never meets this case is unchanged.
  Step solveLevelQp(int p, int own0, int k, int r) {
    const bool verified_above = nver_ >= own0;
    const Step st = solveLevelQpOnce(p, own0, k, r);
    if (st != Step::Fail || !verified_above || report_.levels[p].qp_status != qp::Status::Infeasible || own0 == 0)
      return st;
    const double zi = std::max(1.0, zbar_.cwiseAbs().maxCoeff());
    for (int i = 0; i < own0; ++i) {
      const double tol = settings.feasibility_tolerance * std::max(1.0, G_.row(i).head(n_).template lpNorm<1>() * zi);
      glo_[i] -= tol;
      ghi_[i] += tol;
    }
    ++report_.levels[p].frozen_widened;
    return solveLevelQpOnce(p, own0, k, r);
  }

  // QP of level p: hard first, slacks (eq. 56/57) when needed.
  Step solveLevelQpOnce(int p, int own0, int k, int r) {
    LevelReport& rep = report_.levels[p];
    const bool tentative_above = nver_ < own0;
    // Carried + own rows on u: GZ u within [lo - G zbar, hi - G zbar].
    const int nrows = own0 + k;
    if (identity_[p])
      GZ_ = G_.topLeftCorner(nrows, n_);
    else
      GZ_.noalias() = G_.topLeftCorner(nrows, n_) * Z_[p];
    Gz0_.noalias() = G_.topLeftCorner(nrows, n_) * zbar_;
    Hu_.noalias() = B_.transpose() * B_;
    gu_.noalias() = -(B_.transpose() * rhs_);

    // Hard attempt: the own rows without slack.
    prob_.resize(r, 0, nrows);
    prob_.H = Hu_;
    prob_.g = gu_;
    prob_.C = GZ_;
    for (int i = 0; i < nrows; ++i) {
      prob_.l[i] = glo_[i] - Gz0_[i];
      prob_.u[i] = ghi_[i] - Gz0_[i];
    }
    const qp::Status hard = runQp(p, 0);
    rep.qp_status = hard;
    if (hard == qp::Status::Optimal) {
      if (!ownRowsBind(own0, nrows, r)) {
        u_ = res_.x.head(r);
        accept(p, own0, k, r);
        rep.status = LevelStatus::QpHard;
        return Step::Ok;
      }
    } else if (hard == qp::Status::Infeasible) {
      if (k == 0) {
        rep.status = LevelStatus::Failed;
        return tentative_above ? Step::Backtrack : Step::Fail;
      }
    } else {
      rep.status = LevelStatus::Failed;
      return Step::Fail;
    }
    // Slack QP: x = [u; s], own row j -> C u - s <= hi', C u + s >= lo'.
    int rows = own0;
    for (int i = own0; i < nrows; ++i) rows += (std::isfinite(ghi_[i]) ? 1 : 0) + (std::isfinite(glo_[i]) ? 1 : 0);
    prob_.resize(r + k, 0, rows);
    prob_.H.topLeftCorner(r, r) = Hu_;
    for (int j = 0; j < k; ++j) prob_.H(r + j, r + j) = gw_[own0 + j] * gw_[own0 + j];
    prob_.g.head(r) = gu_;
    prob_.C.topLeftCorner(own0, r) = GZ_.topRows(own0);
    for (int i = 0; i < own0; ++i) {
      prob_.l[i] = glo_[i] - Gz0_[i];
      prob_.u[i] = ghi_[i] - Gz0_[i];
    }
    int q = own0;
    for (int j = 0; j < k; ++j) {
      const int i = own0 + j;
      if (std::isfinite(ghi_[i])) {
        prob_.C.row(q).head(r) = GZ_.row(i);
        prob_.C(q, r + j) = -1.0;
        prob_.u[q] = ghi_[i] - Gz0_[i];
        ++q;
      }
      if (std::isfinite(glo_[i])) {
        prob_.C.row(q).head(r) = GZ_.row(i);
        prob_.C(q, r + j) = 1.0;
        prob_.l[q] = glo_[i] - Gz0_[i];
        ++q;
      }
    }
    const qp::Status s = runQp(p, 1);
    rep.qp_status = s;
    if (s == qp::Status::Optimal) {
      u_ = res_.x.head(r);
      accept(p, own0, k, r);
      rep.status = LevelStatus::QpSlack;
      return Step::Ok;
    }
    rep.status = LevelStatus::Failed;
    if (s == qp::Status::Infeasible && tentative_above) return Step::Backtrack;
    return Step::Fail;
  }

  // After an optimal hard QP: does a multiplier of the level's own rows
  // (own0..nrows) matter? Then the slack optimum of eq. 56 differs from the
  // hard one and the slack QP is needed.
  bool ownRowsBind(int own0, int nrows, int r) const {
    double gscale = 1.0;
    gscale = std::max(gscale, gu_.cwiseAbs().maxCoeff());
    const BoundedVector<NZ> Hx = Hu_ * res_.x.head(r);
    gscale = std::max(gscale, Hx.cwiseAbs().maxCoeff());
    for (int i = own0; i < nrows; ++i)
      if (std::abs(res_.z[i]) * GZ_.row(i).norm() > settings.multiplier_tolerance * gscale) return true;
    return false;
  }

  qp::Status runQp(int p, int variant) {
    solver_.settings = settings.qp;
    const qp::Status s = warm_[p][variant].solve(solver_, prob_, res_, sig_);
    LevelReport& rep = report_.levels[p];
    rep.qp_iterations += res_.iterations;
    ++rep.qp_solves;
    ++report_.qp_solves;
    return s;
  }

  // zbar <- zbar + Z u; own rows frozen with their optimal slack (eq. 56);
  // everything carried so far is now known feasible.
  void accept(int p, int own0, int k, int r) {
    (void)r;
    if (identity_[p])
      zbar_ += u_;
    else
      zbar_.noalias() += Z_[p] * u_;
    for (int i = own0; i < own0 + k; ++i) {
      const double c = G_.row(i).head(n_).dot(zbar_);
      const double s = std::max(0.0, std::max(glo_[i] - c, c - ghi_[i]));
      glo_[i] -= s;
      ghi_[i] += s;
    }
    ncar_ = own0 + k;
    nver_ = ncar_;
    last_qp_level_ = p;
  }

  bool tentativeRowsHold() {
    const double zi = std::max(1.0, zbar_.cwiseAbs().maxCoeff());
    const int k = ncar_ - nver_;
    Gz0_.noalias() = G_.block(nver_, 0, k, n_) * zbar_;  // GEMV, vectorised
    for (int j = 0; j < k; ++j) {
      const int i = nver_ + j;
      const double c = Gz0_[j];
      const double viol = std::max(glo_[i] - c, c - ghi_[i]);
      if (viol <= 0.0) continue;
      const double tol = settings.feasibility_tolerance * std::max(1.0, G_.row(i).head(n_).template lpNorm<1>() * zi);
      if (viol > tol) return false;
    }
    return true;
  }

  // Deepest deferred level below q, after the last QP level, that had free
  // directions: re-solving it as a QP is the cheapest way to restore
  // feasibility. -1 if none.
  int backtrackLevel(int q) const {
    for (int j = std::min(q, L_) - 1; j > last_qp_level_; --j)
      if (mode_[j] == Mode::Deferred && report_.levels[j].status == LevelStatus::LeastSquares &&
          report_.levels[j].free_before > 0)
        return j;
    // A QP level itself may be re-run only if it is q (handled by caller).
    return -1;
  }
  // Level j becomes a QP level; the solve resumes from the start of its
  // group (snapshots exist only at group starts).
  int restore(int level) {
    mode_[level] = Mode::Qp;
    const int j = group_start_[level];
    ++report_.backtracks;
    zbar_ = snap_zbar_[j];
    ncar_ = snap_ncar_[j];
    nver_ = snap_nver_[j];
    last_qp_level_ = snap_lastqp_[j];
    for (int p = j; p < L_; ++p) {
      const int iters = report_.levels[p].qp_iterations, solves = report_.levels[p].qp_solves;
      report_.levels[p] = LevelReport();
      report_.levels[p].qp_iterations = iters;
      report_.levels[p].qp_solves = solves;
    }
    return j;
  }

  bool fail(int p, qp::Status s) {
    report_.success = false;
    report_.failed_level = p;
    report_.failure_status = s;
    return false;
  }

  Report report_;
  unsigned sig_ = 0;
  int n_ = 0;
  // levels
  std::array<const TaskT*, MaxTasks> sorted_{};
  std::array<int, MaxTasks> begin_{}, end_{};
  std::array<Mode, MaxTasks> mode_{};
  int nt_ = 0, L_ = 0;
  // state
  Vector zbar_;
  std::array<BoundedMatrix<NZ, NZ>, MaxTasks + 1> Z_;
  std::array<bool, MaxTasks + 1> identity_{};  // Z_[p] is the identity
  std::array<Vector, MaxTasks> snap_zbar_;
  std::array<int, MaxTasks> snap_ncar_{}, snap_nver_{}, snap_lastqp_{};
  std::array<int, MaxTasks> group_start_{};  // first level of the merged group of a level
  int ncar_ = 0, nver_ = 0, last_qp_level_ = -1;
  // carried inequality rows (z space) with frozen bounds
  BoundedMatrix<InTotalMax, NZ> G_ = BoundedMatrix<InTotalMax, NZ>::Zero(InTotalMax, NZ);
  std::array<double, InTotalMax> glo_{}, ghi_{}, gw_{};
  // level workspace
  BoundedMatrix<LevelEqMax, NZ> Az_, B_;
  BoundedVector<LevelEqMax> bz_, rhs_;
  BoundedVector<NZ> u_;
  BoundedMatrix<InTotalMax, NZ> GZ_;
  BoundedVector<InTotalMax> Gz0_;
  BoundedMatrix<NZ, NZ> Hu_;
  BoundedVector<NZ> gu_;
  NullSpaceDecomposition<LevelEqMax, NZ> dec_;
  // QP
  QpProblem prob_;
  QpResult res_;
  QpSolver solver_;
  std::array<std::array<qp::WarmStartMemory<kQpIn>, 2>, MaxTasks> warm_{};  // hard and slack QP of each level
};

template <int NZ, int EqMax, int InMax, int MaxTasks, int LevelEqMax, int InTotalMax>
bool HierarchicalSolver<NZ, EqMax, InMax, MaxTasks, LevelEqMax, InTotalMax>::solve(const TaskT* const* tasks, int count, int n, Vector& z,
                                                                      unsigned signature) {
  report_ = Report();
  sig_ = signature;
  n_ = n;
  z.setZero(n);
  if (n <= 0 || n > NZ || count < 0 || count > MaxTasks) return fail(-1, qp::Status::InvalidInput);
  buildLevels(tasks, count);
  for (int i = 0; i < nt_; ++i)
    if (sorted_[i]->cols() != n) return fail(-1, qp::Status::InvalidInput);
  for (int p = 0; p < L_; ++p) {
    mode_[p] = settings.defer_feasibility ? Mode::Deferred : Mode::Qp;
    if (levelRowsEq(p) > LevelEqMax) return fail(p, qp::Status::InvalidInput);
  }
  zbar_.setZero(n);
  Z_[0].setIdentity(n, n);
  identity_[0] = true;
  ncar_ = 0;
  nver_ = 0;
  last_qp_level_ = -1;
  int p = 0;
  int guard = 0;
  while (true) {
    if (++guard > (L_ + 2) * (L_ + 2)) return fail(p, qp::Status::MaxIterations);  // unreachable: <= L_ restarts
    if (p == L_) {
      // Deferred rows must hold at the final point.
      if (nver_ < ncar_ && !tentativeRowsHold()) {
        const int j = backtrackLevel(L_);
        if (j < 0) return fail(L_ - 1, qp::Status::Infeasible);
        p = restore(j);
        continue;
      }
      nver_ = ncar_;
      break;
    }
    snap_zbar_[p] = zbar_;
    snap_ncar_[p] = ncar_;
    snap_nver_[p] = nver_;
    snap_lastqp_[p] = last_qp_level_;
    group_start_[p] = p;
    int q = mergeEnd(p);
    if (q > p && !runMerged(p, q)) q = p;
    if (q > p) {
      p = q + 1;
      continue;
    }
    const Step st = runLevel(p);
    if (st == Step::Backtrack) {
      const int j = backtrackLevel(p);
      if (j < 0) return fail(p, report_.levels[p].qp_status);
      p = restore(j);
      continue;
    }
    if (st == Step::Fail) return fail(p, report_.levels[p].qp_status);
    ++p;
  }
  z = zbar_;
  if (settings.report_objectives) levelObjectives(z, report_);
  report_.success = true;
  return true;
}

}  // namespace quadctl::wbc
