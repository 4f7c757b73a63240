#include "services/reward_model/expected_improvement.h"

#include "services/reward_model/normal.h"

namespace arl {

Eigen::VectorXd ExpectedImprovement::utility(const Prediction& posterior,
                                             const AcquisitionContext& context) const {
  const Eigen::VectorXd sigma = posterior.stddev();
  Eigen::VectorXd u(sigma.size());
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    if (sigma[i] <= 0.0) {
      u[i] = 0.0;
      continue;
    }
    const double gain = posterior.mean[i] - context.incumbent - xi_;
    const double m = gain / sigma[i];
    u[i] = gain * normalCdf(m) + sigma[i] * normalPdf(m);
  }
  return u;
}

}  // namespace arl
