// Episodic contextual Relative Entropy Policy Search (§III-A, Table I; Peters et al. 2010).
// Minimises the dual
//   g(eta, v) = eta eps + v^T phi_hat + eta log(1/N sum_i exp((R_i - v^T phi(s_i)) / eta))
// with NLopt L-BFGS and analytic gradients (log-sum-exp shifted by its maximum), weights the
// samples by w_i ∝ exp((R_i - v^T phi(s_i)) / eta) and fits N(a + A phi(s), Sigma) by weighted
// maximum likelihood. The dual bounds the KL of the weights to the sampling distribution by eps;
// the KL between successive Gaussians can be much larger, so a bounded step optionally
// interpolates the fit back toward the old policy until KL(new || old) <= eps.
#pragma once

#include <vector>

#include "services/policy_search/policy_learner.h"

namespace arl {

struct RepsOptions {
  double epsilon = 1.0;
  bool diagonal_covariance = true;  // a full Sigma from N << dim samples is rank-deficient
  double min_std = 1e-3;            // floor on the policy's standard deviation
  bool bounded_step = false;
  double ridge = 1e-6;  // regularises the contextual gain fit
};

// The dual g and its gradient at (eta, v), for tests and for the optimiser.
struct RepsDual {
  double value = 0.0;
  double d_eta = 0.0;
  Eigen::VectorXd d_v;
};
RepsDual repsDual(double eta, const Eigen::VectorXd& v, const Eigen::VectorXd& rewards,
                  const Eigen::MatrixXd& features /* N x c */, double epsilon);

class Reps final : public PolicyLearner {
 public:
  Reps(GaussianPolicy initial, RepsOptions options);
  std::string name() const override { return "REPS"; }
  const GaussianPolicy& policy() const override { return policy_; }
  UpdateReport update(const std::vector<Sample>& samples) override;

  // The normalised sample weights of the last update.
  const Eigen::VectorXd& weights() const { return weights_; }

 private:
  GaussianPolicy policy_;
  RepsOptions options_;
  Eigen::VectorXd weights_;
};

}  // namespace arl
