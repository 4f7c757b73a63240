// TaskConfig.five_link (sim/five_link/five_link.proto) -> FiveLinkTask: its checks, its name and
// the joint trajectory a robot follows (the DMP's desired joint angles, DESIGN §5).
#include "sim/five_link/five_link_kind.h"

#include "sim/five_link/five_link_task.h"

namespace arl {
namespace {

FiveLinkOptions fiveLinkOptions(const pb::FiveLinkConfig& f) {
  FiveLinkOptions o;
  o.links = static_cast<int>(f.links());
  o.link_length = f.link_length();
  o.link_mass = f.link_mass();
  if (f.target_size() == 2) o.target = Eigen::Vector2d(f.target(0), f.target(1));
  o.via_time = f.via_time();
  o.duration = f.duration();
  o.time_step = f.time_step();
  o.basis_functions = static_cast<int>(f.basis_functions());
  o.kp = f.kp();
  o.max_torque = f.max_torque();
  o.start = toVector(f.start());
  o.goal = toVector(f.goal());
  return o;
}

class FiveLinkKind final : public TaskKind {
 public:
  pb::TaskConfig::TaskCase field() const override { return pb::TaskConfig::kFiveLink; }
  std::string fieldName() const override { return "five_link"; }

  void validate(const pb::ExperimentConfig& c) const override {
    const auto& f = c.task().five_link();
    requireField(f.links() >= 1, "task.five_link.links", "must be >= 1");
    requireField(f.link_length() > 0.0, "task.five_link.link_length", "must be > 0");
    requireField(f.link_mass() > 0.0, "task.five_link.link_mass", "must be > 0");
    requireField(f.kp() > 0.0, "task.five_link.kp", "must be > 0");
    requireField(f.max_torque() > 0.0, "task.five_link.max_torque", "must be > 0");
    requireField(f.target_size() == 0 || f.target_size() == 2, "task.five_link.target",
                 "needs exactly 2 values (x, y)");
    requireField(f.start_size() == 0 || f.start_size() == static_cast<int>(f.links()),
                 "task.five_link.start", "needs one angle per link");
    requireField(f.goal_size() == 0 || f.goal_size() == static_cast<int>(f.links()),
                 "task.five_link.goal", "needs one angle per link");
    requireField(f.time_step() > 0.0 && f.time_step() < f.duration(), "task.five_link.time_step",
                 "must be > 0 and below duration");
    requireField(f.via_time() >= 0.0 && f.via_time() <= f.duration(), "task.five_link.via_time",
                 "must lie within [0, duration]");
    requireField(f.basis_functions() >= 2, "task.five_link.basis_functions", "must be >= 2");
  }

  std::unique_ptr<Task> make(const pb::TaskConfig& c) const override {
    return std::make_unique<FiveLinkTask>(fiveLinkOptions(c.five_link()));
  }

  std::string name(const pb::TaskConfig&) const override { return "five_link"; }

  pb::JointTrajectory desiredTrajectory(const pb::TaskConfig& c,
                                        const Eigen::VectorXd& omega) const override {
    const FiveLinkTask arm(fiveLinkOptions(c.five_link()));
    const FiveLinkOptions& o = arm.options();
    if (omega.size() != arm.parameterDim()) {
      throw std::invalid_argument("five_link: omega has " + std::to_string(omega.size()) +
                                  " values, the task " + std::to_string(arm.parameterDim()));
    }
    const Dmp dmp(o.links, DmpParameters{o.basis_functions, o.duration});
    return jointTrajectory(dmp.integrate(o.start, o.goal, omega, o.time_step));
  }
};

}  // namespace

std::unique_ptr<TaskKind> makeFiveLinkKind() { return std::make_unique<FiveLinkKind>(); }

}  // namespace arl
