#include "clients/expert/query_scene.h"

#include "services/common/convert.h"
#include "services/wiring/config.h"
#include "sim/task_registry.h"

namespace arl {

QueryScene queryScene(const std::string& task_config,
                      const arl::dds::DisplayTrajectory& trajectory) {
  const pb::TaskConfig config = parseTaskConfig(task_config);
  const TaskKind& kind = taskKind(config);
  return {kind.fieldName(), kind.make(config)->scene(fromWire(trajectory))};
}

}  // namespace arl
