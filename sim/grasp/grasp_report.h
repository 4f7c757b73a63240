// The grasping task's evaluation (Fig. 10, 11): the paper's labels -1 / 0 / 1 of each
// iteration's rollouts, per seed (labels-K.csv) and summed up over seeds (grasp.json), as the
// task's own files of an experiment directory (TaskKind::reportFiles).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/task_kind.h"

namespace arl {

struct LabelMix {
  int failed = 0, rotated = 0, upright = 0;
};

// The label mix of every iteration's rollouts, from SeedRollouts::rollout_ground_truth.
std::vector<LabelMix> iterationLabelMixes(const SeedRollouts& run, int rollouts_per_iteration);
// labels-K.csv: iteration, rollouts, queries and the mix of each iteration.
std::string labelsCsv(const SeedRollouts& run, int rollouts_per_iteration);
// Per seed: the final iteration's mix and queries; over seeds: the mean share upright.
nlohmann::json graspSummary(const std::vector<SeedRollouts>& runs, int rollouts_per_iteration);

}  // namespace arl
