#pragma once
// The WBC's task set: the paper's tasks (tasks.hpp, in TaskId order) followed
// by any extra task types a user adds (task_context.hpp), as one
// compile-time list, and the storage bounds derived from it. Adding a task
// means writing one task type and naming it in WholeBodyController<ModelT,
// Extra...>; no enum, switch or hand-counted size changes.
#include <algorithm>
#include <tuple>
#include <type_traits>

#include "quadctl/wbc/task.hpp"
#include "quadctl/wbc/tasks.hpp"

namespace quadctl::wbc {

/// The paper's nine task types, in TaskId order (Table 3).
template <class ModelT>
using BuiltinTasks =
    std::tuple<builtin::DynamicConsistency<ModelT>, builtin::TorqueLimits<ModelT>, builtin::ContactForceLimits<ModelT>,
               builtin::ContactMotion<ModelT>, builtin::ComPosition<ModelT>, builtin::BaseOrientation<ModelT>,
               builtin::SwingFootPosition<ModelT>, builtin::ContactForceRegularisation<ModelT>,
               builtin::Posture<ModelT>>;

namespace detail {
template <class Tuple, std::size_t... I>
constexpr bool inTaskIdOrder(std::index_sequence<I...>) {
  return ((static_cast<std::size_t>(std::tuple_element_t<I, Tuple>::kId) == I) && ...);
}
template <class... T>
struct RowBounds {
  static constexpr int kEqMax = std::max({0, T::kRowsEq...});
  static constexpr int kInMax = std::max({0, T::kRowsIn...});
  static constexpr int kEqSum = (0 + ... + T::kRowsEq);
  static constexpr int kInSum = (0 + ... + T::kRowsIn);
};
template <class Tuple>
struct TupleBounds;
template <class... T>
struct TupleBounds<std::tuple<T...>> : RowBounds<T...> {};
}  // namespace detail

/// Sizes of the WBC of a model with extra task types Extra...: variables,
/// task rows, totals, all from the task types' compile-time row bounds.
template <class ModelT, class... Extra>
struct WbcDims {
  using Tasks = decltype(std::tuple_cat(std::declval<BuiltinTasks<ModelT>>(), std::declval<std::tuple<Extra...>>()));  ///< the built-in task types, then Extra...
  static_assert(std::tuple_size_v<BuiltinTasks<ModelT>> == kTaskCount, "one built-in task type per TaskId");
  static_assert(detail::inTaskIdOrder<BuiltinTasks<ModelT>>(std::make_index_sequence<kTaskCount>{}),
                "built-in task types in TaskId order");
  static_assert(static_cast<int>(sizeof...(Extra)) <= kMaxExtraTasks,
                "more extra task types than WbcConfig::extra_tasks holds (kMaxExtraTasks)");
  static_assert(((Extra::kRowsEq >= 0 && Extra::kRowsIn >= 0 && Extra::kRowsEq + Extra::kRowsIn > 0) && ...),
                "an extra task type declares kRowsEq >= 0, kRowsIn >= 0, not both zero");
  using Bounds = detail::TupleBounds<Tasks>;  ///< row bounds of the whole list

  static constexpr int kLegs = ModelT::kLegs;  ///< legs
  static constexpr int nv = ModelT::nv;  ///< velocity dimension
  static constexpr int nj = ModelT::nj;  ///< joints
  static constexpr int kNZ = nv + 3 * kLegs;  ///< max variables (all feet in stance)
  static constexpr int kNumExtra = static_cast<int>(sizeof...(Extra));  ///< extra (user) task types
  static constexpr int kNumTasks = kTaskCount + kNumExtra;  ///< all task types
  static constexpr int kTaskEqMax = Bounds::kEqMax;  ///< most equality rows of one task
  static constexpr int kTaskInMax = Bounds::kInMax;  ///< most inequality rows of one task
  /// All equality rows of all tasks (the weighted mode's or a single level's bound).
  static constexpr int kLevelEqMax = Bounds::kEqSum;
  /// All inequality rows of all tasks.
  static constexpr int kInTotalMax = Bounds::kInSum;
  using TaskT = Task<kNZ, kTaskEqMax, kTaskInMax>;  ///< storage of any one task's rows
};

}  // namespace quadctl::wbc
