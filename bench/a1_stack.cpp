// The benchmarks' one compiled copy of the A1-shaped control stack, built
// with the benchmark flags (-O3, QUADCTL_BENCH_ARCH) like the code that calls it.
#include "quadctl/control/instantiate.hpp"

QUADCTL_INSTANTIATE_CONTROL_STACK(4, 3)
