// The defaults of a TaskKind (sim/task_kind.h): a task that does not change mid-run, has no
// hand-coded expert, moves no robot's joints and adds no files of its own to a report.
#include "sim/task_kind.h"

namespace arl {

void requireField(bool ok, const std::string& field, const std::string& why) {
  if (!ok) throw ConfigError("config field '" + field + "' " + why);
}

std::optional<std::uint64_t> TaskKind::changesAtEpisode(const pb::TaskConfig&) const {
  return std::nullopt;
}

std::unique_ptr<Task> TaskKind::makeForEpisode(const pb::TaskConfig& config, std::uint64_t) const {
  return make(config);
}

void TaskKind::checkOverDds(const pb::TaskConfig&) const {}

std::function<double(const Outcome&)> TaskKind::handCodedReward(const pb::ExperimentConfig&) const {
  return {};
}

pb::JointTrajectory TaskKind::desiredTrajectory(const pb::TaskConfig& config,
                                                const Eigen::VectorXd&) const {
  throw std::invalid_argument("no joint trajectory for task " + name(config) +
                              ": it moves no robot's joints");
}

std::vector<ReportFile> TaskKind::reportFiles(const pb::ExperimentConfig&,
                                              const std::vector<SeedRollouts>&) const {
  return {};
}

Eigen::VectorXd toVector(const google::protobuf::RepeatedField<double>& values) {
  Eigen::VectorXd v(values.size());
  for (int i = 0; i < values.size(); ++i) v[i] = values.Get(i);
  return v;
}

pb::JointTrajectory jointTrajectory(const DmpTrajectory& desired) {
  pb::JointTrajectory t;
  t.set_joints(static_cast<std::uint32_t>(desired.position.cols()));
  t.set_time_step(desired.time_step);
  for (Eigen::Index f = 0; f < desired.position.rows(); ++f) {
    for (Eigen::Index j = 0; j < desired.position.cols(); ++j) {
      t.add_positions(desired.position(f, j));
      t.add_velocities(desired.velocity(f, j));
    }
  }
  return t;
}

}  // namespace arl
