// TaskConfig.grasp (sim/grasp/grasp.proto) -> GraspTask: its checks and name, the hand that
// breaks mid-run (Fig. 10), the hand-coded expert of expert.hand_coded_total_force, the joint
// targets a real hand follows, and the label files of its report (Fig. 10, 11).
#include "sim/grasp/grasp_kind.h"

#include <algorithm>

#include "sim/grasp/grasp_config.h"
#include "sim/grasp/grasp_report.h"
#include "sim/grasp/grasp_task.h"

namespace arl {
namespace {

constexpr const char* kLabels = "labels";  // labels-K.csv, per seed

class GraspKind final : public TaskKind {
 public:
  pb::TaskConfig::TaskCase field() const override { return pb::TaskConfig::kGrasp; }
  std::string fieldName() const override { return "grasp"; }

  void validate(const pb::ExperimentConfig& c) const override {
    validateGraspConfig(c.task().grasp());
  }

  std::unique_ptr<Task> make(const pb::TaskConfig& c) const override {
    return std::make_unique<GraspTask>(graspOptions(c.grasp()));
  }

  std::string name(const pb::TaskConfig& c) const override {
    return c.grasp().object() == pb::GRASP_PESTLE ? "grasp_pestle" : "grasp_box";
  }

  std::optional<std::uint64_t> changesAtEpisode(const pb::TaskConfig& c) const override {
    if (!c.grasp().has_joint_failure()) return std::nullopt;
    return c.grasp().joint_failure().after_episode();
  }

  std::unique_ptr<Task> makeForEpisode(const pb::TaskConfig& c,
                                       std::uint64_t episode_id) const override {
    return std::make_unique<GraspTask>(graspOptionsFor(c.grasp(), episode_id));
  }

  void checkOverDds(const pb::TaskConfig& c) const override { refuseJointFailureOverDds(c); }

  std::function<double(const Outcome&)> handCodedReward(
      const pb::ExperimentConfig& c) const override {
    if (!c.expert().has_hand_coded_total_force()) return {};
    const double force = c.expert().hand_coded_total_force();
    return [force](const Outcome& o) { return handCodedGraspReward(o, force); };
  }

  pb::JointTrajectory desiredTrajectory(const pb::TaskConfig& c,
                                        const Eigen::VectorXd& omega) const override {
    const GraspTask task(graspOptions(c.grasp()));
    const Eigen::VectorXd target = task.jointTargets(omega);
    // GraspTask's timeline: targets ramp (smoothstep) over 0.4 s, then hold to the end, 2.6 s.
    const double dt = task.options().time_step;
    const double ramp = 0.4;
    const double end = 0.6 + 0.5 + 2.0 * task.options().shake_duration + 0.5;
    const int frames = static_cast<int>(end / dt) + 1;
    DmpTrajectory d;
    d.time_step = dt;
    d.position.resize(frames, target.size());
    d.velocity.resize(frames, target.size());
    for (int f = 0; f < frames; ++f) {
      const double x = std::clamp(f * dt / ramp, 0.0, 1.0);
      const double s = x * x * (3.0 - 2.0 * x), ds = 6.0 * x * (1.0 - x) / ramp;
      d.position.row(f) = s * target.transpose();
      d.velocity.row(f) = ds * target.transpose();
    }
    return jointTrajectory(d);
  }

  bool gradesEveryRollout() const override { return true; }
  std::vector<std::string> perSeedPrefixes() const override { return {kLabels}; }

  std::vector<ReportFile> reportFiles(const pb::ExperimentConfig& c,
                                      const std::vector<SeedRollouts>& runs) const override {
    const int per_iteration = static_cast<int>(c.policy_search().rollouts_per_iteration());
    std::vector<ReportFile> files;
    for (const SeedRollouts& r : runs) {
      files.push_back({std::string(kLabels) + "-" + std::to_string(r.seed) + ".csv",
                       labelsCsv(r, per_iteration)});
    }
    files.push_back({"grasp.json", graspSummary(runs, per_iteration).dump(2) + "\n"});
    return files;
  }
};

}  // namespace

std::unique_ptr<TaskKind> makeGraspKind() { return std::make_unique<GraspKind>(); }

}  // namespace arl
