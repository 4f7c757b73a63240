#include "services/reward_model/acquisition_function.h"

#include <stdexcept>

namespace arl {

Eigen::Index argmaxEligible(const Eigen::VectorXd& values, const std::vector<bool>& eligible) {
  if (static_cast<Eigen::Index>(eligible.size()) != values.size()) {
    throw std::invalid_argument("argmaxEligible: " + std::to_string(eligible.size()) +
                                " flags for " + std::to_string(values.size()) + " values");
  }
  Eigen::Index best = -1;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!eligible[static_cast<std::size_t>(i)]) continue;
    if (best < 0 || values[i] > values[best]) best = i;
  }
  return best;
}

Eigen::Index AcquisitionFunction::nominate(const Prediction& posterior,
                                           const AcquisitionContext& context,
                                           const std::vector<bool>& eligible) {
  return argmaxEligible(utility(posterior, context), eligible);
}

}  // namespace arl
