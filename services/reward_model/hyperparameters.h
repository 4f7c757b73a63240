// The GP hyperparameters theta = {theta0, theta1, beta} of §II-A and the box the fit searches.
#pragma once

#include <string>

#include <Eigen/Core>

namespace arl {

struct Hyperparameters {
  double signal_std = 1.0;        // theta0
  Eigen::VectorXd length_scales;  // theta1: one entry (isotropic, the paper) or one per dimension
  double noise_std = 1.0;         // sqrt(beta)

  // theta with one length scale for every outcome dimension (the paper's kernel).
  static Hyperparameters isotropic(double signal_std, double length_scale, double noise_std) {
    return Hyperparameters{signal_std, Eigen::VectorXd::Constant(1, length_scale), noise_std};
  }

  double noiseVariance() const { return noise_std * noise_std; }
  bool isotropic() const { return length_scales.size() == 1; }
  // Throws std::invalid_argument naming the offending value.
  void validate(int outcome_dim) const;
  std::string toString() const;
};

// Bounds of the hyperparameter fit, in natural units (the fit itself works in log space).
struct HyperparameterBounds {
  double min_signal_std = 1e-3;
  double max_signal_std = 1e4;
  double min_length_scale = 1e-3;
  double max_length_scale = 1e3;
  double min_noise_std = 1e-3;
  double max_noise_std = 1e4;
};

// A log-normal hyperprior on theta for a maximum-a-posteriori fit (a departure from the paper's
// maximum likelihood, DESIGN §4): log theta ~ N(log median, log_sd^2) per parameter. With one or
// two ratings the likelihood alone runs the length scale to a bound and the noise to zero or to
// everything; the prior keeps the fit where a belief about the task and the rater puts it until
// the data say otherwise. Medians are in the units the model sees (standardised rewards and
// outcomes in the shipped recipe), so the same prior means the same thing on every task.
struct HyperPrior {
  bool enabled = false;
  double signal_std = 1.0;  // median of theta0
  double signal_log_sd = 1.0;
  double length_scale = 1.0;  // median of every theta1 entry
  double length_log_sd = 1.0;
  double noise_std = 0.02;  // median of sqrt(beta)
  double noise_log_sd = 0.5;

  // log p(theta) up to a constant; with `gradient`, also d/d(log parameters), ordered as
  // RewardModel::logMarginalLikelihood orders them. 0 (and a zero gradient) when disabled.
  double logDensity(const Hyperparameters& theta, Eigen::VectorXd* gradient) const;
  // Throws std::invalid_argument naming the offending value.
  void validate() const;
};

}  // namespace arl
