#include "services/reward_model/probability_of_improvement.h"

#include "services/reward_model/normal.h"

namespace arl {

Eigen::VectorXd ProbabilityOfImprovement::utility(const Prediction& posterior,
                                                  const AcquisitionContext& context) const {
  const Eigen::VectorXd sigma = posterior.stddev();
  Eigen::VectorXd u(sigma.size());
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double gain = posterior.mean[i] - context.incumbent - xi_;
    // With sigma = 0 the improvement is certain or impossible.
    u[i] = sigma[i] > 0.0 ? normalCdf(gain / sigma[i]) : (gain > 0.0 ? 1.0 : 0.0);
  }
  return u;
}

}  // namespace arl
