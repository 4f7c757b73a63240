// The grasping task's configuration (sim/grasp/grasp.proto GraspConfig) -> GraspTask options, and
// the hand an episode runs on when a joint fails mid-run (Fig. 10).
#pragma once

#include <cstdint>

#include "arl.pb.h"
#include "sim/grasp/grasp_task.h"

namespace arl {

// Throws ConfigError naming the first invalid field of task.grasp.
void validateGraspConfig(const pb::GraspConfig& config);
// The intact hand's options (a configured joint failure is not applied: see graspTaskFor).
GraspOptions graspOptions(const pb::GraspConfig& config);
// The hand an episode runs on: broken from joint_failure.after_episode on.
bool graspJointFailed(const pb::GraspConfig& config, std::uint64_t episode_id);
GraspOptions graspOptionsFor(const pb::GraspConfig& config, std::uint64_t episode_id);
// A joint failure is applied by `arl experiment` only: over DDS the rollout workers and the
// programmed expert (who re-runs a grasp to grade it) build the task from its config, the intact
// hand, so the run would silently learn on an unbroken hand. Throws ConfigError for such a task.
void refuseJointFailureOverDds(const pb::TaskConfig& task);

}  // namespace arl
