#pragma once
// Independent reference for the strict hierarchy: sequential QPs on the FULL
// variable (no null-space basis, no deferral), by the qp solver.
#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "quadctl/qp/qp.hpp"

namespace wbc_test {
using Dense = Eigen::MatrixXd;
using DVec = Eigen::VectorXd;

// Independent reference: sequential QPs on the FULL variable z (plus the
// level's slacks), the optimal values of all higher levels imposed as
// explicit constraints (A_k z = A_k z*_k, C_k z within the bounds widened by
// the optimal slack s*_k).
template <class T, int N, int ME, int MI>
struct Lexicographic {
  quadctl::qp::Solver<N, ME, MI> solver;
  quadctl::qp::Problem<N, ME, MI> prob;
  quadctl::qp::Result<N, ME, MI> res;

  bool solve(const std::vector<std::vector<const T*>>& levels, int n, DVec& z_out, std::vector<double>* obj = nullptr) {
    solver.settings.refinement_steps = 6;
    solver.settings.warm_start = false;
    Dense Aeq(0, n);
    DVec beq(0);
    Dense Cf(0, n);
    DVec lf(0), uf(0);
    DVec z = DVec::Zero(n);
    for (const auto& lev : levels) {
      Dense A(0, n), C(0, n);
      DVec b(0), lo(0), hi(0), w(0);
      for (const T* t : lev) {
        A.conservativeResize(A.rows() + t->rowsEq(), n);
        b.conservativeResize(b.size() + t->rowsEq());
        A.bottomRows(t->rowsEq()) = t->weight * Dense(t->A);
        b.tail(t->rowsEq()) = t->weight * DVec(t->b);
        const int k = t->rowsIn();
        C.conservativeResize(C.rows() + k, n);
        lo.conservativeResize(lo.size() + k);
        hi.conservativeResize(hi.size() + k);
        w.conservativeResize(w.size() + k);
        C.bottomRows(k) = Dense(t->C);
        lo.tail(k) = DVec(t->lower);
        hi.tail(k) = DVec(t->upper);
        w.tail(k).setConstant(t->weight);
      }
      const int k = static_cast<int>(C.rows());
      int rows = static_cast<int>(Cf.rows());
      for (int i = 0; i < k; ++i) rows += std::isfinite(lo[i]) + std::isfinite(hi[i]);
      prob.resize(n + k, static_cast<int>(Aeq.rows()), rows);
      prob.H.topLeftCorner(n, n) = A.transpose() * A;
      for (int i = 0; i < k; ++i) prob.H(n + i, n + i) = w[i] * w[i];
      prob.g.head(n) = -A.transpose() * b;
      if (Aeq.rows() > 0) {
        prob.A.leftCols(n) = Aeq;
        prob.b = beq;
      }
      int q = 0;
      for (int i = 0; i < Cf.rows(); ++i, ++q) {
        prob.C.row(q).head(n) = Cf.row(i);
        prob.l[q] = lf[i];
        prob.u[q] = uf[i];
      }
      for (int i = 0; i < k; ++i) {
        if (std::isfinite(hi[i])) {
          prob.C.row(q).head(n) = C.row(i);
          prob.C(q, n + i) = -1.0;
          prob.u[q++] = hi[i];
        }
        if (std::isfinite(lo[i])) {
          prob.C.row(q).head(n) = C.row(i);
          prob.C(q, n + i) = 1.0;
          prob.l[q++] = lo[i];
        }
      }
      const quadctl::qp::Status s = solver.solve(prob, res);
      if (s != quadctl::qp::Status::Optimal) return false;
      z = res.x.head(n);
      // Impose this level's optimum on the next ones: A z = A z*. The rows
      // of all levels together are dependent (more rows than variables), and
      // dependent equalities that agree only to rounding make a QP fail, so
      // an orthonormal basis of their row space is imposed instead (Eigen's
      // column-pivoting QR of [Aeq; A]', rank at 1e-10 relative).
      if (A.rows() > 0) {
        Dense stacked(Aeq.rows() + A.rows(), n);
        stacked << Aeq, A;
        Eigen::ColPivHouseholderQR<Dense> qr(stacked.transpose());
        qr.setThreshold(1e-10);
        const int r = static_cast<int>(qr.rank());
        const Dense Q = qr.householderQ();
        Aeq = Q.leftCols(r).transpose();
        beq = Aeq * z;
      }
      const int f0 = static_cast<int>(Cf.rows());
      Cf.conservativeResize(f0 + k, n);
      lf.conservativeResize(f0 + k);
      uf.conservativeResize(f0 + k);
      for (int i = 0; i < k; ++i) {
        const double c = C.row(i).dot(z);
        const double sl = std::max(0.0, std::max(lo[i] - c, c - hi[i]));
        Cf.row(f0 + i) = C.row(i);
        lf[f0 + i] = lo[i] - sl;
        uf[f0 + i] = hi[i] + sl;
      }
      if (obj) {
        double o = (A * z - b).squaredNorm();
        for (int i = 0; i < k; ++i) {
          const double c = C.row(i).dot(z);
          const double sl = std::max(0.0, std::max(lo[i] - c, c - hi[i]));
          o += w[i] * w[i] * sl * sl;
        }
        obj->push_back(std::sqrt(o));
      }
    }
    z_out = z;
    return true;
  }
};

}  // namespace wbc_test
