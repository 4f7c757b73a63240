// The Gaussian-process reward model p(R | o, D) of §II-A (equations of "Active Reward Learning"):
//   R(o) = f(o) + eta,  eta ~ N(0, beta),  f ~ GP(m, k),  k(o, o') = theta0^2 exp(-|o - o'|^2 / (2
//   theta1^2)) mu(o) = m + k^T K^-1 (R - m),  sigma^2(o) = k(o, o) - k^T K^-1 k,  K = [k(o_i, o_j)]
//   + beta I.
// k is the paper's squared exponential or, as an option, Matern 5/2 (kernel.h).
// sigma is the latent (noise-free) std; the acquisition threshold sigma / sqrt(beta) > lambda needs
// it. Adding one rating with fixed hyperparameters extends the Cholesky factor by one row, O(n^2).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "services/reward_model/hyperparameters.h"
#include "services/reward_model/kernel.h"
#include "services/reward_model/outcome.h"

namespace arl {

// Joint posterior of f at a batch of outcomes: what rules on the ranking of a batch need.
struct JointPrediction {
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;  // latent: Cov[f(o_i), f(o_j)], without the noise beta
};

// Predictive posterior for a batch of outcomes.
struct Prediction {
  Eigen::VectorXd mean;
  Eigen::VectorXd variance;  // latent variance sigma^2(o), without the noise beta
  Eigen::VectorXd stddev() const { return variance.cwiseMax(0.0).cwiseSqrt(); }
};

enum class PriorMean {
  kZero,      // m = 0, as in the paper
  kDataMean,  // m = mean rating of D: rewards are modelled around their mean
};

class RewardModel {
 public:
  RewardModel(int outcome_dim, Hyperparameters hyperparameters,
              PriorMean prior_mean = PriorMean::kZero,
              KernelKind kernel = KernelKind::kSquaredExponential);

  int outcomeDim() const { return outcome_dim_; }
  int size() const { return static_cast<int>(ratings_.size()); }
  const Hyperparameters& hyperparameters() const { return hyperparameters_; }
  PriorMean priorMean() const { return prior_mean_; }
  KernelKind kernel() const { return kernel_; }
  // Columns are the rated outcomes o_1..o_n.
  const Eigen::MatrixXd& outcomes() const { return outcomes_; }
  const Eigen::VectorXd& ratings() const { return ratings_; }

  // Adds (o, R) to D: an O(n^2) Cholesky row append. Throws on a wrong dimension or a
  // non-finite value, leaving the model unchanged.
  void addRating(const Outcome& outcome, double rating);
  // An expert's amendment of the i-th rating (0-based, in the order added): the new value
  // replaces the old one (K is unchanged, only alpha is solved again: O(n^2)).
  void replaceRating(int i, double rating);
  // An expert's undo of the i-th rating: the observation leaves D (K refactorised, O(n^3)).
  void removeRating(int i);

  // Replaces theta and refactorises K (O(n^3)).
  void setHyperparameters(const Hyperparameters& hyperparameters);

  // Posterior at each column of `outcomes` (d x m).
  Prediction predict(const Eigen::MatrixXd& outcomes) const;
  // Mean and full latent covariance k(O*, O*) - k*^T K^-1 k* at the columns (d x m): O(n m^2).
  JointPrediction predictJoint(const Eigen::MatrixXd& outcomes) const;

  // log p(R | O, theta) of D under the current hyperparameters.
  double logMarginalLikelihood() const;
  // log p(R | O, theta) for any theta; with `gradient`, also d/d(log parameters), ordered
  // [log theta0, log theta1 (1 or d entries), log sqrt(beta)]. Returns -inf if K is not
  // positive definite even with jitter.
  double logMarginalLikelihood(const Hyperparameters& theta, Eigen::VectorXd* gradient) const;

  // log p(R | O, theta) + log p(theta) at the current theta (the MAP objective).
  double logPosterior(const HyperPrior& prior) const;

  struct FitResult {
    double log_marginal_likelihood = 0.0;
    double log_posterior = 0.0;  // the objective: likelihood plus log prior (if any)
    int evaluations = 0;
    int not_positive_definite = 0;  // evaluations where K was not positive definite
    int restarts = 0;
  };
  // Maximises the log marginal likelihood (plus log p(theta) if `prior` is enabled: a MAP fit)
  // with NLopt L-BFGS in log space within `bounds`, from the current theta and `restarts`
  // random starts drawn uniformly in the log box from `seed`. Keeps the best.
  // `progress`, if set, is called after each evaluation of the objective with the count so far
  // (a caller may log a slow fit; the crash tests die inside one).
  FitResult fitHyperparameters(const HyperparameterBounds& bounds, int restarts, std::uint64_t seed,
                               const HyperPrior& prior = HyperPrior{},
                               const std::function<void(int evaluations)>& progress = {});

 private:
  double priorMeanValue() const;
  Eigen::Block<const Eigen::MatrixXd> factor() const {
    return chol_.topLeftCorner(ratings_.size(), ratings_.size());
  }
  void refactorise();
  void solveAlpha();

  int outcome_dim_;
  Hyperparameters hyperparameters_;
  PriorMean prior_mean_;
  KernelKind kernel_;
  Eigen::MatrixXd outcomes_;  // d x n
  Eigen::VectorXd ratings_;   // n
  // L (lower, L L^T = K) in the top-left n x n corner of a buffer with room to grow.
  Eigen::MatrixXd chol_;
  Eigen::VectorXd alpha_;  // K^-1 (R - m)
  double jitter_ = 0.0;    // added to the diagonal when K needed it
};

}  // namespace arl
