// Conversions between the algorithm library's value types and the DDS wire types, in one place.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "arl.h"
#include "sim/task.h"

namespace arl {

dds::DisplayTrajectory toWire(const Trajectory& t);
Trajectory fromWire(const dds::DisplayTrajectory& t);

std::vector<double> toWire(const Eigen::VectorXd& v);
Eigen::VectorXd fromWire(const std::vector<double>& v);
// Row `i` of a row-major block of `dim`-long vectors; throws if out of range.
Eigen::VectorXd slice(const std::vector<double>& flat, std::size_t i, std::size_t dim);

}  // namespace arl
