// quadctl_sim's compiled copy of the A1-shaped control stack (its own
// translation unit so that it compiles in parallel with quadctl_sim.cpp).
#include "quadctl/control/instantiate.hpp"

QUADCTL_INSTANTIATE_CONTROL_STACK(4, 3)
