// TaskConfig.via_point (sim/via_point/via_point.proto) -> ViaPointTask: its checks and its name.
// It moves a point, not a robot's joints: no hardware trajectory (TaskKind's default refuses).
#include "sim/via_point/via_point_kind.h"

#include "sim/via_point/via_point_task.h"

namespace arl {
namespace {

class ViaPointKind final : public TaskKind {
 public:
  pb::TaskConfig::TaskCase field() const override { return pb::TaskConfig::kViaPoint; }
  std::string fieldName() const override { return "via_point"; }

  void validate(const pb::ExperimentConfig& c) const override {
    const auto& v = c.task().via_point();
    requireField(v.via_points() == 1 || v.via_points() == 2 || v.points_size() > 0,
                 "task.via_point.via_points", "must be 1 or 2 unless points are given");
    requireField(v.points_size() % 2 == 0, "task.via_point.points", "needs x y pairs");
    requireField(v.points_size() / 2 == v.times_size(), "task.via_point.times",
                 "needs one time per via point");
    requireField(v.basis_functions() >= 2, "task.via_point.basis_functions", "must be >= 2");
    requireField(v.time_step() > 0.0 && v.time_step() < v.duration(), "task.via_point.time_step",
                 "must be > 0 and below duration");
  }

  std::unique_ptr<Task> make(const pb::TaskConfig& c) const override {
    const auto& v = c.via_point();
    ViaPointOptions o;
    o.count = static_cast<int>(v.via_points());
    for (int i = 0; i + 1 < v.points_size(); i += 2) {
      o.points.emplace_back(v.points(i), v.points(i + 1));
    }
    o.times.assign(v.times().begin(), v.times().end());
    o.duration = v.duration();
    o.time_step = v.time_step();
    o.basis_functions = static_cast<int>(v.basis_functions());
    o.outcome =
        v.outcome() == pb::VIA_POSITION ? ViaPointOutcome::kPosition : ViaPointOutcome::kDistance;
    return std::make_unique<ViaPointTask>(o);
  }

  std::string name(const pb::TaskConfig& c) const override {
    const auto& v = c.via_point();
    const int k = v.points_size() > 0 ? v.points_size() / 2 : static_cast<int>(v.via_points());
    return "via_point_" + std::to_string(k) +
           (v.outcome() == pb::VIA_POSITION ? "_position" : "_distance");
  }

  pb::JointTrajectory desiredTrajectory(const pb::TaskConfig&,
                                        const Eigen::VectorXd&) const override {
    throw std::invalid_argument("the via-point task moves a point, not a robot's joints");
  }
};

}  // namespace

std::unique_ptr<TaskKind> makeViaPointKind() { return std::make_unique<ViaPointKind>(); }

}  // namespace arl
