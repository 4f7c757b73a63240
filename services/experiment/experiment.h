// Active reward learning with REPS, in one process (Table I end to end): each iteration samples
// episodes from the policy, executes them, lets the acquisition algorithm query the expert, and
// updates the policy with the reward model's mean mu(o) over the sample window. "Vanilla" RL
// (the paper's baseline) has the expert rate every rollout and uses the ratings directly.
// Execution and rating are callbacks: the caller times them, runs them wherever it likes.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "services/experiment/iteration_diagnostics.h"
#include "services/policy_search/policy_search.h"
#include "services/policy_search/reps.h"
#include "services/reward_model/acquisition_algorithm.h"
#include "services/reward_model/make_acquisition_function.h"
#include "sim/task.h"

namespace arl {

// The expert id and client kind of the programmed expert's ratings in the record.
inline constexpr const char* kProgrammedExpertId = "programmed";
// A rating from an earlier experiment that the reward model starts from (reward transfer).
struct PriorRating {
  Outcome outcome;
  double rating = 0.0;
};

struct ExperimentOptions {
  std::uint64_t seed = 1;
  int total_rollouts = 800;
  bool vanilla = false;
  PolicySearchOptions policy_search;
  RepsOptions reps;
  double initial_std = 1.0;       // of each omega component
  double initial_mean_std = 0.0;  // the initial mean is N(0, this^2) per component
  Hyperparameters hyperparameters;
  PriorMean prior_mean = PriorMean::kZero;
  KernelKind kernel = KernelKind::kSquaredExponential;
  AcquisitionFunctionOptions function;
  AcquisitionOptions acquisition;
  // D before the first iteration (Fig. 11); the hyperparameters are fitted to it if fitting is on.
  std::vector<PriorRating> prior_ratings;
};

struct IterationRecord {
  int iteration = 0;
  int rollouts = 0;               // rollouts so far, this iteration's included
  int queries = 0;                // expert ratings so far
  double true_reward = 0.0;       // ground truth of the policy mean after this iteration's update
  double predicted_reward = 0.0;  // mean of mu(o) (or of the ratings) over this iteration's samples
  UpdateReport update;
  std::optional<IterationDiagnostics> diagnostics;  // the reward model's (none in vanilla RL)
};

// Who gave a rating and how: the record's provenance columns (queries-K.csv).
struct RatingProvenance {
  std::string expert_id;
  std::string client_kind;
  double expert_seconds = 0.0;  // query shown -> rating submitted
  bool prediction_visible = false;
};

struct ExperimentResult {
  std::vector<IterationRecord> iterations;
  std::vector<Query> queries;
  std::vector<RatingProvenance> provenance;  // parallel to `queries`
  double initial_true_reward = 0.0;          // of the initial policy mean
  double final_true_reward = 0.0;
  Hyperparameters final_hyperparameters;
  StopCounts stops;
  int hyperparameter_fits = 0;
  int not_positive_definite = 0;  // fit evaluations at which K was not positive definite
};

// Executes one episode (the in-process runner calls the task; a service would dispatch it).
using RolloutExecutor = std::function<Rollout(const Episode&)>;
// The expert's rating of an executed episode (the programmed expert reads its ground truth).
using RatingSource = std::function<double(const Episode&, const Rollout&)>;
using ProgressCallback = std::function<void(const IterationRecord&)>;
// The expert's amendments that take effect from `iteration` on (applied before its query loop;
// the reward service applies a live amendment at the same point, so a replay is exact).
using AmendmentSource = std::function<std::vector<Amendment>(int iteration)>;

// The initial search distribution; a contextual one (context_dim > 0) starts with zero gain.
GaussianPolicy initialPolicy(int dim, const ExperimentOptions& options, int context_dim = 0);

// The two halves of Table I, built exactly as runExperiment builds them, so the services
// (policy search and reward model in separate processes) reproduce it number for number.
PolicySearch makePolicySearch(const Task& task, const ExperimentOptions& options);
AcquisitionAlgorithm makeAcquisitionAlgorithm(const Task& task, const ExperimentOptions& options);
// The mean of the last `count` window rewards (the iteration's own samples), summed in order so
// that every process computing it gets the same bits.
double iterationMean(const std::vector<double>& window_rewards, std::size_t count);
// The noise-free ground truth of the policy's mean: how the curves score a policy. For a
// contextual task, the mean over kEvaluationContexts contexts evenly spaced across mu(s).
constexpr int kEvaluationContexts = 5;
double evaluatePolicyMean(const Task& task, const GaussianPolicy& policy);

ExperimentResult runExperiment(const Task& task, const ExperimentOptions& options,
                               const RolloutExecutor& execute, const RatingSource& rate,
                               const ProgressCallback& progress = nullptr,
                               const AmendmentSource& amendments = nullptr);

}  // namespace arl
