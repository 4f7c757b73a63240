#include "sim/task_registry.h"

#include <memory>

#include "sim/five_link/five_link_kind.h"
#include "sim/grasp/grasp_kind.h"
#include "sim/throw/throw_kind.h"
#include "sim/via_point/via_point_kind.h"

namespace arl {
namespace {

// Listed, not self-registered: a static library drops a kind no one names, silently.
std::vector<std::unique_ptr<TaskKind>> makeKinds() {
  std::vector<std::unique_ptr<TaskKind>> kinds;
  kinds.push_back(makeFiveLinkKind());
  kinds.push_back(makeViaPointKind());
  kinds.push_back(makeGraspKind());
  kinds.push_back(makeThrowKind());
  return kinds;
}

}  // namespace

const std::vector<const TaskKind*>& taskKinds() {
  static const std::vector<std::unique_ptr<TaskKind>> owned = makeKinds();
  static const std::vector<const TaskKind*> kinds = [] {
    std::vector<const TaskKind*> v;
    for (const auto& k : owned) v.push_back(k.get());
    return v;
  }();
  return kinds;
}

const TaskKind& taskKind(const pb::TaskConfig& config) {
  const pb::TaskConfig::TaskCase field = config.task_case() == pb::TaskConfig::TASK_NOT_SET
                                             ? pb::TaskConfig::kFiveLink
                                             : config.task_case();
  for (const TaskKind* k : taskKinds()) {
    if (k->field() == field) return *k;
  }
  throw ConfigError("config field 'task' names a task no kind is registered for (field " +
                    std::to_string(static_cast<int>(field)) + "; sim/task_registry.cc)");
}

}  // namespace arl
