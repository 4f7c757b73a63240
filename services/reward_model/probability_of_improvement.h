// Probability of Improvement (§III-D a): PI(o) = Phi((mu(o) - f(o*) - xi) / sigma(o)).
#pragma once

#include "services/reward_model/acquisition_function.h"

namespace arl {

class ProbabilityOfImprovement final : public AcquisitionFunction {
 public:
  explicit ProbabilityOfImprovement(double xi = 0.01) : xi_(xi) {}
  std::string name() const override { return "PI"; }
  Eigen::VectorXd utility(const Prediction& posterior,
                          const AcquisitionContext& context) const override;

 private:
  double xi_;
};

}  // namespace arl
