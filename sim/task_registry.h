// The one place that lists the tasks (docs/ADDING_A_TASK.md): each task folder's TaskKind, keyed
// by its field of TaskConfig's `task` oneof. Everything above sim/ reaches a task through here.
#pragma once

#include <vector>

#include "sim/task_kind.h"

namespace arl {

// Every registered kind, in the order of TaskConfig's fields.
const std::vector<const TaskKind*>& taskKinds();
// The kind of a task config; an empty config is the five-link arm (the default task).
// Throws ConfigError for a field no kind is registered for.
const TaskKind& taskKind(const pb::TaskConfig& config);

}  // namespace arl
