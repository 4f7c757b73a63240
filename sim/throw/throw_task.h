// A throwing task: a planar arm of 2 or 3 hinge-jointed links in the vertical plane (x forward,
// y up, gravity -g y), simulated in ODE, DMP joint trajectories (few basis functions per joint)
// tracked by the five-link servo (ODE hinge motors driven at q'_d + kp (q_d - q) within
// max_torque). The hand holds a ball (a sphere fixed to the end effector, loading the arm) until
// the release time t_r the policy sets; the ball then flies ballistically, exactly:
//   p(t) = p_r + v_r (t - t_r) + g (t - t_r)^2 / 2,  landing when its centre is one radius high.
//   omega = (DMP weights, joint-major; w_r),  t_r = t_min + (t_max - t_min) / (1 + exp(-w_r))
//   outcome o = landing x (m), or (landing x, basket distance) with a context
//   ground truth R = 1000 - 100 |landing x - basket|
#pragma once

#include "sim/dmp.h"
#include "sim/task.h"

namespace arl {

struct ThrowOptions {
  int links = 2;  // 2 or 3
  // m, one per link; empty = a 1 m reach split evenly (0.5 m each with 2 links). On a base 1 m
  // high the hand then reaches the ground only pointing straight down.
  Eigen::VectorXd link_lengths;
  double link_mass = 1.0;    // kg per link
  double base_height = 1.0;  // m: the shoulder at (0, base_height)
  // Joint angles (rad; the first from +x, the others relative, counter-clockwise). Empty = the
  // wind-up (1.4, -0.6) (with 3 links (1.4, -0.3, -0.3)): the upper arm raised, the forearm
  // cocked forward, the ball 1.85 m high at x = 0.43 m.
  Eigen::VectorXd start;
  Eigen::VectorXd goal;  // DMP goal; empty = start (omega = 0 holds the arm still, drops the ball)
  // s of the DMP movement. The weights shift the DMP's attractor by about w x radians, so a
  // shorter movement turns the same exploration into faster swings: at 0.6 s an exploration of
  // std 1 around omega = 0 throws as far as 2 m (95th percentile), at 0.8 s only 1.2 m.
  double duration = 0.6;
  double time_step = 0.002;  // s: 2 ms keeps a rollout near a millisecond
  int basis_functions = 5;   // per joint: parameterDim = links * 5 + 1
  double kp = 50.0;          // 1/s, the servo's position gain (as five-link)
  // N m per joint. The servo reaches its velocity command exactly below it (ODE's hinge motor
  // is a constraint), so the ball's mass matters only where it binds: holding the wind-up takes
  // about 3.4 N m, a hard throw of a 0.5 kg ball saturates it.
  double max_torque = 100.0;
  double ball_mass = 0.1;     // kg
  double ball_radius = 0.03;  // m
  // m: the basket's x without a context. omega = 0 drops the ball at 0.43 m (R = 843); about
  // 5-7 % of the throws of an exploration of std 1 around it land within 0.5 m of 2 m.
  double basket_distance = 2.0;
  // s: the release time's range, within [0, duration]; w_r = 0 releases at its middle (0.3 s).
  double release_min = 0.1;
  double release_max = 0.5;
  double max_flight = 5.0;  // s: a flight still in the air then lands where it is
  // With a context, context[0] is the episode's basket distance and the outcome carries it,
  // so one reward model over outcomes learns R(o) for every basket. A contextual config draws
  // the basket from [context_min, context_max] (stored here so that it can read them).
  bool contextual = false;
  double context_min = 1.0;  // m
  double context_max = 3.0;  // m
};

// What a rollout did, for tests and tools (execute() reports the outcome only).
struct ThrowState {
  double release_time = 0.0;                                   // s
  Eigen::Vector2d release_position = Eigen::Vector2d::Zero();  // the ball's centre, m
  Eigen::Vector2d release_velocity = Eigen::Vector2d::Zero();  // m/s
  double landing_time = 0.0;                                   // s from the start of the rollout
  double landing_x = 0.0;                                      // m
  bool capped = false;                                         // still in the air after max_flight
};

class ThrowTask final : public Task {
 public:
  explicit ThrowTask(ThrowOptions options);
  std::string name() const override { return "throw"; }
  int parameterDim() const override { return dmp_.parameterCount() + 1; }
  int outcomeDim() const override { return options_.contextual ? 2 : 1; }
  int contextDim() const override { return options_.contextual ? 1 : 0; }
  // The basket's distance, uniform on [context_min, context_max], for a contextual task.
  ContextRange contextRange() const override;
  Rollout execute(const Eigen::VectorXd& omega, const Eigen::VectorXd& context,
                  std::uint64_t seed) const override;
  // R = 1000 - 100 |o_0 - basket|, the basket o_1 with a context, else basket_distance.
  std::optional<double> groundTruth(const Outcome& outcome) const override;
  // The arm (chain), the ball (track), the basket, the ground and the landing point; the swing
  // and flight phases, the flight found where the ball leaves the hand's kinematics.
  Scene scene(const Trajectory& trajectory) const override;

  // execute() that also reports the release and the landing.
  Rollout simulate(const Eigen::VectorXd& omega, const Eigen::VectorXd& context,
                   ThrowState* state) const;

  const ThrowOptions& options() const { return options_; }
  // The chain's points for joint angles q, base first: (links + 1) x 2.
  Eigen::MatrixXd jointPositions(const Eigen::VectorXd& q) const;
  // t_r of omega's last parameter: within [release_min, release_max].
  double releaseTime(const Eigen::VectorXd& omega) const;
  // The DMP's desired joint trajectory (what a hardware bridge would send), every time step.
  DmpTrajectory desiredJoints(const Eigen::VectorXd& omega) const;
  // The hand-coded reward of a landing x for a basket at `basket`.
  static double reward(double landing_x, double basket);

 private:
  void checkOmega(const Eigen::VectorXd& omega) const;

  ThrowOptions options_;
  Dmp dmp_;
};

}  // namespace arl
