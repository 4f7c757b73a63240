// The grasping task's configuration (idl/arl.proto GraspConfig) -> sim/grasp_task.h options,
// kept apart from config.cc so that the task's knobs and checks live in one place.
#pragma once

#include <cstdint>

#include "arl.pb.h"
#include "sim/grasp_task.h"

namespace arl {

// Throws ConfigError naming the first invalid field of task.grasp.
void validateGraspConfig(const pb::GraspConfig& config);
// The intact hand's options (a configured joint failure is not applied: see graspTaskFor).
GraspOptions graspOptions(const pb::GraspConfig& config);
// The hand an episode runs on: broken from joint_failure.after_episode on.
bool graspJointFailed(const pb::GraspConfig& config, std::uint64_t episode_id);
GraspOptions graspOptionsFor(const pb::GraspConfig& config, std::uint64_t episode_id);

}  // namespace arl
