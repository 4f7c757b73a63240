#include "services/reward_model/upper_confidence_bound.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace arl {

UpperConfidenceBound::UpperConfidenceBound(double v, double delta) : v_(v), delta_(delta) {
  if (!(v > 0.0)) throw std::invalid_argument("GP-UCB: v must be > 0, got " + std::to_string(v));
  if (!(delta > 0.0 && delta < 1.0)) {
    throw std::invalid_argument("GP-UCB: delta must be in (0, 1), got " + std::to_string(delta));
  }
}

double UpperConfidenceBound::gamma(int ratings, int outcome_dim) const {
  constexpr double kPi2 = 9.869604401089358;
  const double t = static_cast<double>(ratings) + 1.0;
  const double d = static_cast<double>(outcome_dim);
  return 2.0 * ((d / 2.0 + 2.0) * std::log(t) + std::log(kPi2 / (3.0 * delta_)));
}

Eigen::VectorXd UpperConfidenceBound::utility(const Prediction& posterior,
                                              const AcquisitionContext& context) const {
  const double kappa = std::sqrt(v_ * gamma(context.ratings, context.outcome_dim));
  return posterior.mean + kappa * posterior.stddev();
}

}  // namespace arl
