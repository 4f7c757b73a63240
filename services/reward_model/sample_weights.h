// The weights episodic REPS gives a batch of samples (§III-A, Table I), as the query rules on the
// policy update need them: w_i ∝ exp(R_i / eta), with eta the minimiser of the dual
//   g(eta) = eta eps + eta log(1/N sum_i exp(R_i / eta)).
// Its stationarity condition is KL(w || uniform) = eps, monotone in eta, so eta is found by
// bisection in log eta; no optimiser or policy is needed. Non-contextual: the query rules judge
// the iteration's samples as REPS weighs them without a baseline V(s).
#pragma once

#include <Eigen/Core>

namespace arl {

struct SampleWeights {
  Eigen::VectorXd weights;  // normalised, sum 1
  double eta = 0.0;         // 0: the bound allows all mass on the best samples
};

// Throws std::invalid_argument on an empty batch, a non-finite reward or eps <= 0.
SampleWeights repsSampleWeights(const Eigen::VectorXd& rewards, double epsilon);

// KL(p || q) = sum_i p_i log(p_i / q_i) over normalised weights (terms with p_i = 0 are 0).
double klDivergence(const Eigen::VectorXd& p, const Eigen::VectorXd& q);

}  // namespace arl
