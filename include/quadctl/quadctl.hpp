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

/// \file
/// The whole real-time core in one include; conventions in docs/api.md.

/// \namespace quadctl
/// Spatial algebra, the robot model and the rigid-body algorithms (layers
/// math, spatial, model, dynamics, io): Featherstone's algorithms on a tree
/// known at compile time; q and v as in model/model.hpp (world-frame base
/// velocity).
/// \namespace quadctl::qp
/// The dense, fixed-size, heap-free dual active-set QP solver
/// (Goldfarb-Idnani) used by the planner and the whole-body controller.
/// \namespace quadctl::estimation
/// The floating-base state a robot does not measure (pose and world
/// velocities) from the IMU, the encoders and contact estimates.
/// \namespace quadctl::planner
/// The motion planner of the paper's Sect. 2: gait, body reference,
/// footholds, swing trajectories and the single-rigid-body force QP.
/// \namespace quadctl::planner::gaits
/// Gait presets (Gait<Legs>: period, duty factor, lift-off phases) for any
/// even leg count: stand, wave (static walk), the alternating-group trots,
/// tripod.
/// \namespace quadctl::wbc
/// The whole-body controller of the paper's Sect. 3: tasks on
/// z = [vdot; lambda], the strict hierarchy or one weighted QP.
/// \namespace quadctl::wbc::builtin
/// The paper's nine tasks as task types (eqs. 35-47), in TaskId order.
/// \namespace quadctl::control
/// One control tick (Controller), its configuration, the joint command,
/// safety, start-up and the sensors-to-motors Pipeline.
/// \namespace quadctl::robot
/// The boundary records between a robot SDK (or a simulator) and quadctl:
/// LowState in, LowCommand out.
