#include "hardware/bridge/desired_trajectory.h"

#include <algorithm>
#include <stdexcept>

#include "services/common/config.h"
#include "services/common/grasp_config.h"
#include "sim/dmp.h"
#include "sim/five_link_task.h"
#include "sim/grasp_task.h"

namespace arl::hw {

pb::JointTrajectory desiredTrajectory(const pb::TaskConfig& config, const Eigen::VectorXd& omega) {
  pb::JointTrajectory t;
  if (config.has_grasp()) {
    const GraspTask task(graspOptions(config.grasp()));
    const Eigen::VectorXd target = task.jointTargets(omega);
    // GraspTask's timeline: targets ramp (smoothstep) over 0.4 s, then hold to the end, 2.6 s.
    const double dt = task.options().time_step;
    const double ramp = 0.4;
    const double end = 0.6 + 0.5 + 2.0 * task.options().shake_duration + 0.5;
    const int frames = static_cast<int>(end / dt) + 1;
    t.set_joints(9);
    t.set_time_step(dt);
    for (int f = 0; f < frames; ++f) {
      const double x = std::clamp(f * dt / ramp, 0.0, 1.0);
      const double s = x * x * (3.0 - 2.0 * x), ds = 6.0 * x * (1.0 - x) / ramp;
      for (int j = 0; j < 9; ++j) {
        t.add_positions(s * target[j]);
        t.add_velocities(ds * target[j]);
      }
    }
    return t;
  }
  if (config.has_via_point()) {
    throw std::invalid_argument("the via-point task moves a point, not a robot's joints");
  }
  const std::unique_ptr<Task> made = makeTask(config);
  const auto* arm = dynamic_cast<const FiveLinkTask*>(made.get());
  if (!arm) throw std::invalid_argument("no joint trajectory for task " + made->name());
  const FiveLinkOptions& o = arm->options();
  if (omega.size() != arm->parameterDim()) {
    throw std::invalid_argument("five_link: omega has " + std::to_string(omega.size()) +
                                " values, the task " + std::to_string(arm->parameterDim()));
  }
  const Dmp dmp(o.links, DmpParameters{o.basis_functions, o.duration});
  const DmpTrajectory d = dmp.integrate(o.start, o.goal, omega, o.time_step);
  t.set_joints(static_cast<std::uint32_t>(o.links));
  t.set_time_step(o.time_step);
  for (Eigen::Index f = 0; f < d.position.rows(); ++f) {
    for (int j = 0; j < o.links; ++j) {
      t.add_positions(d.position(f, j));
      t.add_velocities(d.velocity(f, j));
    }
  }
  return t;
}

}  // namespace arl::hw
