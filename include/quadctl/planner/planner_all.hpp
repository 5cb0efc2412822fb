#pragma once
// Umbrella: the real-time planner (paper Sect. 2). Not srb_simulator.hpp,
// the tests' and benchmarks' plant: include it directly.
#include "quadctl/planner/gait.hpp"
#include "quadctl/planner/state.hpp"
#include "quadctl/planner/body_reference.hpp"
#include "quadctl/planner/foothold.hpp"
#include "quadctl/planner/swing.hpp"
#include "quadctl/planner/contact_force.hpp"
#include "quadctl/planner/planner.hpp"
