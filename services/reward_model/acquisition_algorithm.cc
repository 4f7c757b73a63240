#include "services/reward_model/acquisition_algorithm.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

namespace arl {

namespace {

struct StopText {
  const char* key;    // for a CSV column
  const char* words;  // for a person
};

// In StopReason's order.
const StopText kStopTexts[] = {
    {"none", "no query loop yet"},
    {"rated_argmax", "the best outcome is already rated"},
    {"threshold", "the model explains the best outcome by the rating noise (below lambda)"},
    {"budget", "the query budget is spent"},
    {"exhausted", "every outcome is rated"},
    {"settled", "no rating would change the policy update enough (below the rule's threshold)"},
    {"unknown", "a reason this version does not know (the reward service is of another version)"},
};

const StopText& stopText(StopReason reason) { return kStopTexts[static_cast<std::size_t>(reason)]; }

// The RMS over dimensions of each dimension's range over the columns: the outcome scale of
// OutcomeScaling::kRange and the spread local_length_scale multiplies.
double rmsRange(const Eigen::MatrixXd& batch) {
  const Eigen::VectorXd range = batch.rowwise().maxCoeff() - batch.rowwise().minCoeff();
  return std::sqrt(range.squaredNorm() / static_cast<double>(range.size()));
}

}  // namespace

std::string toString(StopReason reason) { return stopText(reason).words; }

std::string toKey(StopReason reason) { return stopText(reason).key; }

StopReason stopReasonFromKey(const std::string& key) {
  for (std::size_t i = 0; i < std::size(kStopTexts); ++i) {
    if (key == kStopTexts[i].key) return static_cast<StopReason>(i);
  }
  throw std::invalid_argument("unknown query-loop stop '" + key + "'");
}

std::string AcquisitionAlgorithm::askingStatus() const {
  if (quiet_since_ < 0) return "";
  return "stopped asking since iteration " + std::to_string(quiet_since_) + ": " +
         toString(last_loop_.stop);
}

AcquisitionAlgorithm::AcquisitionAlgorithm(RewardModel model,
                                           std::unique_ptr<AcquisitionFunction> function,
                                           AcquisitionOptions options, std::uint64_t seed)
    : AcquisitionAlgorithm(std::move(model), std::move(function), nullptr, options, seed) {}

AcquisitionAlgorithm::AcquisitionAlgorithm(RewardModel model, std::unique_ptr<UpdateRule> rule,
                                           AcquisitionOptions options, std::uint64_t seed)
    : AcquisitionAlgorithm(std::move(model), nullptr, std::move(rule), options, seed) {}

AcquisitionAlgorithm::AcquisitionAlgorithm(RewardModel model,
                                           std::unique_ptr<AcquisitionFunction> function,
                                           std::unique_ptr<UpdateRule> rule,
                                           AcquisitionOptions options, std::uint64_t seed)
    : model_(std::move(model)),
      function_(std::move(function)),
      rule_(std::move(rule)),
      options_(options),
      bounds_(options.bounds),
      seed_(seed),
      candidates_(model_.outcomeDim(), 0) {
  if (!function_ && !rule_) {
    throw std::invalid_argument("AcquisitionAlgorithm: no acquisition function or update rule");
  }
  if (!(options_.lambda >= 0.0)) {
    throw std::invalid_argument("AcquisitionAlgorithm: lambda must be >= 0");
  }
  if (options_.budget < 0 || options_.max_per_iteration < 0 || options_.initial_ratings < 0) {
    throw std::invalid_argument("AcquisitionAlgorithm: budgets must be >= 0");
  }
  if (!(options_.local_length_scale >= 0.0) || !std::isfinite(options_.local_length_scale)) {
    throw std::invalid_argument("AcquisitionAlgorithm: local_length_scale must be >= 0 and finite");
  }
}

double AcquisitionAlgorithm::incumbent() const {
  if (model_.size() == 0) return 0.0;
  if (options_.incumbent == IncumbentRule::kBestRating) return model_.ratings().maxCoeff();
  return model_.predict(model_.outcomes()).mean.maxCoeff();
}

void AcquisitionAlgorithm::fitAfterRating() {
  if (options_.fit_hyperparameters && model_.size() >= options_.fit_after_ratings &&
      model_.size() > 0) {
    const int fit_index = fits_++;
    std::function<void(int)> progress;
    if (fit_progress_) progress = [&](int evaluations) { fit_progress_(fit_index, evaluations); };
    const RewardModel::FitResult fit = model_.fitHyperparameters(
        bounds_, options_.restarts, seed_ + static_cast<std::uint64_t>(fit_index), options_.prior,
        progress);
    not_positive_definite_ += fit.not_positive_definite;
  }
}

void AcquisitionAlgorithm::capLengthScale(const Eigen::MatrixXd& batch) {
  const double spread = rmsRange(batch);
  // Never at or below the lower bound: the fit needs a non-empty box (a batch of equal
  // outcomes has no scale of its own and leaves the bound where the options put it).
  const double floor = 2.0 * options_.bounds.min_length_scale;
  bounds_.max_length_scale = options_.bounds.max_length_scale;
  if (spread > 0.0) {
    bounds_.max_length_scale =
        std::clamp(options_.local_length_scale * spread, floor, options_.bounds.max_length_scale);
  }
  Hyperparameters theta = model_.hyperparameters();
  if (theta.length_scales.maxCoeff() <= bounds_.max_length_scale) return;
  theta.length_scales = theta.length_scales.cwiseMin(bounds_.max_length_scale);
  model_.setHyperparameters(theta);
  // theta0 and beta follow the shorter length scale (as after a rating, with the same seeds).
  fitAfterRating();
}

void AcquisitionAlgorithm::amend(const Amendment& a) {
  const auto candidate = std::find(candidate_ids_.begin(), candidate_ids_.end(), a.episode_id);
  const std::size_t c = static_cast<std::size_t>(candidate - candidate_ids_.begin());
  if (candidate == candidate_ids_.end() || !rated_[c]) {
    throw std::invalid_argument("AcquisitionAlgorithm::amend: episode " +
                                std::to_string(a.episode_id) + " has no answer to amend");
  }
  if (!a.withdraw && !std::isnan(a.rating) && !std::isfinite(a.rating)) {
    throw std::invalid_argument("AcquisitionAlgorithm::amend: the amended rating of episode " +
                                std::to_string(a.episode_id) + " is not finite");
  }
  const auto observed = std::find(observed_ids_.begin(), observed_ids_.end(), a.episode_id);
  const int prior = model_.size() - static_cast<int>(observed_ids_.size());
  const int index = prior + static_cast<int>(observed - observed_ids_.begin());
  const bool had_value = observed != observed_ids_.end();
  const bool has_value = !a.withdraw && !std::isnan(a.rating);
  if (had_value && has_value) {
    model_.replaceRating(index, a.rating);
  } else if (had_value) {
    model_.removeRating(index);
    observed_ids_.erase(observed);
  } else if (has_value) {  // "can't judge" amended to a rating
    model_.addRating(candidates_.col(static_cast<Eigen::Index>(c)), a.rating);
    observed_ids_.push_back(a.episode_id);
  }
  if (a.withdraw) {
    rated_[c] = false;
    ++withdrawn_;  // asked all the same (queries() counts it), but no longer spends the budget
  }
  if (had_value || has_value) fitAfterRating();
}

int AcquisitionAlgorithm::allowance(int iteration, int asked_this_iteration) const {
  int left = std::numeric_limits<int>::max();
  const int spent = queries_ - withdrawn_;
  if (options_.budget > 0) {
    left = options_.budget - spent;
    if (options_.budget_iterations > 0) {
      // Cumulative share of the budget up to and including this iteration.
      const int k = std::min(iteration + 1, options_.budget_iterations);
      const int share = static_cast<int>(
          std::ceil(static_cast<double>(options_.budget) * k / options_.budget_iterations));
      left = std::min(left, share - spent);
    }
  }
  if (options_.max_per_iteration > 0) {
    left = std::min(left, options_.max_per_iteration - asked_this_iteration);
  }
  return std::max(left, 0);
}

std::vector<Query> AcquisitionAlgorithm::update(int iteration,
                                                const std::vector<std::uint64_t>& episode_ids,
                                                const std::vector<Outcome>& outcomes,
                                                const Expert& expert) {
  if (episode_ids.size() != outcomes.size()) {
    throw std::invalid_argument(
        "AcquisitionAlgorithm::update: " + std::to_string(episode_ids.size()) +
        " episode ids for " + std::to_string(outcomes.size()) + " outcomes");
  }
  const int d = model_.outcomeDim();
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    if (outcomes[i].size() != d || !outcomes[i].allFinite()) {
      throw std::invalid_argument("AcquisitionAlgorithm::update: outcome of episode " +
                                  std::to_string(episode_ids[i]) + " must have " +
                                  std::to_string(d) + " finite values");
    }
  }
  if (!scale_fixed_ && !outcomes.empty()) {
    scale_fixed_ = true;
    if (options_.outcome_scaling != OutcomeScaling::kNone) {
      Eigen::MatrixXd batch(d, static_cast<Eigen::Index>(outcomes.size()));
      for (std::size_t i = 0; i < outcomes.size(); ++i) {
        batch.col(static_cast<Eigen::Index>(i)) = outcomes[i];
      }
      double scale = 0.0;
      if (options_.outcome_scaling == OutcomeScaling::kRange) {
        scale = rmsRange(batch);
      } else {
        const Eigen::MatrixXd centred = batch.colwise() - batch.rowwise().mean();
        scale = std::sqrt(centred.squaredNorm() / static_cast<double>(centred.size()));
      }
      // One outcome, or all equal: nothing to scale by.
      if (scale > 0.0 && std::isfinite(scale)) outcome_scale_ = scale;
    }
  }
  const Eigen::Index c0 = candidates_.cols();
  candidates_.conservativeResize(Eigen::NoChange, c0 + static_cast<Eigen::Index>(outcomes.size()));
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    candidates_.col(c0 + static_cast<Eigen::Index>(i)) = outcomes[i] / outcome_scale_;
    candidate_ids_.push_back(episode_ids[i]);
    rated_.push_back(false);
  }
  if (options_.local_length_scale > 0.0 && outcomes.size() > 1) {
    capLengthScale(candidates_.rightCols(static_cast<Eigen::Index>(outcomes.size())));
  }

  std::vector<Query> asked;
  const int forced = queries_ == 0 ? options_.initial_ratings : 0;
  last_loop_ = LoopReport{};
  last_loop_.iteration = iteration;
  auto stop = [&](StopReason reason, int* count) {
    ++*count;
    last_loop_.stop = reason;
    last_loop_.asked = static_cast<int>(asked.size());
  };
  for (;;) {
    if (allowance(iteration, static_cast<int>(asked.size())) <= 0) {
      last_loop_.utility = last_loop_.sigma_ratio = std::numeric_limits<double>::quiet_NaN();
      stop(StopReason::kBudget, &stops_.budget);
      break;
    }
    const Prediction posterior = model_.predict(candidates_);
    std::vector<bool> unrated(rated_.size());
    for (std::size_t i = 0; i < rated_.size(); ++i) unrated[i] = !rated_[i];
    const bool warm_start = static_cast<int>(asked.size()) < forced;
    Eigen::Index nominee = -1;
    double utility = std::numeric_limits<double>::quiet_NaN();
    if (warm_start) {  // asks where the model knows least among the unrated outcomes
      nominee = argmaxEligible(posterior.variance, unrated);
    } else if (rule_) {  // among this iteration's samples, the rating worth most to the update
      const Eigen::Index n = candidates_.cols() - c0;
      const Eigen::VectorXd value = rule_->value(model_, candidates_.rightCols(n));
      const std::vector<bool> batch_unrated(unrated.begin() + c0, unrated.end());
      const Eigen::Index k = argmaxEligible(value, batch_unrated);
      if (k >= 0) {
        nominee = c0 + k;
        utility = value[k];
      }
    } else {
      const AcquisitionContext context{incumbent(), model_.size(), d};
      // Sparse sampling searches rated outcomes too, so that a rated argmax can stop the loop.
      const std::vector<bool> eligible =
          options_.sparse ? std::vector<bool>(rated_.size(), true) : unrated;
      nominee = function_->nominate(posterior, context, eligible);
      if (nominee >= 0) utility = function_->utility(posterior, context)[nominee];
    }
    if (nominee < 0) {  // nothing left to ask about
      last_loop_.utility = last_loop_.sigma_ratio = std::numeric_limits<double>::quiet_NaN();
      stop(StopReason::kExhausted, &stops_.exhausted);
      break;
    }
    const double beta = model_.hyperparameters().noiseVariance();
    const double variance =
        posterior.variance[nominee] + (options_.predictive_threshold ? beta : 0.0);
    const double ratio = std::sqrt(variance / beta);
    last_loop_.sigma_ratio = ratio;
    last_loop_.utility = utility;
    if (rated_[static_cast<std::size_t>(nominee)]) {  // sparse sampling
      stop(StopReason::kRatedArgmax, &stops_.rated_argmax);
      break;
    }
    if (!warm_start && rule_ && !(utility > rule_->threshold())) {
      stop(StopReason::kSettled, &stops_.threshold);
      break;
    }
    if (!warm_start && !rule_ && !(ratio > options_.lambda)) {  // explained by the noise
      stop(StopReason::kThreshold, &stops_.threshold);
      break;
    }

    const Outcome o = candidates_.col(nominee);
    const Outcome shown = o * outcome_scale_;  // the outcome as the task reported it
    const std::uint64_t episode = candidate_ids_[static_cast<std::size_t>(nominee)];
    const double rating = expert(episode, shown);
    if (std::isnan(rating)) {  // kCantJudge: rated but uninformative
      rated_[static_cast<std::size_t>(nominee)] = true;
      ++queries_;
      asked.push_back(Query{episode, iteration, shown, rating, ratio});
      continue;
    }
    if (!std::isfinite(rating)) {
      throw std::invalid_argument("AcquisitionAlgorithm: the expert's rating of episode " +
                                  std::to_string(episode) + " is not finite");
    }
    model_.addRating(o, rating);
    observed_ids_.push_back(episode);
    rated_[static_cast<std::size_t>(nominee)] = true;
    ++queries_;
    asked.push_back(Query{episode, iteration, shown, rating, ratio});
    fitAfterRating();
    // Portfolios learn from the posterior that includes the new rating (Hoffman et al.).
    if (!warm_start && function_) function_->observe(model_.predict(candidates_));
  }
  if (!asked.empty()) {
    quiet_since_ = -1;
  } else if (quiet_since_ < 0) {
    quiet_since_ = iteration;
  }
  return asked;
}

}  // namespace arl
