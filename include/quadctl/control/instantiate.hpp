#pragma once
// Explicit instantiation of the control stack for one robot shape.
//
// quadctl is header-only and every class is a template, so each translation
// unit that calls Controller::tick compiles the planner, both WBC solvers and
// their QPs again: about 50 s with GCC 12 and 20 s with Clang 14 for the A1.
// A program with several such translation units can compile the stack once:
//
//   // one .cpp of the program
//   #include "quadctl/control/instantiate.hpp"
//   QUADCTL_INSTANTIATE_CONTROL_STACK(4, 3)   // legs, joints per leg
//
//   // every other .cpp (or a header they share)
//   #include "quadctl/control/instantiate.hpp"
//   QUADCTL_EXTERN_CONTROL_STACK(4, 3)
//
// This works because the heavy entry points (Controller::tick,
// WholeBodyController::solve, HierarchicalSolver::solve,
// WeightedSolver::solve, MotionPlanner::update, ContactForcePlanner::compute
// and all of qp::Solver) are defined outside their class: an explicit
// instantiation declaration only suppresses non-inline members. All
// translation units must agree on the compile flags that change code
// (NDEBUG, EIGEN_RUNTIME_NO_MALLOC, sanitizers), as for any library.
#include "quadctl/control/controller.hpp"

namespace quadctl::detail {
template <int Legs, int JointsPerLeg>
using StackDims = wbc::WbcDims<Model<Legs, JointsPerLeg>>;
}  // namespace quadctl::detail

// Template arguments shared by wbc::HierarchicalSolver and wbc::WeightedSolver
// inside WholeBodyController<Model<L, J>> (see WholeBodyController::Hierarchy).
#define QUADCTL_WBC_SOLVER_ARGS_(L, J)                                                                  \
  ::quadctl::detail::StackDims<L, J>::kNZ, ::quadctl::detail::StackDims<L, J>::kTaskEqMax,                \
      ::quadctl::detail::StackDims<L, J>::kTaskInMax, ::quadctl::detail::StackDims<L, J>::kNumTasks,       \
      ::quadctl::detail::StackDims<L, J>::kLevelEqMax, ::quadctl::detail::StackDims<L, J>::kInTotalMax

#define QUADCTL_CONTROL_STACK_(EXTERN, L, J)                                                   \
  EXTERN template class ::quadctl::planner::ContactForcePlanner<L>;                             \
  EXTERN template class ::quadctl::planner::MotionPlanner<L>;                                   \
  EXTERN template class ::quadctl::wbc::HierarchicalSolver<QUADCTL_WBC_SOLVER_ARGS_(L, J)>;     \
  EXTERN template class ::quadctl::wbc::WeightedSolver<QUADCTL_WBC_SOLVER_ARGS_(L, J)>;         \
  EXTERN template class ::quadctl::wbc::WholeBodyController<::quadctl::Model<L, J>>;            \
  EXTERN template class ::quadctl::control::Controller<::quadctl::Model<L, J>>;

/// In exactly one translation unit: compiles the stack for Model<L, J>.
#define QUADCTL_INSTANTIATE_CONTROL_STACK(L, J) QUADCTL_CONTROL_STACK_(, L, J)
/// Everywhere else: use that translation unit's copy instead of compiling one.
#define QUADCTL_EXTERN_CONTROL_STACK(L, J) QUADCTL_CONTROL_STACK_(extern, L, J)
