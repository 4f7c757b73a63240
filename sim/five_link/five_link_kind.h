// The five-link arm as a registered task (sim/task_kind.h): TaskConfig.five_link.
#pragma once

#include <memory>

#include "sim/task_kind.h"

namespace arl {

std::unique_ptr<TaskKind> makeFiveLinkKind();

}  // namespace arl
