// Expected Improvement (§III-D b): EI(o) = (mu - f(o*) - xi) Phi(M) + sigma rho(M),
// M = (mu - f(o*) - xi) / sigma, and 0 where sigma = 0 (as the paper defines it).
#pragma once

#include "services/reward_model/acquisition_function.h"

namespace arl {

class ExpectedImprovement final : public AcquisitionFunction {
 public:
  explicit ExpectedImprovement(double xi = 0.01) : xi_(xi) {}
  std::string name() const override { return "EI"; }
  Eigen::VectorXd utility(const Prediction& posterior,
                          const AcquisitionContext& context) const override;

 private:
  double xi_;
};

}  // namespace arl
