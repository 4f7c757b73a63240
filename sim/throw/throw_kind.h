// The throwing task as a registered task (sim/task_kind.h): TaskConfig.throwing.
#pragma once

#include <memory>

#include "sim/task_kind.h"

namespace arl {

std::unique_ptr<TaskKind> makeThrowKind();

}  // namespace arl
