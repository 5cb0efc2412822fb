// The one compiled copy of the A1-shaped control stack for the tests.
#include "quadctl/control/instantiate.hpp"

QUADCTL_INSTANTIATE_CONTROL_STACK(4, 3)
