// Discrete Dynamic Movement Primitives (Ijspeert et al. 2013; the paper's §III-B), one
// transformation system per degree of freedom sharing one phase:
//   tau z' = alpha_z (beta_z (g - y) - z) + f(x),  tau y' = z,  tau x' = -alpha_x x,
//   f(x) = alpha_z beta_z x sum_i psi_i(x) w_i / sum_i psi_i(x),  psi_i = exp(-h_i (x - c_i)^2).
// Scaling f by alpha_z beta_z puts the weights in the units of y (a weight w shifts the attractor
// by about w x): exploration noise on omega then reads directly in radians or metres.
// The weights omega are the policy parameters: dofs x basis functions, dof-major.
#pragma once

#include <Eigen/Core>

namespace arl {

struct DmpParameters {
  int basis_functions = 20;
  double duration = 1.0;  // tau, seconds
  double alpha_z = 25.0;
  double beta_z = 25.0 / 4.0;  // critically damped
  double alpha_x = 2.0;        // phase decay; x(tau) = exp(-alpha_x)
  double overlap = 0.5;        // psi_i(c_{i+1}) = overlap
};

// A desired trajectory sampled every time step: rows are time, columns are degrees of freedom.
struct DmpTrajectory {
  double time_step = 0.0;
  Eigen::MatrixXd position;
  Eigen::MatrixXd velocity;
  Eigen::MatrixXd acceleration;
};

class Dmp {
 public:
  Dmp(int dofs, DmpParameters parameters);

  int dofs() const { return dofs_; }
  int parameterCount() const { return dofs_ * parameters_.basis_functions; }
  const DmpParameters& parameters() const { return parameters_; }
  const Eigen::VectorXd& centres() const { return centres_; }
  const Eigen::VectorXd& widths() const { return widths_; }

  // Normalised basis activations psi_i(x) / sum_j psi_j(x) at phase x.
  Eigen::VectorXd basis(double phase) const;

  // Integrates from rest at `start` toward `goal` with weights omega (dofs * basis, dof-major),
  // with steps of dt (semi-implicit Euler), for duration / dt steps; returns steps + 1 rows.
  DmpTrajectory integrate(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                          const Eigen::VectorXd& omega, double dt) const;

 private:
  int dofs_;
  DmpParameters parameters_;
  Eigen::VectorXd centres_;
  Eigen::VectorXd widths_;
};

}  // namespace arl
