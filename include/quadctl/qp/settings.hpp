#pragma once
// quadctl::qp::Settings -- solver parameters. The defaults are the recommended
// values for the contact-force and whole-body-control QPs of quadctl.

namespace quadctl::qp {

/// Parameters of qp::Solver (dimensionless tolerances; defaults as recommended for
/// quadctl's QPs).
struct Settings {
  /// Cap on active-set changes (each constraint added or dropped by the dual
  /// active-set loop counts one, summed over warm attempt, cold fallback and
  /// refinement passes). <= 0 means automatic: 3 * (n + meq + min) + 10.
  int max_iterations = 0;

  /// Relative Tikhonov term: the solver factorises H + eps I with
  ///   eps = regularisation * s,  s = max_i H_ii  (s = 1 if H == 0).
  /// It makes positive SEMIdefinite H usable by the dual method (which needs
  /// H^-1). Its bias on the solution is then removed by `refinement_steps`
  /// proximal-point passes (see below). 0 disables it (H must then be
  /// positive definite, otherwise InvalidInput).
  double regularisation = 1e-9;

  /// A constraint row i is considered violated when its violation exceeds
  ///   feasibility_tol * max(1, ||C_i||_1 * ||x||_inf)
  /// (same rule for the equality consistency check). Active constraints are
  /// satisfied to rounding error; inactive ones to this tolerance.
  double feasibility_tol = 1e-9;

  /// Start from the active set of the previous Optimal solve (or the one given
  /// to Solver::setWarmStart). Falls back to a cold start if that fails.
  bool warm_start = true;

  /// Maximum number of proximal-point refinement passes after convergence:
  /// re-solve  min 1/2 x'(H + eps I)x + (g - eps x_k)'x  from the current
  /// factorisation and active set (O(n^2) each when the active set does not
  /// change). A pass multiplies the regularisation error in a direction of
  /// reduced curvature lambda by rho = eps / (lambda + eps). Passes stop early
  /// when the estimated remaining error  |dx_k| * rho_k  (rho_1 = |dx_1| /
  /// (1 + |x|), rho_k = |dx_k| / |dx_k-1|, inf-norms) is below
  /// refinement_tol * (1 + |x|_inf): one pass for well-conditioned problems.
  /// 0 returns the plain regularised solution.
  int refinement_steps = 5;
  double refinement_tol = 1e-13;  ///< relative stop test of the refinement passes (see refinement_steps)

  /// A constraint normal n is treated as linearly dependent on the active set
  /// when the part of J'n outside the active range is below
  ///   dependency_tol * ||J||_F * ||n||_2   (J = L^-T Q).
  double dependency_tol = 1e-12;
};

}  // namespace quadctl::qp
