// The search distribution of episodic contextual policy search: the linear-Gaussian policy
// pi(omega | s) = N(a + A phi(s), Sigma) of §III-A (REPS) over control parameters omega.
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace arl {

class GaussianPolicy {
 public:
  GaussianPolicy() = default;
  // A non-contextual policy N(mean, covariance).
  GaussianPolicy(Eigen::VectorXd mean, Eigen::MatrixXd covariance);
  // A contextual policy N(mean + gain phi(s), covariance); gain is dim x context_dim.
  GaussianPolicy(Eigen::VectorXd mean, Eigen::MatrixXd gain, Eigen::MatrixXd covariance);

  int dim() const { return static_cast<int>(mean_.size()); }
  int contextDim() const { return static_cast<int>(gain_.cols()); }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::MatrixXd& gain() const { return gain_; }
  const Eigen::MatrixXd& covariance() const { return covariance_; }

  // a + A phi(s); phi may be empty for a non-contextual policy.
  Eigen::VectorXd meanFor(const Eigen::VectorXd& context) const;
  // omega ~ pi(. | s) from a generator the caller seeds (per episode, for determinism).
  Eigen::VectorXd sample(const Eigen::VectorXd& context, std::mt19937_64& rng) const;

 private:
  void validate() const;

  Eigen::VectorXd mean_;
  Eigen::MatrixXd gain_;
  Eigen::MatrixXd covariance_;
  Eigen::MatrixXd chol_;  // lower factor of the covariance
};

// KL(p || q) between two Gaussians over omega, averaged over the given contexts (columns; use
// an empty 0 x 1 matrix for non-contextual policies).
double klDivergence(const GaussianPolicy& p, const GaussianPolicy& q,
                    const Eigen::MatrixXd& contexts);

}  // namespace arl
