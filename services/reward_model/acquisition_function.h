// Acquisition functions u(o) over candidate outcomes (the paper's §III-D, after Hoffman et al.).
// The acquisition algorithm nominates o+ = argmax u(o) among the outcomes seen so far.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "services/reward_model/reward_model.h"

namespace arl {

struct AcquisitionContext {
  double incumbent = 0.0;  // f(o*): the value of the best sample in D
  int ratings = 0;         // n = |D|
  int outcome_dim = 1;     // d = dim(o)
};

class AcquisitionFunction {
 public:
  virtual ~AcquisitionFunction() = default;
  virtual std::string name() const = 0;

  // u(o_i) for every candidate, from the posterior mean and latent std.
  virtual Eigen::VectorXd utility(const Prediction& posterior,
                                  const AcquisitionContext& context) const = 0;

  // The nominee o+ among the candidates with eligible[i] (or -1 if none is eligible). The
  // default is the argmax of utility(), first index on ties; portfolios override it.
  virtual Eigen::Index nominate(const Prediction& posterior, const AcquisitionContext& context,
                                const std::vector<bool>& eligible);

  // Called after the last nominee was rated and the model updated, with the posterior over the
  // same candidates. Portfolios (GP-Hedge) credit their members here; a nomination that ended
  // the loop without a query is never credited.
  virtual void observe(const Prediction& updated) { (void)updated; }
};

// argmax over the eligible entries; -1 if there are none.
Eigen::Index argmaxEligible(const Eigen::VectorXd& values, const std::vector<bool>& eligible);

}  // namespace arl
