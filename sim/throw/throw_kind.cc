// TaskConfig.throwing (sim/throw/throw.proto) -> ThrowTask: its checks, its name and the joint
// trajectory a real arm follows (the DMP's desired joint angles; the release is the gripper's).
#include "sim/throw/throw_kind.h"

#include "sim/throw/throw_task.h"

namespace arl {
namespace {

ThrowOptions throwOptions(const pb::ThrowConfig& t) {
  ThrowOptions o;
  o.links = static_cast<int>(t.links());
  o.link_lengths = toVector(t.link_lengths());
  o.link_mass = t.link_mass();
  o.base_height = t.base_height();
  o.start = toVector(t.start());
  o.goal = toVector(t.goal());
  o.duration = t.duration();
  o.time_step = t.time_step();
  o.basis_functions = static_cast<int>(t.basis_functions());
  o.kp = t.kp();
  o.max_torque = t.max_torque();
  o.ball_mass = t.ball_mass();
  o.ball_radius = t.ball_radius();
  o.basket_distance = t.basket_distance();
  o.release_min = t.release_min();
  o.release_max = t.release_max();
  o.max_flight = t.max_flight();
  o.contextual = t.contextual();
  o.context_min = t.context_min();
  o.context_max = t.context_max();
  return o;
}

class ThrowKind final : public TaskKind {
 public:
  pb::TaskConfig::TaskCase field() const override { return pb::TaskConfig::kThrowing; }
  std::string fieldName() const override { return "throwing"; }

  void validate(const pb::ExperimentConfig& c) const override {
    const auto& t = c.task().throwing();
    const std::string f = "task.throwing.";
    requireField(t.links() == 2 || t.links() == 3, f + "links", "must be 2 or 3");
    requireField(t.link_lengths_size() == 0 || t.link_lengths_size() == static_cast<int>(t.links()),
                 f + "link_lengths", "needs one length per link");
    for (double l : t.link_lengths()) requireField(l > 0.0, f + "link_lengths", "must be > 0");
    requireField(t.start_size() == 0 || t.start_size() == static_cast<int>(t.links()), f + "start",
                 "needs one angle per link");
    requireField(t.goal_size() == 0 || t.goal_size() == static_cast<int>(t.links()), f + "goal",
                 "needs one angle per link");
    requireField(t.link_mass() > 0.0, f + "link_mass", "must be > 0");
    requireField(t.ball_mass() > 0.0, f + "ball_mass", "must be > 0");
    requireField(t.ball_radius() > 0.0, f + "ball_radius", "must be > 0");
    requireField(t.kp() > 0.0, f + "kp", "must be > 0");
    requireField(t.max_torque() > 0.0, f + "max_torque", "must be > 0");
    requireField(t.time_step() > 0.0 && t.time_step() < t.duration(), f + "time_step",
                 "must be > 0 and below duration");
    requireField(t.basis_functions() >= 2, f + "basis_functions", "must be >= 2");
    requireField(t.release_min() >= 0.0 && t.release_min() < t.release_max() &&
                     t.release_max() <= t.duration(),
                 f + "release_min", "and release_max must satisfy 0 <= min < max <= duration");
    requireField(t.max_flight() > 0.0, f + "max_flight", "must be > 0");
    requireField(t.context_min() <= t.context_max(), f + "context_min",
                 "must not exceed context_max");
  }

  std::unique_ptr<Task> make(const pb::TaskConfig& c) const override {
    return std::make_unique<ThrowTask>(throwOptions(c.throwing()));
  }

  std::string name(const pb::TaskConfig& c) const override {
    return c.throwing().contextual() ? "throw_contextual" : "throw";
  }

  pb::JointTrajectory desiredTrajectory(const pb::TaskConfig& c,
                                        const Eigen::VectorXd& omega) const override {
    const ThrowTask task(throwOptions(c.throwing()));
    if (omega.size() != task.parameterDim()) {
      throw std::invalid_argument("throw: omega has " + std::to_string(omega.size()) +
                                  " values, the task " + std::to_string(task.parameterDim()));
    }
    return jointTrajectory(task.desiredJoints(omega));
  }
};

}  // namespace

std::unique_ptr<TaskKind> makeThrowKind() { return std::make_unique<ThrowKind>(); }

}  // namespace arl
