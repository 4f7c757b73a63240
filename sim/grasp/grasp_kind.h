// The grasping task as a registered task (sim/task_kind.h): TaskConfig.grasp.
#pragma once

#include <memory>

#include "sim/task_kind.h"

namespace arl {

std::unique_ptr<TaskKind> makeGraspKind();

}  // namespace arl
