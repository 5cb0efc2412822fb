#pragma once
// quadctl::qp::Status -- outcome of a QP solve.

namespace quadctl::qp {

/// Outcome of Solver::solve().
///  Optimal       x satisfies the KKT conditions of the (regularised, then
///                refined -- see settings.hpp) problem; y, z are its multipliers.
///  Infeasible    the constraints have no common point: l_i > u_i for some row,
///                inconsistent equalities, or the dual method found a violated
///                constraint that no step can satisfy (a certificate of
///                primal infeasibility). x is the last iterate, not a solution.
///  Unbounded     the objective decreases without bound on the feasible set:
///                H is singular along a direction d with g'd < 0, A d = 0 and
///                no inequality bounding d (Result::ray is d, a certificate of
///                dual infeasibility, as OSQP's dual_inf_cert). Detected by the
///                refinement passes (Settings::refinement_steps > 0); x is the
///                last iterate, not a solution.
///  MaxIterations the cap on active-set changes was reached first; x is the
///                last (dual-feasible, primal-infeasible) iterate, not a solution.
///  InvalidInput  sizes out of range or inconsistent, NaN/Inf in H, g, A, b, C,
///                NaN in l, u, non-symmetric H, H not positive semidefinite
///                (Cholesky of H + eps I fails), or invalid settings.
enum class Status { Optimal, Infeasible, Unbounded, MaxIterations, InvalidInput };

/// Name of a status for logs.
inline const char* toString(Status s) {
  switch (s) {
    case Status::Optimal: return "Optimal";
    case Status::Infeasible: return "Infeasible";
    case Status::Unbounded: return "Unbounded";
    case Status::MaxIterations: return "MaxIterations";
    case Status::InvalidInput: return "InvalidInput";
  }
  return "Unknown";
}

}  // namespace quadctl::qp
