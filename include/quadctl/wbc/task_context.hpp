#pragma once
// TaskContext<ModelT>: everything a task may read when it writes its rows
// for one tick, and the contract of a task type (built-in or a user's).
//
// A task type T (see tasks.hpp for the paper's, examples/ for a user's) is
//
//   struct T {
//     static constexpr const char* kName = "...";
//     static constexpr int kRowsEq = ...;   // most equality rows it ever writes
//     static constexpr int kRowsIn = ...;   // most inequality rows it ever writes
//     template <class Rows> void fill(const TaskContext<ModelT>& c, Rows& rows);
//   };
//
// fill() first calls rows.resize(c.n, m, k) with m <= kRowsEq and
// k <= kRowsIn (everything zero, inequality rows inactive), then writes
// A (m x n), b, C (k x n), lower, upper on z = [vdot; lambda_stance]
// (contact_set.hpp: c.contacts.forceColumn(nv, leg) is a stance foot's
// first force column). The bounds are compile-time constants so that the
// WBC's storage is fixed-size (task_set.hpp sums them); a fill() that
// writes more rows makes the solve fail (InvalidInput), never overruns.
// Priority and weight are not the task's: they come from the WbcConfig
// (config.hpp: tasks[TaskId] for the paper's, extra_tasks[i] for the
// i-th extra task), so they can change between ticks. fill() runs inside
// the real-time tick: no heap, no exceptions; its own parameters and state
// are members of T (WholeBodyController::extraTask<i>()).
#include "quadctl/model/data.hpp"
#include "quadctl/wbc/config.hpp"
#include "quadctl/wbc/contact_set.hpp"
#include "quadctl/wbc/reference.hpp"

namespace quadctl::wbc {

/// What a task's fill() reads in one tick (file comment); all by reference,
/// valid during the call only.
template <class ModelT>
struct TaskContext {
  const ModelT& model;  ///< the robot
  const Data<ModelT>& data;  ///< computeAllTerms(model, data, q, v) done
  const typename ModelT::ConfigVector& q;  ///< measured q = [p world, quat xyzw, joints]
  const typename ModelT::TangentVector& v;  ///< measured v = [v world, omega world, qd]
  const WbcReference<ModelT::kLegs>& ref;  ///< this tick's reference (world frame)
  const ContactSet<ModelT::kLegs>& contacts;  ///< stance feet and their force columns in z
  const WbcConfig<ModelT::nj>& config;  ///< gains and limits of the paper's tasks
  int n;                                ///< columns of z: nv + 3 * contacts.count
};

}  // namespace quadctl::wbc
