#pragma once
// quadctl: the whole real-time core (everything but the URDF loader, which
// lives in quadctl/io/urdf.hpp and needs urdfdom).
#include "quadctl/math/bounded.hpp"
#include "quadctl/spatial/inertia.hpp"
#include "quadctl/spatial/motion.hpp"
#include "quadctl/spatial/se3.hpp"
#include "quadctl/spatial/so3.hpp"
#include "quadctl/model/configuration.hpp"
#include "quadctl/model/data.hpp"
#include "quadctl/model/model.hpp"
#include "quadctl/dynamics/dynamics.hpp"
#include "quadctl/qp/qp.hpp"
#include "quadctl/estimation/kinematic_inertial_estimator.hpp"
#include "quadctl/planner/planner_all.hpp"
#include "quadctl/wbc/whole_body_controller.hpp"
#include "quadctl/control/controller.hpp"
