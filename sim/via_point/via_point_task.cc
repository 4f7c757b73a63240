#include "sim/via_point/via_point_task.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace arl {

ViaPointTask::ViaPointTask(ViaPointOptions options)
    : options_(std::move(options)),
      dmp_(2, DmpParameters{options_.basis_functions, options_.duration}) {
  if (options_.points.empty()) {
    if (options_.count == 1) {
      options_.points = {{0.5, 0.5}};
      options_.times = {0.5};
    } else if (options_.count == 2) {
      options_.points = {{0.3, 0.4}, {0.7, -0.3}};
      options_.times = {0.3, 0.7};
    } else {
      throw std::invalid_argument("via_point: give the points for " +
                                  std::to_string(options_.count) + " via points");
    }
  }
  if (options_.times.size() != options_.points.size()) {
    throw std::invalid_argument("via_point: " + std::to_string(options_.points.size()) +
                                " via points but " + std::to_string(options_.times.size()) +
                                " times");
  }
  for (double t : options_.times) {
    if (!(t >= 0.0 && t <= options_.duration)) {
      throw std::invalid_argument("via_point: via time " + std::to_string(t) +
                                  " lies outside [0, duration]");
    }
  }
  if (!(options_.time_step > 0.0)) throw std::invalid_argument("via_point: time_step must be > 0");
}

int ViaPointTask::outcomeDim() const {
  const int k = static_cast<int>(options_.points.size());
  return options_.outcome == ViaPointOutcome::kDistance ? k : 2 * k;
}

std::optional<double> ViaPointTask::groundTruth(const Outcome& outcome) const {
  if (outcome.size() != outcomeDim()) {
    throw std::invalid_argument("via_point: an outcome has " + std::to_string(outcomeDim()) +
                                " values, got " + std::to_string(outcome.size()));
  }
  double reward = 1000.0;
  for (std::size_t k = 0; k < options_.points.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    const double distance = options_.outcome == ViaPointOutcome::kDistance
                                ? outcome[i]
                                : (outcome.segment<2>(2 * i) - options_.points[k]).norm();
    reward -= 100.0 * distance;
  }
  return reward;
}

Rollout ViaPointTask::execute(const Eigen::VectorXd& omega, const Eigen::VectorXd& context,
                              std::uint64_t /*seed: deterministic*/) const {
  if (context.size() != 0) throw std::invalid_argument("via_point: the task takes no context");
  const DmpTrajectory path =
      dmp_.integrate(options_.start, options_.goal, omega, options_.time_step);
  const int steps = static_cast<int>(path.position.rows()) - 1;
  Rollout out;
  out.outcome.resize(outcomeDim());
  for (std::size_t k = 0; k < options_.points.size(); ++k) {
    const int s = static_cast<int>(std::lround(options_.times[k] / options_.time_step));
    const Eigen::Vector2d p = path.position.row(std::min(s, steps)).transpose();
    const double distance = (p - options_.points[k]).norm();
    const auto i = static_cast<Eigen::Index>(k);
    if (options_.outcome == ViaPointOutcome::kDistance) {
      out.outcome[i] = distance;
    } else {
      out.outcome.segment<2>(2 * i) = p;
    }
  }
  out.ground_truth = *groundTruth(out.outcome);
  out.trajectory.duration = options_.duration;
  const int frames = std::min(kDisplayFrames, steps + 1);
  out.trajectory.joint_angles.resize(frames, 2);
  for (int f = 0; f < frames; ++f) {
    const int s = static_cast<int>(std::lround(static_cast<double>(f) * steps / (frames - 1)));
    out.trajectory.joint_angles.row(f) = path.position.row(s);
  }
  out.trajectory.end_effector = out.trajectory.joint_angles;
  return out;
}

}  // namespace arl
