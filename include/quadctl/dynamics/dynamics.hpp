#pragma once
// All rigid-body algorithms.
#include "quadctl/dynamics/all_terms.hpp"
#include "quadctl/dynamics/center_of_mass.hpp"
#include "quadctl/dynamics/crba.hpp"
#include "quadctl/dynamics/forward_dynamics.hpp"
#include "quadctl/dynamics/jacobians.hpp"
#include "quadctl/dynamics/kinematics.hpp"
#include "quadctl/dynamics/rnea.hpp"
