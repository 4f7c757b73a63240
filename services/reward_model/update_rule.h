// Query rules that follow the policy update instead of improvement over an incumbent (issue 17).
// PI / EI / UCB ask "is there an outcome better than the best rating?"; REPS needs something else:
// the ranking of this iteration's samples, which fixes its weights (it is invariant to any affine
// change of the rewards). A rule judges the iteration's samples jointly under the GP posterior
// and values a rating of each; the acquisition algorithm asks about the most valuable unrated
// sample while that value exceeds the rule's threshold.
#pragma once

#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "services/reward_model/reward_model.h"

namespace arl {

class UpdateRule {
 public:
  virtual ~UpdateRule() = default;
  virtual std::string name() const = 0;
  // The value of one more rating of each sample of the batch (columns, in the model's units).
  virtual Eigen::VectorXd value(const RewardModel& model, const Eigen::MatrixXd& batch) const = 0;
  // Ask only while the nominee's value exceeds this (in the rule's own units).
  virtual double threshold() const = 0;
};

// The rules' shared parameters: REPS's KL bound and the rule's threshold. Throws
// std::invalid_argument naming the rule on epsilon <= 0 or a threshold < 0.
inline void checkRuleParameters(const std::string& rule, double epsilon, double threshold) {
  if (!(epsilon > 0.0)) {
    throw std::invalid_argument(rule + ": the REPS epsilon must be > 0, got " +
                                std::to_string(epsilon));
  }
  if (!(threshold >= 0.0)) {
    throw std::invalid_argument(rule + ": the threshold must be >= 0, got " +
                                std::to_string(threshold));
  }
}

}  // namespace arl
