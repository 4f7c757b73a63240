#include "services/common/convert.h"

#include <stdexcept>
#include <string>

namespace arl {

dds::DisplayTrajectory toWire(const Trajectory& t) {
  dds::DisplayTrajectory w;
  w.duration(t.duration);
  w.frame_count(static_cast<uint32_t>(t.joint_angles.rows()));
  w.joint_count(static_cast<uint32_t>(t.joint_angles.cols()));
  std::vector<double> joints, ee;
  for (Eigen::Index f = 0; f < t.joint_angles.rows(); ++f) {
    for (Eigen::Index j = 0; j < t.joint_angles.cols(); ++j) joints.push_back(t.joint_angles(f, j));
  }
  for (Eigen::Index f = 0; f < t.end_effector.rows(); ++f) {
    for (Eigen::Index j = 0; j < t.end_effector.cols(); ++j) ee.push_back(t.end_effector(f, j));
  }
  w.joint_angles(std::move(joints));
  w.end_effector(std::move(ee));
  return w;
}

Trajectory fromWire(const dds::DisplayTrajectory& w) {
  Trajectory t;
  t.duration = w.duration();
  const Eigen::Index frames = w.frame_count(), joints = w.joint_count();
  if (static_cast<Eigen::Index>(w.joint_angles().size()) != frames * joints ||
      static_cast<Eigen::Index>(w.end_effector().size()) != frames * 2) {
    throw std::invalid_argument("DisplayTrajectory: sizes do not match frame and joint counts");
  }
  t.joint_angles.resize(frames, joints);
  t.end_effector.resize(frames, 2);
  for (Eigen::Index f = 0; f < frames; ++f) {
    for (Eigen::Index j = 0; j < joints; ++j)
      t.joint_angles(f, j) = w.joint_angles()[f * joints + j];
    for (Eigen::Index j = 0; j < 2; ++j) t.end_effector(f, j) = w.end_effector()[f * 2 + j];
  }
  return t;
}

std::vector<double> toWire(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::VectorXd fromWire(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

Eigen::VectorXd slice(const std::vector<double>& flat, std::size_t i, std::size_t dim) {
  if ((i + 1) * dim > flat.size()) {
    throw std::invalid_argument("slice: row " + std::to_string(i) + " of " + std::to_string(dim) +
                                " values is past the end of " + std::to_string(flat.size()));
  }
  return Eigen::Map<const Eigen::VectorXd>(flat.data() + i * dim, static_cast<Eigen::Index>(dim));
}

}  // namespace arl
