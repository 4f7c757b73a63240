// The via-point tasks as a registered task (sim/task_kind.h): TaskConfig.via_point.
#pragma once

#include <memory>

#include "sim/task_kind.h"

namespace arl {

std::unique_ptr<TaskKind> makeViaPointKind();

}  // namespace arl
