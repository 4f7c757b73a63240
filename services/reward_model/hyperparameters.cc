#include "services/reward_model/hyperparameters.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace arl {

void Hyperparameters::validate(int outcome_dim) const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(signal_std)) {
    throw std::invalid_argument("signal_std (theta0) must be finite and > 0, got " +
                                std::to_string(signal_std));
  }
  if (!positive(noise_std)) {
    throw std::invalid_argument("noise_std (sqrt(beta)) must be finite and > 0, got " +
                                std::to_string(noise_std));
  }
  if (length_scales.size() != 1 && length_scales.size() != outcome_dim) {
    throw std::invalid_argument("length_scales must have 1 or " + std::to_string(outcome_dim) +
                                " entries, got " + std::to_string(length_scales.size()));
  }
  for (Eigen::Index i = 0; i < length_scales.size(); ++i) {
    if (!positive(length_scales[i])) {
      throw std::invalid_argument("length_scales[" + std::to_string(i) +
                                  "] (theta1) must be finite and > 0");
    }
  }
}

std::string Hyperparameters::toString() const {
  std::ostringstream s;
  s << "theta0=" << signal_std << " theta1=[";
  for (Eigen::Index i = 0; i < length_scales.size(); ++i) s << (i ? " " : "") << length_scales[i];
  s << "] sqrt(beta)=" << noise_std;
  return s.str();
}

}  // namespace arl
