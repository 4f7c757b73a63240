// The acquisition algorithm of §II-A.2 and Table I ("Reward model update"). After each
// policy-search iteration, with candidates = every outcome seen so far, rated or not:
//   repeat: o+ = argmax u(o); if o+ is rated -> stop (sparse sampling);
//           else if sigma(o+) / sqrt(beta) > lambda -> query the expert, D = D u {(o+, R+)},
//                update the GP and its hyperparameters; else -> stop.
// With an UpdateRule instead of an acquisition function (issue 17), the loop nominates among this
// iteration's unrated samples the one the rule values most and asks while that value exceeds the
// rule's threshold (no sparse-sampling stop: the rule judges the batch, not an incumbent).
// The expert is a callback, so the same code serves the in-process runner and the DDS service.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "services/reward_model/acquisition_function.h"
#include "services/reward_model/reward_model.h"
#include "services/reward_model/update_rule.h"

namespace arl {

enum class IncumbentRule {
  kBestRating,  // f(o*) = max rating in D (the paper: "the best sample in the training set")
  kBestMean,    // f(o*) = max posterior mean over the rated outcomes (robust to a lucky rating)
};

enum class OutcomeScaling {
  kNone,    // the task's units (the paper)
  kRange,   // RMS over dimensions of each dimension's range (max - min)
  kSpread,  // RMS deviation from the mean over all dimensions
};

struct AcquisitionOptions {
  double lambda = 1.0;  // query only when sigma(o+) / sqrt(beta) > lambda
  // false: sigma is the latent std (DESIGN §4). true: the predictive std of a rating,
  // sqrt(sigma^2 + beta), a reading of the paper under which lambda <= 1 always queries.
  bool predictive_threshold = false;
  int budget = 0;             // total queries over the experiment; 0 = unlimited
  bool sparse = true;         // false: the "standard" algorithm, argmax over unrated only
  int max_per_iteration = 0;  // 0 = unlimited
  int initial_ratings = 0;    // queries forced in the first iteration (a warm start)
  int budget_iterations = 0;  // >0: spread the budget evenly over the first such iterations
  IncumbentRule incumbent = IncumbentRule::kBestRating;
  bool fit_hyperparameters = true;
  int fit_after_ratings = 1;  // keep the initial hyperparameters until n >= this
  int restarts = 3;
  HyperparameterBounds bounds;
  HyperPrior prior;  // enabled: a MAP fit instead of maximum likelihood
  // Divide every outcome by one scale taken from the first iteration's outcomes, so that the
  // length scale (and its prior) is in units of the initial exploration on any task. One scale
  // for all dimensions: the geometry of the outcome space (and the isotropic kernel) is kept.
  OutcomeScaling outcome_scaling = OutcomeScaling::kNone;
  // >0: every iteration caps each length scale at this multiple of the spread of the
  // iteration's own outcomes (the RMS over dimensions of each dimension's range, in the units
  // the GP sees) and refits under the cap. A departure from the paper (issue 17, DESIGN "The
  // recipe"): as the policy contracts, a length scale fitted on the early, wide iterations
  // smooths the iteration's samples into one flat, confident mean; the cap is meant to keep
  // the model at the iteration's own scale, as a local (trust-region) model would, while far
  // ratings, many length scales away, stop shaping it. Measured, it ranks the samples worse
  // where the rule fails (docs/RESULTS.md, issue 17), so it is off by default.
  double local_length_scale = 0.0;
};

// One question put to the expert and its answer.
struct Query {
  std::uint64_t episode_id = 0;
  int iteration = 0;
  Outcome outcome;
  double rating = 0.0;
  double sigma_ratio = 0.0;  // sigma(o+) / sqrt(beta) when it was asked (as thresholded)
};

// Why the query loop ended, counted over all iterations.
struct StopCounts {
  int rated_argmax = 0;  // o+ was already rated (sparse sampling)
  int threshold =
      0;           // sigma(o+) / sqrt(beta) <= lambda, or an update rule's value <= its threshold
  int budget = 0;  // the budget, its per-iteration share, or max_per_iteration
  int exhausted = 0;  // no eligible candidate left
};

// Why one iteration's query loop ended.
enum class StopReason {
  kNone,         // the loop has not run
  kRatedArgmax,  // o+ was already rated (sparse sampling)
  kThreshold,    // sigma(o+) / sqrt(beta) <= lambda: the model explains o+ by the noise
  kBudget,       // the budget, its per-iteration share, or max_per_iteration
  kExhausted,    // no eligible candidate left
  kSettled,      // an update rule: no rating is worth its threshold (counted as `threshold`)
  kUnknown,      // reported by a reward service of another version, under a key not known here
};
// Words for a person ("the best outcome is already rated"); toKey gives a CSV-friendly name.
std::string toString(StopReason reason);
std::string toKey(StopReason reason);
// The reason whose key this is; throws std::invalid_argument naming an unknown key.
StopReason stopReasonFromKey(const std::string& key);

// What the last query loop did, and the nomination that ended it: the per-iteration
// diagnostics of the acquisition (why a learner stops asking).
struct LoopReport {
  int iteration = -1;
  int asked = 0;
  StopReason stop = StopReason::kNone;
  // u(o+) (an update rule's value) and sigma(o+) / sqrt(beta) of the final nomination (NaN when
  // none was made: the budget or an empty candidate set ended the loop before it).
  double utility = std::numeric_limits<double>::quiet_NaN();
  double sigma_ratio = std::numeric_limits<double>::quiet_NaN();
};

// What an expert returns for an episode it cannot judge ("can't judge", distinct from a skip):
// the candidate then counts as rated, so it is never asked again, but adds no observation.
inline const double kCantJudge = std::numeric_limits<double>::quiet_NaN();

// An expert's correction of an answer already given (the rating's amendment or undo). It is
// applied between iterations, before the next update(), so that a replay applying it at the
// same point gets the same bits.
struct Amendment {
  std::uint64_t episode_id = 0;
  double rating = 0.0;    // the new rating, or kCantJudge
  bool withdraw = false;  // undo: the answer is taken back, as if never asked (not counted)
};

// Returns the expert's rating of the episode whose outcome is shown (or kCantJudge).
using Expert = std::function<double(std::uint64_t episode_id, const Outcome& outcome)>;

class AcquisitionAlgorithm {
 public:
  AcquisitionAlgorithm(RewardModel model, std::unique_ptr<AcquisitionFunction> function,
                       AcquisitionOptions options, std::uint64_t seed);
  AcquisitionAlgorithm(RewardModel model, std::unique_ptr<UpdateRule> rule,
                       AcquisitionOptions options, std::uint64_t seed);

