// GP-UCB (§III-D c, Srinivas et al.): u(o) = mu(o) + sqrt(v gamma_t) sigma(o),
// gamma_t = 2 log(t^(d/2+2) pi^2 / (3 delta)). t = n + 1, so the schedule is defined with D empty.
#pragma once

#include "services/reward_model/acquisition_function.h"

namespace arl {

class UpperConfidenceBound final : public AcquisitionFunction {
 public:
  explicit UpperConfidenceBound(double v = 1.0, double delta = 0.1);
  std::string name() const override { return "UCB"; }
  Eigen::VectorXd utility(const Prediction& posterior,
                          const AcquisitionContext& context) const override;
  // gamma_t for n ratings in d dimensions.
  double gamma(int ratings, int outcome_dim) const;

 private:
  double v_;
  double delta_;
};

}  // namespace arl
