// Expected policy divergence (EPD; Daniel et al., Autonomous Robots 2015, the paper's follow-up),
// as reconstructed in shared/reference/epd-baselines-preferences-async.md §1.2 for REPS: with
// w~ = the REPS weights of the iteration's samples under mu_D, and for a hypothetical rating r of
// sample i at mu_i +- s_i (s_i = sqrt(sigma_i^2 + beta), the spread of a rating),
//   mu'_j   = mu_j + Sigma_ji (r - mu_i) / (Sigma_ii + beta)   (the GP's rank-1 update, fixed
//   theta) EPD(i)  = 1/2 sum_{r = mu_i +- s_i} KL(w(mu') || w~)
// the expected change of the update a rating of i would cause, in nats. Ask while max EPD >
// threshold (0.1 in the public reimplementation of Olsthoorn, 2016). A common shift of mu moves no
// weight (REPS is shift-invariant), but REPS also rescales: where the iteration's outcomes lie
// within one length scale, EPD follows the change of their *relative* spacing, which need not
// vanish (update_rule_test). WeightUncertainty asks the same question without a hypothetical.
#pragma once

#include "services/reward_model/update_rule.h"

namespace arl {

class ExpectedPolicyDivergence final : public UpdateRule {
 public:
  // epsilon: REPS's KL bound. Throws on epsilon <= 0 or a threshold < 0.
  ExpectedPolicyDivergence(double epsilon, double threshold);
  std::string name() const override { return "EPD"; }
  Eigen::VectorXd value(const RewardModel& model, const Eigen::MatrixXd& batch) const override;
  double threshold() const override { return threshold_; }

 private:
  double epsilon_;
  double threshold_;
};

}  // namespace arl
