// A planar chain of box links on hinge joints in an OdeWorld, shared by the tasks whose robot is
// a planar arm (five-link, throwing): built in its start pose, sensed as continuous joint
// angles, driven by the PD servo on ODE's implicit hinge motors (DESIGN §5):
//   velocity command of joint i = feed_forward_i + kp (target_i - q_i), within max_torque.
// Internal to sim/: it exposes ODE's types.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "sim/ode_world.h"

namespace arl {

class PlanarArm {
 public:
  // Links of the given lengths (m) and mass (kg) each, joint angles `start` (the first from +x,
  // the others relative, counter-clockwise), the first joint at `base`, in the z = 0 plane.
  PlanarArm(const OdeWorld& sim, const Eigen::VectorXd& lengths, double link_mass,
            const Eigen::VectorXd& start, const Eigen::Vector2d& base, double max_torque);

  int links() const { return static_cast<int>(bodies_.size()); }
  dBodyID link(int i) const { return bodies_[static_cast<std::size_t>(i)]; }
  // The far end of the last link, where ODE has it now.
  Eigen::Vector2d tip() const;
  // Base position of the last link's far end after building (the hand in the start pose).
  const Eigen::Vector2d& startTip() const { return start_tip_; }

  // Reads the joint angles; call once per step. ODE reports hinge angles in [-pi, pi] from the
  // pose they were attached in: each is unwrapped against the previous reading, so that a joint
  // turning past pi keeps a continuous angle (the servo and an outcome would jump 2 pi).
  const Eigen::VectorXd& sense();
  // Sets every hinge motor's velocity command from the angles of the last sense().
  void drive(const Eigen::VectorXd& feed_forward, const Eigen::VectorXd& target, double kp);

 private:
  std::vector<dBodyID> bodies_;
  std::vector<dJointID> hinges_;
  Eigen::VectorXd lengths_;
  Eigen::VectorXd start_;
  Eigen::Vector2d start_tip_;
  Eigen::VectorXd raw_previous_, unwrapped_, q_;
};

}  // namespace arl
