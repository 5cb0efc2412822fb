#pragma once
// quadctl::qp -- fixed-size, heap-free dense convex QP solver (Goldfarb-Idnani).
#include "quadctl/qp/status.hpp"
#include "quadctl/qp/settings.hpp"
#include "quadctl/qp/problem.hpp"
#include "quadctl/qp/result.hpp"
#include "quadctl/qp/dense_solver.hpp"
#include "quadctl/qp/warm_start.hpp"
