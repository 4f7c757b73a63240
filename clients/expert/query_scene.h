// The scene of a query (sim/scene.h), resolved from its task config through the task registry:
// what every rating client draws, with no task code of its own.
#pragma once

#include <string>

#include "arl.h"
#include "sim/scene.h"

namespace arl {

struct QueryScene {
  std::string kind;  // the registry's name of the task's kind ("grasp"): TaskConfig's oneof field
  Scene scene;
};

// The task of `task_config` (RewardQuery.task_config's text, parsed once) asked for the scene of
// the query's display trajectory. Throws for a config no registered task reads or a trajectory
// the task cannot draw; a client then shows its generic view.
QueryScene queryScene(const std::string& task_config,
                      const arl::dds::DisplayTrajectory& trajectory);

}  // namespace arl
