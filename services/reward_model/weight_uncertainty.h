// A query rule on the policy update (issue 17; the design is this project's): how much of the
// ranking REPS relies on a rating would put right. REPS weighs this iteration's samples by the
// order and spacing of the rewards it is given (it is invariant to their affine changes); the
// policy search gives it mu, the GP's posterior mean, where the truth f ~ N(mu, Sigma) would
// weigh the samples by w(f) (sample_weights.h). The share of the true weights' contrast that a
// reward vector g orders the wrong way is
//   E(g; f) = sum_{j<k} |w_j(f) - w_k(f)| psi(g_j - g_k, f_j - f_k) / sum_{j<k} |w_j(f) - w_k(f)|
// with psi = 1 for opposite signs, 1/2 for a tie in g, 0 otherwise. The update's expected error,
// and its expectation after a rating y_i = f_i + noise of sample i, are
//   U   = E_f E(mu; f)
//   U_i = E_{f,y} E(mu'_i(y); f),   mu'_i(y) = mu + Sigma_.i (y - mu_i) / (Sigma_ii + beta)
// (mu'_i is the GP's own update with theta fixed), and the value of asking about sample i is
//   u_i = U - U_i,
// a share of the weight contrast (0..1). Both expectations are taken over the same M draws of
// (f, y): common random numbers, so the rule is deterministic and the difference has little Monte
// Carlo noise. The rule asks about the sample with the largest u while it exceeds the threshold.
// Properties (update_rule_test): u does not depend on the rewards' units; a flat posterior mean
// with an unknown slope is worth asking about however far the policy has contracted; a rating
// whose noise drowns the differences it should resolve orders the samples at random, puts
// nothing right, and is not asked for.
#pragma once

#include "services/reward_model/update_rule.h"

namespace arl {

class WeightUncertainty final : public UpdateRule {
 public:
  static constexpr int kDraws = 512;  // M
  // epsilon: REPS's KL bound, as the policy search uses it. Throws on epsilon <= 0 or a
  // threshold < 0.
  WeightUncertainty(double epsilon, double threshold);
  std::string name() const override { return "WEIGHT_UNCERTAINTY"; }
  Eigen::VectorXd value(const RewardModel& model, const Eigen::MatrixXd& batch) const override;
  double threshold() const override { return threshold_; }

  // E(g; f) given w(f), as above (0 when the truth's weights are all equal).
  static double orderError(const Eigen::VectorXd& g, const Eigen::VectorXd& f,
                           const Eigen::VectorXd& true_weights);

 private:
  double epsilon_;
  double threshold_;
};

}  // namespace arl
