// An outcome o = phi(tau): the low-dimensional features of a trajectory the reward depends on
// (§II).
#pragma once

#include <Eigen/Core>

namespace arl {

using Outcome = Eigen::VectorXd;

}  // namespace arl
