// What a task folder registers (sim/task_registry.h): everything the rest of the house needs to
// know about one kind of task, keyed by its field of TaskConfig's `task` oneof (idl/arl.proto).
// The config loader, the report writer, the services, the clients and the hardware bridge reach
// a task only through this interface, so a new task is one folder and one registry line
// (docs/ADDING_A_TASK.md).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "arl.pb.h"
#include "services/experiment/experiment.h"
#include "sim/dmp.h"
#include "sim/task.h"

namespace arl {

// A configuration a user can fix: the message names the field (and file, line) at fault.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws ConfigError "config field '<field>' <why>" unless ok.
void requireField(bool ok, const std::string& field, const std::string& why);

// One seed's run as a task's own report files see it (sim/task_kind.h, TaskKind::reportFiles).
struct SeedRollouts {
  std::uint64_t seed = 0;
  const ExperimentResult* result = nullptr;
  const std::vector<double>* rollout_ground_truth = nullptr;  // every rollout, in episode order
};

// A file of an experiment directory that a task adds (grasp labels): its name and its text.
struct ReportFile {
  std::string name;
  std::string text;
};

class TaskKind {
 public:
  virtual ~TaskKind() = default;

  // The field of TaskConfig's oneof this kind reads, and its name there ("five_link").
  virtual pb::TaskConfig::TaskCase field() const = 0;
  virtual std::string fieldName() const = 0;

  // Throws ConfigError naming the first invalid field of the task's config, or of the
  // experiment's fields that only make sense for some tasks (see handCodedReward).
  virtual void validate(const pb::ExperimentConfig& config) const = 0;
  virtual std::unique_ptr<Task> make(const pb::TaskConfig& config) const = 0;
  // The name reports and the summary use ("via_point_2_distance", "grasp_box").
  virtual std::string name(const pb::TaskConfig& config) const = 0;

  // A task that changes during a run (a joint that fails): the first episode that runs on the
  // changed task, which makeForEpisode builds. Such a run is in process only (checkOverDds).
  virtual std::optional<std::uint64_t> changesAtEpisode(const pb::TaskConfig& config) const;
  virtual std::unique_ptr<Task> makeForEpisode(const pb::TaskConfig& config,
                                               std::uint64_t episode_id) const;
  // Throws ConfigError when the configured task cannot run over DDS.
  virtual void checkOverDds(const pb::TaskConfig& config) const;

  // The programmed expert's reward when the config asks for a hand-coded one in place of the
  // ground truth (expert.hand_coded_total_force for grasping); empty when it does not.
  virtual std::function<double(const Outcome&)> handCodedReward(
      const pb::ExperimentConfig& config) const;

  // The joint trajectory a robot follows for omega (hardware/bridge): positions and velocities
  // at every time step. Throws std::invalid_argument for a task that moves no robot's joints.
  virtual pb::JointTrajectory desiredTrajectory(const pb::TaskConfig& config,
                                                const Eigen::VectorXd& omega) const;

  // Whether the report needs the grade of every rollout (SeedRollouts::rollout_ground_truth):
  // the DDS runner then grades each episode itself, as `arl experiment` does.
  virtual bool gradesEveryRollout() const { return false; }
  // The task's own files of an experiment directory, from every seed's run; a per-seed file is
  // named "<prefix>-<seed>.csv" with a prefix of perSeedPrefixes() (so that the report writer
  // removes those of an earlier run with other seeds, and no file of anyone else's).
  virtual std::vector<std::string> perSeedPrefixes() const { return {}; }
  virtual std::vector<ReportFile> reportFiles(const pb::ExperimentConfig& config,
                                              const std::vector<SeedRollouts>& runs) const;
};

// A repeated double field of a config message (joint angles, lengths) as a vector.
Eigen::VectorXd toVector(const google::protobuf::RepeatedField<double>& values);

// A joint-space DMP's desired trajectory as the bridge sends it (positions, velocities per step).
pb::JointTrajectory jointTrajectory(const DmpTrajectory& desired);

}  // namespace arl
