#include "clients/expert/query_scene.h"

#include "services/common/convert.h"
#include "services/wiring/config.h"
#include "sim/task_registry.h"

namespace arl {

Scene queryScene(const std::string& task_config, const arl::dds::DisplayTrajectory& trajectory) {
  return makeTask(parseTaskConfig(task_config))->scene(fromWire(trajectory));
}

std::string querySceneKind(const std::string& task_config) {
  return taskKind(parseTaskConfig(task_config)).fieldName();
}

}  // namespace arl
