#include "services/policy_search/policy_search.h"

#include <random>
#include <stdexcept>
#include <string>

#include "services/policy_search/seed.h"

namespace arl {

PolicySearch::PolicySearch(std::unique_ptr<PolicyLearner> learner, PolicySearchOptions options,
                           std::uint64_t experiment_seed)
    : learner_(std::move(learner)), options_(options), seed_(experiment_seed) {
  if (!learner_) throw std::invalid_argument("PolicySearch: no policy learner");
  if (options_.rollouts_per_iteration < 2) {
    throw std::invalid_argument("PolicySearch: rollouts_per_iteration must be >= 2");
  }
  if (options_.reuse_iterations < 1) {
    throw std::invalid_argument("PolicySearch: reuse_iterations must be >= 1");
  }
  const int c = learner_->policy().contextDim();
  if (options_.context_low.size() != c || options_.context_high.size() != c ||
      (c > 0 && (options_.context_high.array() < options_.context_low.array()).any())) {
    throw std::invalid_argument("PolicySearch: the context range needs " + std::to_string(c) +
                                " bounds, low <= high, for a policy of context dimension " +
                                std::to_string(c));
  }
}

Eigen::VectorXd PolicySearch::contextFor(std::uint64_t episode_id) const {
  const int c = learner_->policy().contextDim();
  if (c == 0) return Eigen::VectorXd(0);
  // A function of the episode alone, so a resumed run or any worker sees the same context.
  std::mt19937_64 rng(episodeSeed(seed_, SeedStream::kContext, episode_id));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd s(c);
  for (int k = 0; k < c; ++k) {
    s[k] =
        options_.context_low[k] + unit(rng) * (options_.context_high[k] - options_.context_low[k]);
  }
  return s;
}

std::vector<Episode> PolicySearch::sampleIteration() {
  if (!iterations_.empty() && !iterationComplete()) {
    throw std::logic_error("PolicySearch: the previous iteration still lacks outcomes");
  }
  std::vector<Record> records;
  std::vector<Episode> episodes;
  const GaussianPolicy& pi = learner_->policy();
  for (int i = 0; i < options_.rollouts_per_iteration; ++i) {
    Episode e;
    e.id = next_episode_++;
    e.iteration = iteration_;
    e.seed = episodeSeed(seed_, SeedStream::kExecution, e.id);
    e.context = contextFor(e.id);
    std::mt19937_64 rng(episodeSeed(seed_, SeedStream::kPolicySample, e.id));
    e.omega = pi.sample(e.context, rng);
    episodes.push_back(e);
    records.push_back(Record{e, Outcome(), false});
  }
  iterations_.push_back(std::move(records));
  while (static_cast<int>(iterations_.size()) > options_.reuse_iterations) {
    iterations_.pop_front();
  }
  ++iteration_;
  return episodes;
}

void PolicySearch::setOutcome(std::uint64_t episode_id, const Outcome& outcome) {
  if (iterations_.empty()) throw std::logic_error("PolicySearch: no iteration sampled");
  for (Record& r : iterations_.back()) {
    if (r.episode.id == episode_id) {
      r.outcome = outcome;
      r.done = true;
      return;
    }
  }
  throw std::invalid_argument("PolicySearch: episode " + std::to_string(episode_id) +
                              " is not in the current iteration");
}

bool PolicySearch::iterationComplete() const {
  if (iterations_.empty()) return false;
  for (const Record& r : iterations_.back()) {
    if (!r.done) return false;
  }
  return true;
}

std::vector<Episode> PolicySearch::window() const {
  std::vector<Episode> out;
  for (const auto& it : iterations_) {
    for (const Record& r : it) out.push_back(r.episode);
  }
  return out;
}

std::vector<Outcome> PolicySearch::windowOutcomes() const {
  std::vector<Outcome> out;
  for (const auto& it : iterations_) {
    for (const Record& r : it) out.push_back(r.outcome);
  }
  return out;
}

UpdateReport PolicySearch::update(const std::vector<double>& rewards) {
  if (!iterationComplete()) throw std::logic_error("PolicySearch: iteration incomplete");
  const std::vector<Episode> episodes = window();
  if (rewards.size() != episodes.size()) {
    throw std::invalid_argument("PolicySearch::update: " + std::to_string(rewards.size()) +
                                " rewards for " + std::to_string(episodes.size()) + " episodes");
  }
  std::vector<Sample> samples;
  samples.reserve(episodes.size());
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    samples.push_back(Sample{episodes[i].context, episodes[i].omega, rewards[i]});
  }
  return learner_->update(samples);
}

}  // namespace arl
