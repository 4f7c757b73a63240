#include "clients/arl/scene_command.h"

#include <fstream>
#include <iostream>
#include <stdexcept>

#include "clients/arl/scene_svg.h"
#include "services/wiring/config.h"

namespace arl {

int runSceneCommand(const std::string& config, const std::vector<std::string>& sets,
                    const std::string& out) {
  const pb::ExperimentConfig cfg = loadConfig(config, sets);
  validateConfig(cfg);
  const std::unique_ptr<Task> task = makeTask(cfg.task());
  // omega = 0 is the DMP's own motion (no learned deviation); a context of zeros, since the
  // figure shows the task, not an episode of it.
  const Rollout r = task->execute(Eigen::VectorXd::Zero(task->parameterDim()),
                                  Eigen::VectorXd::Zero(task->contextDim()), 1);
  const Scene scene = task->scene(r.trajectory);
  std::ofstream file(out);
  if (!file) throw std::runtime_error("cannot write " + out);
  file << sceneSvg(scene, r.outcome, scene.title + " (" + taskName(cfg) + "), omega = 0");
  if (!file.flush()) throw std::runtime_error("cannot write " + out);
  std::cout << "wrote " << out << ": " << scene.title << ", " << scene.frames << " frames, "
            << scene.chains.size() << " chains, " << scene.tracks.size() << " tracks, "
            << scene.markers.size() << " markers, " << scene.objects.size() << " objects\n";
  return 0;
}

}  // namespace arl
