#include "sim/five_link/five_link_task.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/ode_world.h"
#include "sim/planar_arm.h"

namespace arl {

FiveLinkTask::FiveLinkTask(FiveLinkOptions options)
    : options_(std::move(options)),
      dmp_(options_.links, DmpParameters{options_.basis_functions, options_.duration}) {
  const int n = options_.links;
  if (n < 1) throw std::invalid_argument("five_link: links must be >= 1");
  if (!(options_.link_length > 0.0) || !(options_.link_mass > 0.0)) {
    throw std::invalid_argument("five_link: link_length and link_mass must be > 0");
  }
  if (!(options_.kp > 0.0) || !(options_.max_torque > 0.0)) {
    throw std::invalid_argument("five_link: kp and max_torque must be > 0");
  }
  if (!(options_.time_step > 0.0) || !(options_.duration > options_.time_step)) {
    throw std::invalid_argument("five_link: need 0 < time_step < duration");
  }
  if (!(options_.via_time >= 0.0 && options_.via_time <= options_.duration)) {
    throw std::invalid_argument("five_link: via_time must lie within [0, duration]");
  }
  if (options_.start.size() == 0) options_.start = Eigen::VectorXd::Zero(n);
  if (options_.goal.size() == 0) options_.goal = options_.start;
  if (options_.start.size() != n || options_.goal.size() != n) {
    throw std::invalid_argument("five_link: start and goal need " + std::to_string(n) +
                                " joint angles");
  }
}

Eigen::Vector2d FiveLinkTask::endEffector(const Eigen::VectorXd& q) const {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double angle = 0.0;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    angle += q[i];
    p += options_.link_length * Eigen::Vector2d(std::cos(angle), std::sin(angle));
  }
  return p;
}

double FiveLinkTask::reward(const Eigen::Vector2d& end_effector) const {
  return 1000.0 - 100.0 * (end_effector - options_.target).norm();
}

std::optional<double> FiveLinkTask::groundTruth(const Outcome& outcome) const {
  if (outcome.size() != options_.links) {
    throw std::invalid_argument("five_link: an outcome has " + std::to_string(options_.links) +
                                " joint angles, got " + std::to_string(outcome.size()));
  }
  return reward(endEffector(outcome));
}

Rollout FiveLinkTask::execute(const Eigen::VectorXd& omega, const Eigen::VectorXd& context,
                              std::uint64_t /*seed: the simulation is noise-free*/) const {
  if (context.size() != 0) throw std::invalid_argument("five_link: the task takes no context");
  ensureOde();
  const int n = options_.links;
  const double dt = options_.time_step;
  const DmpTrajectory desired = dmp_.integrate(options_.start, options_.goal, omega, dt);
  const int steps = static_cast<int>(desired.position.rows()) - 1;
  const int via_step = static_cast<int>(std::lround(options_.via_time / dt));

  const OdeWorld sim;
  dWorldSetGravity(sim.world(), 0, 0, 0);  // the arm moves in a horizontal plane
  PlanarArm arm(sim, Eigen::VectorXd::Constant(n, options_.link_length), options_.link_mass,
                options_.start, Eigen::Vector2d::Zero(), options_.max_torque);

  Eigen::MatrixXd joint_log(steps + 1, n);
  Eigen::MatrixXd ee_log(steps + 1, 2);
  Rollout out;
  auto sense = [&](int s) {
    joint_log.row(s) = arm.sense().transpose();
    ee_log.row(s) = arm.tip().transpose();
  };
  for (int s = 0; s <= steps; ++s) {
    sense(s);
    if (s == via_step) {
      const Eigen::VectorXd q = joint_log.row(s).transpose();
      out.outcome = q;
      // The kinematics of the measured joint angles, so that the truth is a function of the
      // outcome (it agrees with ODE's body positions to the joints' constraint error).
      out.ground_truth = reward(endEffector(q));
    }
    if (s == steps) break;
    // PD servo on ODE's implicit hinge motor: velocity command q'_d + kp (q_d - q), reached
    // within the torque limit. An explicit torque PD on these light links needs damping gains
    // that are unstable at a 1 ms step; the motor's damping is implicit. The feed-forward is the
    // velocity over the coming step, q'_d(s + 1): the DMP's semi-implicit Euler moves q_d by
    // exactly dt q'_d(s + 1), so the arm then lands on q_d(s + 1) instead of lagging it by
    // dt^2 q''_d per step.
    arm.drive(desired.velocity.row(s + 1).transpose(), desired.position.row(s).transpose(),
              options_.kp);
    dWorldStep(sim.world(), dt);
  }

  out.trajectory.duration = options_.duration;
  const int frames = std::min(kDisplayFrames, steps + 1);
  out.trajectory.joint_angles.resize(frames, n);
  out.trajectory.end_effector.resize(frames, 2);
  for (int f = 0; f < frames; ++f) {
    const int s = static_cast<int>(std::lround(static_cast<double>(f) * steps / (frames - 1)));
    out.trajectory.joint_angles.row(f) = joint_log.row(s);
    out.trajectory.end_effector.row(f) = ee_log.row(s);
  }
  if (!out.outcome.allFinite()) {
    throw std::runtime_error("five_link: the simulation diverged (non-finite joint angles)");
  }
  return out;
}

}  // namespace arl
