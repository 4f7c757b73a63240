// The policy learner of Table I, behind an interface: REPS here, Bayesian policy gradient (the
// paper's §IV-A.6) later. A learner sees samples (s_i, omega_i, R_i) and returns a new policy.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "services/policy_search/gaussian_policy.h"

namespace arl {

struct Sample {
  Eigen::VectorXd context;  // phi(s); empty for non-contextual tasks
  Eigen::VectorXd omega;
  double reward = 0.0;  // the reward model's mean mu(o), or the expert's rating (vanilla)
};

struct UpdateReport {
  double sample_kl = 0.0;  // KL of the sample weights to the sampling distribution (bounded by eps)
  double policy_kl = 0.0;  // KL(new policy || old policy), after any bounded step
  double unbounded_policy_kl = 0.0;  // the same, for the plain weighted-ML fit
  double step = 1.0;    // interpolation factor toward the fit (1 = the full weighted-ML step)
  double eta = 0.0;     // REPS temperature, in the units of the rewards
  int evaluations = 0;  // dual evaluations
  double effective_samples = 0.0;  // 1 / sum w_i^2
  // Empty when the update succeeded. Otherwise why it did not (the optimiser of the REPS dual
  // failed, say): the policy is then left exactly as it was.
  std::string failure;
};

class PolicyLearner {
 public:
  virtual ~PolicyLearner() = default;
  virtual std::string name() const = 0;
  virtual const GaussianPolicy& policy() const = 0;
  virtual UpdateReport update(const std::vector<Sample>& samples) = 0;
};

}  // namespace arl
