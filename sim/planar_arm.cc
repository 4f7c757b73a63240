#include "sim/planar_arm.h"

#include <cmath>
#include <stdexcept>

namespace arl {
namespace {

constexpr double kPi = 3.141592653589793;

}  // namespace

PlanarArm::PlanarArm(const OdeWorld& sim, const Eigen::VectorXd& lengths, double link_mass,
                     const Eigen::VectorXd& start, const Eigen::Vector2d& base, double max_torque)
    : lengths_(lengths), start_(start) {
  const int n = static_cast<int>(lengths.size());
  if (start.size() != n) throw std::invalid_argument("PlanarArm: one start angle per link");
  double angle = 0.0;
  Eigen::Vector2d at = base;
  for (int i = 0; i < n; ++i) {
    const double l = lengths[i];
    angle += start[i];
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d centre = at + 0.5 * l * dir;
    dBodyID b = dBodyCreate(sim.world());
    dMass mass;
    dMassSetBoxTotal(&mass, link_mass, l, 0.05, 0.05);
    dBodySetMass(b, &mass);
    dBodySetPosition(b, centre.x(), centre.y(), 0.0);
    dMatrix3 r;
    dRFromAxisAndAngle(r, 0, 0, 1, angle);
    dBodySetRotation(b, r);
    dJointID h = dJointCreateHinge(sim.world(), sim.joints());
    dJointAttach(h, b, i == 0 ? nullptr : bodies_.back());  // body1 = child: + angle is CCW
    dJointSetHingeAnchor(h, at.x(), at.y(), 0.0);
    dJointSetHingeAxis(h, 0, 0, 1);
    // The servo reaches its command exactly while the torque it needs stays below this limit.
    dJointSetHingeParam(h, dParamFMax, max_torque);
    bodies_.push_back(b);
    hinges_.push_back(h);
    at += l * dir;
  }
  start_tip_ = at;
  raw_previous_ = Eigen::VectorXd::Zero(n);
  unwrapped_ = Eigen::VectorXd::Zero(n);
  q_ = Eigen::VectorXd::Zero(n);
}

Eigen::Vector2d PlanarArm::tip() const {
  dVector3 p;
  dBodyGetRelPointPos(bodies_.back(), 0.5 * lengths_[lengths_.size() - 1], 0, 0, p);
  return Eigen::Vector2d(p[0], p[1]);
}

const Eigen::VectorXd& PlanarArm::sense() {
  for (int i = 0; i < links(); ++i) {
    // Hinge angles read zero in the configuration the joints were attached in: the start.
    const double raw = dJointGetHingeAngle(hinges_[static_cast<std::size_t>(i)]);
    unwrapped_[i] += std::remainder(raw - raw_previous_[i], 2.0 * kPi);
    raw_previous_[i] = raw;
    q_[i] = start_[i] + unwrapped_[i];
  }
  return q_;
}

void PlanarArm::drive(const Eigen::VectorXd& feed_forward, const Eigen::VectorXd& target,
                      double kp) {
  for (int i = 0; i < links(); ++i) {
    const double command = feed_forward[i] + kp * (target[i] - q_[i]);
    dJointSetHingeParam(hinges_[static_cast<std::size_t>(i)], dParamVel, command);
  }
}

}  // namespace arl
