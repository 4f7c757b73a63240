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

}  // namespace arl
