#include "sim/dmp.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace arl {

Dmp::Dmp(int dofs, DmpParameters parameters) : dofs_(dofs), parameters_(parameters) {
  const int b = parameters_.basis_functions;
  if (dofs <= 0) throw std::invalid_argument("Dmp: dofs must be > 0, got " + std::to_string(dofs));
  if (b < 2)
    throw std::invalid_argument("Dmp: need at least 2 basis functions, got " + std::to_string(b));
  if (!(parameters_.duration > 0.0)) throw std::invalid_argument("Dmp: duration must be > 0");
  if (!(parameters_.overlap > 0.0 && parameters_.overlap < 1.0)) {
    throw std::invalid_argument("Dmp: overlap must be in (0, 1)");
  }
  // Centres evenly spaced in time, mapped through the phase; widths so that neighbours meet at
  // `overlap` (the last copies its neighbour's).
  centres_.resize(b);
  for (int i = 0; i < b; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(b - 1);
    centres_[i] = std::exp(-parameters_.alpha_x * t);
  }
  widths_.resize(b);
  for (int i = 0; i + 1 < b; ++i) {
    const double gap = centres_[i + 1] - centres_[i];
    widths_[i] = -std::log(parameters_.overlap) / (gap * gap);
  }
  widths_[b - 1] = widths_[b - 2];
}

Eigen::VectorXd Dmp::basis(double phase) const {
  const Eigen::ArrayXd psi = (-widths_.array() * (phase - centres_.array()).square()).exp();
  const double sum = psi.sum();
  return sum > 1e-300 ? Eigen::VectorXd(psi / sum) : Eigen::VectorXd::Zero(psi.size());
}

DmpTrajectory Dmp::integrate(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                             const Eigen::VectorXd& omega, double dt) const {
  if (start.size() != dofs_ || goal.size() != dofs_) {
    throw std::invalid_argument("Dmp::integrate: start and goal need " + std::to_string(dofs_) +
                                " values");
  }
  if (omega.size() != parameterCount()) {
    throw std::invalid_argument("Dmp::integrate: omega has " + std::to_string(omega.size()) +
                                " weights, expected " + std::to_string(parameterCount()));
  }
  if (!(dt > 0.0)) throw std::invalid_argument("Dmp::integrate: dt must be > 0");
  const double tau = parameters_.duration;
  const int steps = static_cast<int>(std::lround(tau / dt));
  const int b = parameters_.basis_functions;
  const double k = parameters_.alpha_z * parameters_.beta_z;
  const Eigen::Map<const Eigen::MatrixXd> w(omega.data(), b, dofs_);  // column per dof

  DmpTrajectory out;
  out.time_step = dt;
  out.position.resize(steps + 1, dofs_);
  out.velocity.resize(steps + 1, dofs_);
  out.acceleration.resize(steps + 1, dofs_);
  Eigen::VectorXd y = start;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(dofs_);
  for (int s = 0; s <= steps; ++s) {
    const double x = std::exp(-parameters_.alpha_x * s * dt / tau);  // exact phase
    const Eigen::VectorXd forcing = k * x * (w.transpose() * basis(x));
    const Eigen::VectorXd zdot =
        (parameters_.alpha_z * (parameters_.beta_z * (goal - y) - z) + forcing) / tau;
    out.position.row(s) = y.transpose();
    out.velocity.row(s) = (z / tau).transpose();
    out.acceleration.row(s) = (zdot / tau).transpose();
    z += zdot * dt;
    y += z / tau * dt;
  }
  return out;
}

}  // namespace arl
