#include "services/reward_model/expected_policy_divergence.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "services/reward_model/sample_weights.h"

namespace arl {

ExpectedPolicyDivergence::ExpectedPolicyDivergence(double epsilon, double threshold)
    : epsilon_(epsilon), threshold_(threshold) {
  checkRuleParameters("ExpectedPolicyDivergence", epsilon, threshold);
}

Eigen::VectorXd ExpectedPolicyDivergence::value(const RewardModel& model,
                                                const Eigen::MatrixXd& batch) const {
  const Eigen::Index n = batch.cols();
  Eigen::VectorXd epd = Eigen::VectorXd::Zero(n);
  if (n < 2) return epd;
  const JointPrediction post = model.predictJoint(batch);
  const Eigen::VectorXd current = repsSampleWeights(post.mean, epsilon_).weights;
  const double beta = model.hyperparameters().noiseVariance();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double spread = std::sqrt(post.covariance(i, i) + beta);
    // r - mu_i = +-spread, so the shift of mu is +-Sigma_{.i} / spread.
    const Eigen::VectorXd shift = post.covariance.col(i) / spread;
    for (const double sign : {1.0, -1.0}) {
      const Eigen::VectorXd moved = repsSampleWeights(post.mean + sign * shift, epsilon_).weights;
      epd[i] += 0.5 * klDivergence(moved, current);
    }
  }
  return epd;
}

}  // namespace arl
