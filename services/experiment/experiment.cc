#include "services/experiment/experiment.h"

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "services/policy_search/seed.h"

namespace arl {

GaussianPolicy initialPolicy(int dim, const ExperimentOptions& options, int context_dim) {
  // Table I: "Initialize pi using a single Gaussian with random mean".
  std::mt19937_64 rng(episodeSeed(options.seed, SeedStream::kInitialPolicy, 0));
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd mean(dim);
  for (int i = 0; i < dim; ++i) mean[i] = options.initial_mean_std * normal(rng);
  const Eigen::MatrixXd cov =
      Eigen::MatrixXd::Identity(dim, dim) * (options.initial_std * options.initial_std);
  // A contextual policy starts with no gain: every context sees the same search distribution.
  if (context_dim > 0) return GaussianPolicy(mean, Eigen::MatrixXd::Zero(dim, context_dim), cov);
  return GaussianPolicy(mean, cov);
}

PolicySearch makePolicySearch(const Task& task, const ExperimentOptions& options) {
  PolicySearchOptions search = options.policy_search;
  const Task::ContextRange range = task.contextRange();
  search.context_low = range.low;
  search.context_high = range.high;
  return PolicySearch(
      std::make_unique<Reps>(initialPolicy(task.parameterDim(), options, task.contextDim()),
                             options.reps),
      search, options.seed);
}

AcquisitionAlgorithm makeAcquisitionAlgorithm(const Task& task, const ExperimentOptions& options) {
  RewardModel model(task.outcomeDim(), options.hyperparameters, options.prior_mean, options.kernel);
  for (const PriorRating& r : options.prior_ratings) model.addRating(r.outcome, r.rating);
  const AcquisitionOptions& a = options.acquisition;
  if (!options.prior_ratings.empty() && a.fit_hyperparameters &&
      model.size() >= a.fit_after_ratings) {
    model.fitHyperparameters(a.bounds, a.restarts,
                             episodeSeed(options.seed, SeedStream::kModel, 2));
  }
  const std::uint64_t seed = episodeSeed(options.seed, SeedStream::kModel, 1);
  if (isUpdateRule(options.function.kind)) {
    return AcquisitionAlgorithm(std::move(model), makeUpdateRule(options.function),
                                options.acquisition, seed);
  }
  return AcquisitionAlgorithm(
      std::move(model),
      makeAcquisitionFunction(options.function, episodeSeed(options.seed, SeedStream::kModel, 0)),
      options.acquisition, seed);
}

double iterationMean(const std::vector<double>& window_rewards, std::size_t count) {
  if (count == 0 || count > window_rewards.size()) {
    throw std::invalid_argument("iterationMean: " + std::to_string(count) + " of " +
                                std::to_string(window_rewards.size()) + " rewards");
  }
  double sum = 0.0;
  for (std::size_t i = window_rewards.size() - count; i < window_rewards.size(); ++i) {
    sum += window_rewards[i];
  }
  return sum / static_cast<double>(count);
}

double evaluatePolicyMean(const Task& task, const GaussianPolicy& policy) {
  if (task.contextDim() == 0) {
    const Eigen::VectorXd no_context(0);
    return task.execute(policy.meanFor(no_context), no_context, 0).ground_truth;
  }
  // The expected reward over mu(s), by the mean of evenly spaced contexts from low to high
  // (the diagonal of the range: exact in spirit for one context dimension, the throw's basket).
  const Task::ContextRange range = task.contextRange();
  double sum = 0.0;
  for (int k = 0; k < kEvaluationContexts; ++k) {
    const double t = static_cast<double>(k) / (kEvaluationContexts - 1);
    const Eigen::VectorXd s = range.low + t * (range.high - range.low);
    sum += task.execute(policy.meanFor(s), s, 0).ground_truth;
  }
  return sum / kEvaluationContexts;
}

ExperimentResult runExperiment(const Task& task, const ExperimentOptions& options,
                               const RolloutExecutor& execute, const RatingSource& rate,
                               const ProgressCallback& progress,
                               const AmendmentSource& amendments) {
  const int per_iteration = options.policy_search.rollouts_per_iteration;
  if (options.total_rollouts < per_iteration) {
    throw std::invalid_argument(
        "runExperiment: total_rollouts (" + std::to_string(options.total_rollouts) +
        ") is below rollouts_per_iteration (" + std::to_string(per_iteration) + ")");
  }
  const int iterations = options.total_rollouts / per_iteration;

  PolicySearch search = makePolicySearch(task, options);
  AcquisitionAlgorithm acquisition = makeAcquisitionAlgorithm(task, options);

  auto evaluate = [&]() { return evaluatePolicyMean(task, search.learner().policy()); };

  ExperimentResult result;
  result.initial_true_reward = evaluate();
  // Episodes still in the window: their rollouts (for the expert) and vanilla ratings.
  std::map<std::uint64_t, Rollout> rollouts;
  std::map<std::uint64_t, Episode> episodes_by_id;
  std::map<std::uint64_t, double> ratings;
  int rollouts_done = 0;
  int queries = 0;

  for (int it = 0; it < iterations; ++it) {
    const std::vector<Episode> episodes = search.sampleIteration();
    std::vector<std::uint64_t> ids;
    std::vector<Outcome> outcomes;
    for (const Episode& e : episodes) {  // results are consumed in episode-id order
      Rollout r = execute(e);
      if (r.outcome.size() != task.outcomeDim()) {
        throw std::runtime_error("runExperiment: episode " + std::to_string(e.id) +
                                 " returned an outcome of the wrong size");
      }
      search.setOutcome(e.id, r.outcome);
      ids.push_back(e.id);
      outcomes.push_back(r.outcome);
      episodes_by_id[e.id] = e;
      rollouts[e.id] = std::move(r);
    }
    rollouts_done += static_cast<int>(episodes.size());

    if (amendments) {
      for (const Amendment& a : amendments(it)) {
        if (!options.vanilla) {
          acquisition.amend(a);
        } else if (!a.withdraw && std::isfinite(a.rating) && ratings.count(a.episode_id)) {
          ratings[a.episode_id] = a.rating;
        } else {
          throw std::invalid_argument(
              "runExperiment: vanilla RL cannot apply this amendment of "
              "episode " +
              std::to_string(a.episode_id));
        }
      }
    }
    IterationRecord record;
    record.iteration = it;
    std::vector<double> rewards;
    const std::vector<Episode> window = search.window();
    if (options.vanilla) {
      for (const Episode& e : episodes) {
        ratings[e.id] = rate(e, rollouts.at(e.id));
        result.queries.push_back(Query{e.id, it, rollouts.at(e.id).outcome, ratings[e.id], 0.0});
        ++queries;
      }
      for (const Episode& e : window) rewards.push_back(ratings.at(e.id));
    } else {
      const Expert expert = [&](std::uint64_t episode_id, const Outcome&) {
        return rate(episodes_by_id.at(episode_id), rollouts.at(episode_id));
      };
      const std::vector<Query> asked = acquisition.update(it, ids, outcomes, expert);
      queries += static_cast<int>(asked.size());
      result.queries.insert(result.queries.end(), asked.begin(), asked.end());
      const std::vector<Outcome> window_outcomes = search.windowOutcomes();
      Eigen::MatrixXd o(task.outcomeDim(), static_cast<Eigen::Index>(window_outcomes.size()));
      for (std::size_t i = 0; i < window_outcomes.size(); ++i) {
        o.col(static_cast<Eigen::Index>(i)) = window_outcomes[i];
      }
      const Prediction p = acquisition.predict(o);
      rewards.assign(p.mean.data(), p.mean.data() + p.mean.size());
      // The iteration's own samples are the window's last.
      const Eigen::Index n = static_cast<Eigen::Index>(episodes.size());
      Eigen::VectorXd truth(task.hasGroundTruth() ? n : 0);
      Eigen::MatrixXd own(task.outcomeDim(), n);
      for (Eigen::Index i = 0; i < n; ++i) {
        const Rollout& r = rollouts.at(episodes[static_cast<std::size_t>(i)].id);
        own.col(i) = r.outcome;
        if (truth.size() > 0) truth[i] = r.ground_truth;
      }
      record.diagnostics = diagnose(acquisition, own, p.mean.tail(n), truth);
    }
    result.provenance.resize(
        result.queries.size(),
        RatingProvenance{kProgrammedExpertId, kProgrammedExpertId, 0.0, false});
    record.predicted_reward = iterationMean(rewards, episodes.size());
    record.update = search.update(rewards);
    record.rollouts = rollouts_done;
    record.queries = queries;
    record.true_reward = evaluate();
    result.iterations.push_back(record);
    if (progress) progress(record);

    // Forget the rollouts that have left the window: the expert can only be asked about
    // candidates, and every candidate ever seen must stay rateable, so keep those too.
    if (options.vanilla) {
      const std::uint64_t oldest = window.front().id;
      for (auto i = rollouts.begin(); i != rollouts.end() && i->first < oldest;) {
        ratings.erase(i->first);
        i = rollouts.erase(i);
      }
    }
  }
  result.final_true_reward =
      result.iterations.empty() ? result.initial_true_reward : result.iterations.back().true_reward;
  result.final_hyperparameters = acquisition.model().hyperparameters();
  result.stops = acquisition.stops();
  result.hyperparameter_fits = acquisition.fits();
  result.not_positive_definite = acquisition.notPositiveDefinite();
  return result;
}

}  // namespace arl
