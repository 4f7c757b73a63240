// The policy-search side of Table I as a step-by-step object, so the in-process runner and the
// policy-search service drive the very same code: sample an iteration's episodes from the
// current policy, record their outcomes, then update the learner with the rewards of the
// sample window (the last `reuse_iterations` iterations, re-scored by the reward model).
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "services/policy_search/policy_learner.h"
#include "services/reward_model/outcome.h"

namespace arl {

struct Episode {
  std::uint64_t id = 0;
  int iteration = 0;
  std::uint64_t seed = 0;  // for the task's execution
  Eigen::VectorXd context;
  Eigen::VectorXd omega;
};

struct PolicySearchOptions {
  int rollouts_per_iteration = 20;
  int reuse_iterations = 1;  // iterations of samples each update sees (1 = this one only)
  // The context distribution mu(s) of a contextual task: uniform on [context_low,
  // context_high], drawn per episode from (experiment seed, episode id). Empty: no context.
  Eigen::VectorXd context_low;
  Eigen::VectorXd context_high;
};

class PolicySearch {
 public:
  PolicySearch(std::unique_ptr<PolicyLearner> learner, PolicySearchOptions options,
               std::uint64_t experiment_seed);

  // The context s of an episode, drawn from mu(s) (PolicySearchOptions) by its id.
  Eigen::VectorXd contextFor(std::uint64_t episode_id) const;
  // Draws the next iteration's episodes (ids continue from the last one).
  std::vector<Episode> sampleIteration();
  // Records the outcome of one of the current iteration's episodes (any order).
  void setOutcome(std::uint64_t episode_id, const Outcome& outcome);
  bool iterationComplete() const;

  // The episodes whose rewards the next update uses, oldest first, all with outcomes.
  std::vector<Episode> window() const;
  std::vector<Outcome> windowOutcomes() const;
  // Updates the policy from one reward per window() episode, in window() order.
  UpdateReport update(const std::vector<double>& rewards);

  const PolicyLearner& learner() const { return *learner_; }
  int iteration() const { return iteration_; }
  std::uint64_t nextEpisodeId() const { return next_episode_; }

 private:
  struct Record {
    Episode episode;
    Outcome outcome;
    bool done = false;
  };
  std::unique_ptr<PolicyLearner> learner_;
  PolicySearchOptions options_;
  std::uint64_t seed_;
  std::deque<std::vector<Record>> iterations_;  // the window, current iteration last
  std::uint64_t next_episode_ = 0;
  int iteration_ = 0;  // iterations sampled so far
};

}  // namespace arl
