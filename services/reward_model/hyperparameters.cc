#include "services/reward_model/hyperparameters.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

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

double HyperPrior::logDensity(const Hyperparameters& theta, Eigen::VectorXd* gradient) const {
  const Eigen::Index np = 2 + theta.length_scales.size();
  if (gradient) gradient->setZero(np);
  if (!enabled) return 0.0;
  double value = 0.0;
  // d/d(log x) of -(log x - log m)^2 / (2 s^2) is -(log x - log m) / s^2.
  auto term = [&](double x, double median, double log_sd, Eigen::Index index) {
    const double z = std::log(x) - std::log(median);
    value -= 0.5 * z * z / (log_sd * log_sd);
    if (gradient) (*gradient)[index] = -z / (log_sd * log_sd);
  };
  term(theta.signal_std, signal_std, signal_log_sd, 0);
  for (Eigen::Index i = 0; i < theta.length_scales.size(); ++i) {
    term(theta.length_scales[i], length_scale, length_log_sd, 1 + i);
  }
  term(theta.noise_std, noise_std, noise_log_sd, np - 1);
  return value;
}

void HyperPrior::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const double values[] = {signal_std,    signal_log_sd, length_scale,
                           length_log_sd, noise_std,     noise_log_sd};
  const char* names[] = {"signal_std",    "signal_log_sd", "length_scale",
                         "length_log_sd", "noise_std",     "noise_log_sd"};
  for (int i = 0; i < 6; ++i) {
    if (!positive(values[i])) {
      throw std::invalid_argument(std::string("hyperprior ") + names[i] +
                                  " must be finite and > 0, got " + std::to_string(values[i]));
    }
  }
}

}  // namespace arl
