#pragma once
// Umbrella: every planner header (paper Sect. 2).
#include "quadctl/planner/gait.hpp"
#include "quadctl/planner/state.hpp"
#include "quadctl/planner/body_reference.hpp"
#include "quadctl/planner/foothold.hpp"
#include "quadctl/planner/swing.hpp"
#include "quadctl/planner/contact_force.hpp"
#include "quadctl/planner/srb_simulator.hpp"
#include "quadctl/planner/planner.hpp"
