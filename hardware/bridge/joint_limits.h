// The robot's declared joint limits and the check the bridge makes before anything moves:
// every frame's position, velocity and (finite-difference) acceleration must lie within them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "arl.pb.h"

namespace arl::hw {

struct JointLimits {
  std::vector<double> position_min, position_max;  // radians
  std::vector<double> velocity_max;                // rad/s, absolute
  std::vector<double> acceleration_max;            // rad/s^2, absolute
};

// From a RobotInfo frame; throws BridgeError (protocol) if the lists do not match `joints`.
JointLimits limitsFrom(const pb::RobotInfo& info);

// Nothing if the trajectory is within the limits, else the first violation, naming the joint,
// the frame, the time, the value and the limit.
std::optional<std::string> checkTrajectory(const pb::JointTrajectory& trajectory,
                                           const JointLimits& limits);

}  // namespace arl::hw
