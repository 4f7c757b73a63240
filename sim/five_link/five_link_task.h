// The paper's "Five Link Via Point Task" (§IV-A): a planar arm of hinge-jointed links simulated
// in ODE, DMP joint trajectories (20 basis functions per joint, fixed goal) tracked by a PD
// controller (ODE hinge motors). The end effector should pass the target p_g at the via time t_v.
//   outcome o = joint angles at t_v (joint space: the GP must learn the forward kinematics)
//   ground truth R = 1000 - 100 |p_ee(t_v) - p_g|
#pragma once

#include <vector>

#include "sim/dmp.h"
#include "sim/task.h"

namespace arl {

struct FiveLinkOptions {
  int links = 5;
  double link_length = 1.0;  // m
  double link_mass = 1.0;    // kg
  Eigen::Vector2d target{4.0, 2.5};
  double via_time = 0.5;     // s
  double duration = 1.0;     // s
  double time_step = 0.001;  // s
  int basis_functions = 20;  // per joint
  // PD servo: ODE's hinge motor drives each joint at q'_d + kp (q_d - q) within max_torque.
  double kp = 50.0;  // 1/s
  // High enough that the servo tracks the DMP at the configs' exploration: at an initial std of
  // 1.5 the DMP asks the base joint for up to ~460 rad/s^2 at t = 0, against ~42 kg m^2 of arm
  // (~20 kN m). The old 1000 N m saturated from t = 0 (worst-joint error 0.55 rad on average at
  // t_v); a lab modelling its own motors sets its limit here (docs/DESIGN.md).
  double max_torque = 1e5;  // N m
  Eigen::VectorXd start;    // joint angles; empty = all zero
  Eigen::VectorXd goal;     // DMP goal; empty = start
};

class FiveLinkTask final : public Task {
 public:
  explicit FiveLinkTask(FiveLinkOptions options);
  std::string name() const override { return "five_link"; }
  int parameterDim() const override { return dmp_.parameterCount(); }
  int outcomeDim() const override { return options_.links; }
  Rollout execute(const Eigen::VectorXd& omega, const Eigen::VectorXd& context,
                  std::uint64_t seed) const override;
  // R = 1000 - 100 |FK(q(t_v)) - p_g| of the measured joint angles at t_v (the outcome).
  std::optional<double> groundTruth(const Outcome& outcome) const override;
  // Drawn in five_link_scene.cc (sim/scene.h).
  Scene scene(const Trajectory& trajectory) const override;

  const FiveLinkOptions& options() const { return options_; }
  // Planar forward kinematics of the end effector for relative joint angles q.
  Eigen::Vector2d endEffector(const Eigen::VectorXd& q) const;
  // The hand-coded reward of an end-effector position at t_v.
  double reward(const Eigen::Vector2d& end_effector) const;

 private:
  FiveLinkOptions options_;
  Dmp dmp_;
};

}  // namespace arl
