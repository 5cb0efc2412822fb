#pragma once
// WarmStartMemory: the active set of the last optimal solve of one problem
// structure, and a solve that reuses it only when the structure is the same
// (a caller's signature, e.g. the contact mask, and the sizes n, min): an
// active set of another structure indexes other rows and would only slow
// the solver down. One per QP a caller alternates between (the WBC's level
// QPs and their slack variants, the weighted QP and its softened variant).
#include <array>

#include "quadctl/qp/status.hpp"

namespace quadctl::qp {

/// The last optimal active set of one QP structure, reused only for the same
/// structure (file comment).
template <int MInMax>
struct WarmStartMemory {
  bool valid = false;  ///< holds the active set of an optimal solve
  unsigned signature = 0;  ///< the caller's structure signature of that solve (e.g. the contact mask)
  ///@{
  int n = 0, min = 0;  ///< its variables and inequality rows
  ///@}
  std::array<signed char, MInMax> active{};  ///< its active set (Result::active: +1 upper, -1 lower, 0 inactive)

  /// Solves prob with solver (its settings as set by the caller), warm
  /// started from this memory when the settings allow it and the structure
  /// matches, cold otherwise; remembers the active set of an optimal solve.
  template <class SolverT, class ProblemT, class ResultT>
  Status solve(SolverT& solver, const ProblemT& prob, ResultT& res, unsigned sig) noexcept {
    if (solver.settings.warm_start && valid && signature == sig && n == prob.n() && min == prob.min())
      solver.setWarmStart(active, min);
    else
      solver.resetWarmStart();
    const Status s = solver.solve(prob, res);
    valid = s == Status::Optimal;
    if (valid) {
      signature = sig;
      n = prob.n();
      min = prob.min();
      active = res.active;
    }
    return s;
  }
};

}  // namespace quadctl::qp
