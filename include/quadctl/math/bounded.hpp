#pragma once
// Bounded-size Eigen types: run-time dimensions up to a compile-time maximum.
// Storage is inline (MaxRows x MaxCols doubles), so resizing within the bound
// never touches the heap; Eigen asserts if a size exceeds the bound.
#include <Eigen/Core>

namespace quadctl {

/// Dynamic-size matrix with at most MaxRows x MaxCols entries, stored inline.
template <int MaxRows, int MaxCols>
using BoundedMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,  // no heap
                                    MaxRows, MaxCols>;
/// Dynamic-size column vector with at most MaxRows entries, stored inline.
template <int MaxRows>
using BoundedVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, MaxRows, 1>;  // no heap

}  // namespace quadctl