  // Adds the iteration's outcomes to the candidates and runs the query loop. Returns the
  // queries made, in the order they were asked.
  std::vector<Query> update(int iteration, const std::vector<std::uint64_t>& episode_ids,
                            const std::vector<Outcome>& outcomes, const Expert& expert);

  // Replaces the observation of an answered episode (the next update() and predict() see the
  // new value); the hyperparameters are fitted again as after a new rating. An undo removes
  // the observation and marks the candidate unrated, so the loop may ask about it again; the
  // withdrawn query no longer counts against the budget (queries() still counts it: it was
  // asked). Throws std::invalid_argument if the
  // episode was never answered (or is already withdrawn).
  void amend(const Amendment& amendment);

  // mu(o), sigma(o) for outcomes as columns (in the tasks' units; normalised here).
  Prediction predict(const Eigen::MatrixXd& outcomes) const {
    return model_.predict(outcomes / outcome_scale_);
  }
  // What outcomes are divided by before the GP sees them (1 until normalised).
  double outcomeScale() const { return outcome_scale_; }
  // Fits of the hyperparameters so far, and their evaluations at which K was not positive
  // definite (the fit steers away from them; many would mean a badly scaled problem).
  int fits() const { return fits_; }
  int notPositiveDefinite() const { return not_positive_definite_; }

  // Called during every hyperparameter fit, after each evaluation of its objective, with the
  // number of fits before this one and the evaluations so far.
  void onFitProgress(std::function<void(int fit, int evaluations)> f) {
    fit_progress_ = std::move(f);
  }

  const RewardModel& model() const { return model_; }
  // Exactly one of the two is set.
  const AcquisitionFunction* function() const { return function_.get(); }
  const UpdateRule* rule() const { return rule_.get(); }
  std::string criterionName() const { return function_ ? function_->name() : rule_->name(); }
  int queries() const { return queries_; }
  const StopCounts& stops() const { return stops_; }
  const LoopReport& lastLoop() const { return last_loop_; }
  // In words, for a person watching a run: empty while the last query loop asked; otherwise
  // "stopped asking since iteration K: <why the last loop stopped>", K being the first of the
  // quiet iterations.
  std::string askingStatus() const;
  int candidates() const { return static_cast<int>(candidate_ids_.size()); }
  const AcquisitionOptions& options() const { return options_; }
  // The length-scale bound the fits use now: options().bounds.max_length_scale, or lower
  // under local_length_scale.
  double maxLengthScale() const { return bounds_.max_length_scale; }

 private:
  AcquisitionAlgorithm(RewardModel model, std::unique_ptr<AcquisitionFunction> function,
                       std::unique_ptr<UpdateRule> rule, AcquisitionOptions options,
                       std::uint64_t seed);
  double incumbent() const;
  void fitAfterRating();
  // local_length_scale: the cap for this batch (d x n, in GP units), applied to the model.
  void capLengthScale(const Eigen::MatrixXd& batch);
  int allowance(int iteration, int asked_this_iteration) const;

  RewardModel model_;
  std::unique_ptr<AcquisitionFunction> function_;
  std::unique_ptr<UpdateRule> rule_;
  AcquisitionOptions options_;
  HyperparameterBounds bounds_;  // options_.bounds, with the iteration's cap on theta1
  std::uint64_t seed_;
  Eigen::MatrixXd candidates_;  // d x c, every outcome seen so far
  std::vector<std::uint64_t> candidate_ids_;
  std::vector<bool> rated_;
  // The episode of each observation added by update(), in the model's order after the ratings
  // the model started with (prior ratings), which have no episode.
  std::vector<std::uint64_t> observed_ids_;
  int queries_ = 0;    // questions put to the expert (an undone one included)
  int withdrawn_ = 0;  // of which taken back (undo): they no longer count against the budget
  StopCounts stops_;
  LoopReport last_loop_;
  int quiet_since_ = -1;  // the first iteration of the current run of loops that asked nothing
  int fits_ = 0;
  std::function<void(int, int)> fit_progress_;
  int not_positive_definite_ = 0;
  double outcome_scale_ = 1.0;
  bool scale_fixed_ = false;
};

}  // namespace arl
