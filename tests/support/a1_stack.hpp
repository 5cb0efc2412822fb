#pragma once
// The A1-shaped control stack (Model<4, 3>) is compiled once, in
// a1_stack.cpp of the test support library; test files include this header
// instead of compiling their own copy (see quadctl/control/instantiate.hpp).
#include "quadctl/control/instantiate.hpp"

QUADCTL_EXTERN_CONTROL_STACK(4, 3)
