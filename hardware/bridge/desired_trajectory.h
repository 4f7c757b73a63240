// omega -> the joint trajectory a robot is asked to follow, for the tasks that have joints:
// the five-link arm (its DMP, integrated exactly as FiveLinkTask does) and the grasping hand
// (the nine finger targets, ramped from the open hand as GraspTask does). A via-point task
// moves a point, not a robot, and is refused.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "arl.pb.h"

namespace arl::hw {

// Throws std::invalid_argument for a task without joints or an omega of the wrong size.
pb::JointTrajectory desiredTrajectory(const pb::TaskConfig& task, const Eigen::VectorXd& omega);

}  // namespace arl::hw
