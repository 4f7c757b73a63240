// Tests the throwing task (sim/throw/throw_task): sizes and bad input, determinism, the ground
// truth, the physics (a dropped ball falls sqrt(2h/g), a thrown one flies a parabola leaving
// the hand at the hand's velocity, the release is continuous in time, swing and release order
// the landing, a heavy ball loads the torque-limited servo), the contextual variant, the scene,
// and that the task is learnable from omega = 0 (exploration covers the basket; a hill climber
// of a few hundred rollouts reaches it).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/throw/throw_task.h"

namespace arl {
namespace {

constexpr double kG = 9.81;
const Eigen::VectorXd kNoContext(0);

// Shoulder weights +a: the attractor swings back (counter-clockwise) by a x(t) and returns as
// the phase x decays, so at t = 0.3 s (w_r = 0) the arm is swinging forward, faster with a.
Eigen::VectorXd shoulderSwing(const ThrowTask& task, double a, double release) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(task.parameterDim());
  w.head(task.options().basis_functions).setConstant(a);
  w[w.size() - 1] = release;
  return w;
}

bool sameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

TEST(ThrowTaskTest, Dimensions) {
  const ThrowTask task{ThrowOptions{}};
  EXPECT_EQ(task.name(), "throw");
  EXPECT_EQ(task.parameterDim(), 2 * 5 + 1);
  EXPECT_EQ(task.outcomeDim(), 1);
  EXPECT_EQ(task.contextDim(), 0);
  EXPECT_TRUE(task.hasGroundTruth());
  EXPECT_EQ(task.ratingScale(), 1000.0);
  ThrowOptions three;
  three.links = 3;
  EXPECT_EQ(ThrowTask{three}.parameterDim(), 3 * 5 + 1);
  ThrowOptions contextual;
  contextual.contextual = true;
  const ThrowTask c{contextual};
  EXPECT_EQ(c.contextDim(), 1);
  EXPECT_EQ(c.outcomeDim(), 2);
  EXPECT_EQ(c.options().context_min, 1.0);
  EXPECT_EQ(c.options().context_max, 3.0);
}

TEST(ThrowTaskTest, WrongSizesThrowWithAMessage) {
  const ThrowTask task{ThrowOptions{}};
  const std::string m = messageOf([&] { task.execute(Eigen::VectorXd::Zero(10), kNoContext, 0); });
  EXPECT_NE(m.find("omega has 10 parameters, expected 11"), std::string::npos) << m;
  EXPECT_THROW(task.execute(Eigen::VectorXd::Zero(12), kNoContext, 0), std::invalid_argument);
  EXPECT_THROW(task.execute(Eigen::VectorXd::Zero(11), Eigen::VectorXd::Zero(1), 0),
               std::invalid_argument);
  EXPECT_THROW(task.releaseTime(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(task.desiredJoints(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(task.jointPositions(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(task.groundTruth(Eigen::VectorXd::Zero(2)), std::invalid_argument);

  ThrowOptions contextual;
  contextual.contextual = true;
  const ThrowTask c{contextual};
  const std::string mc = messageOf([&] { c.execute(Eigen::VectorXd::Zero(11), kNoContext, 0); });
  EXPECT_NE(mc.find("the basket distance"), std::string::npos) << mc;

  ThrowOptions bad;
  bad.links = 4;
  EXPECT_THROW(ThrowTask{bad}, std::invalid_argument);
  bad = ThrowOptions{};
  bad.release_max = bad.duration + 0.1;
  EXPECT_THROW(ThrowTask{bad}, std::invalid_argument);
  bad = ThrowOptions{};
  bad.start = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(ThrowTask{bad}, std::invalid_argument);
  bad = ThrowOptions{};
  bad.link_lengths = Eigen::VectorXd::Constant(2, -0.5);
  EXPECT_THROW(ThrowTask{bad}, std::invalid_argument);
}

TEST(ThrowTaskTest, DeterministicToTheBit) {
  const ThrowTask task{ThrowOptions{}};
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd w(task.parameterDim());
  for (int i = 0; i < w.size(); ++i) w[i] = n(rng);
  const Rollout a = task.execute(w, kNoContext, 1);
  const Rollout b = task.execute(w, kNoContext, 99);  // the seed is unused: no noise
  EXPECT_TRUE(sameBits(a.outcome, b.outcome));
  EXPECT_EQ(a.ground_truth, b.ground_truth);
  EXPECT_EQ(a.trajectory.duration, b.trajectory.duration);
  EXPECT_TRUE(sameBits(a.trajectory.joint_angles, b.trajectory.joint_angles));
  EXPECT_TRUE(sameBits(a.trajectory.end_effector, b.trajectory.end_effector));
}

TEST(ThrowTaskTest, GroundTruthOfTheOutcomeIsExecutesTruth) {
  const ThrowTask task{ThrowOptions{}};
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd w(task.parameterDim());
    for (int i = 0; i < w.size(); ++i) w[i] = n(rng);
    const Rollout r = task.execute(w, kNoContext, 0);
    ASSERT_EQ(r.outcome.size(), 1);
    EXPECT_EQ(*task.groundTruth(r.outcome), r.ground_truth);
    EXPECT_DOUBLE_EQ(r.ground_truth, 1000.0 - 100.0 * std::abs(r.outcome[0] - 2.0));
  }
}

TEST(ThrowTaskTest, ReleaseTimeIsALogisticWithinItsRange) {
  const ThrowTask task{ThrowOptions{}};
  Eigen::VectorXd w = Eigen::VectorXd::Zero(task.parameterDim());
  EXPECT_DOUBLE_EQ(task.releaseTime(w), 0.3);  // the middle of [0.1, 0.5]
  w[w.size() - 1] = 50.0;
  EXPECT_NEAR(task.releaseTime(w), 0.5, 1e-12);
  w[w.size() - 1] = -50.0;
  EXPECT_NEAR(task.releaseTime(w), 0.1, 1e-12);
  w[0] = 30.0;  // a DMP weight does not move the release
  EXPECT_NEAR(task.releaseTime(w), 0.1, 1e-12);
  const DmpTrajectory d = task.desiredJoints(Eigen::VectorXd::Zero(task.parameterDim()));
  EXPECT_EQ(d.position.rows(), 301);  // 0.6 s at 2 ms
  EXPECT_EQ(d.position.cols(), 2);
  EXPECT_TRUE(d.position.row(300).transpose().isApprox(task.options().start, 1e-12));
}

TEST(ThrowTaskTest, JointPositionsAreTheChainsKinematics) {
  const ThrowTask task{ThrowOptions{}};
  Eigen::Vector2d q(0.5, -1.0);
  const Eigen::MatrixXd p = task.jointPositions(q);
  ASSERT_EQ(p.rows(), 3);
  ASSERT_EQ(p.cols(), 2);
  EXPECT_TRUE(p.row(0).isApprox(Eigen::RowVector2d(0.0, 1.0)));
  EXPECT_NEAR(p(1, 0), 0.5 * std::cos(0.5), 1e-12);
  EXPECT_NEAR(p(1, 1), 1.0 + 0.5 * std::sin(0.5), 1e-12);
  EXPECT_NEAR(p(2, 0), p(1, 0) + 0.5 * std::cos(-0.5), 1e-12);
  EXPECT_NEAR(p(2, 1), p(1, 1) + 0.5 * std::sin(-0.5), 1e-12);
}

// omega = 0 holds the arm at its start against gravity and drops the ball at the release: it
// falls straight down and lands after sqrt(2 (h - r) / g), the hand's x its landing x.
TEST(ThrowTaskTest, AStillArmDropsTheBallStraightDown) {
  const ThrowTask task{ThrowOptions{}};
  const Eigen::Vector2d hand(0.5 * std::cos(1.4) + 0.5 * std::cos(0.8),
                             1.0 + 0.5 * std::sin(1.4) + 0.5 * std::sin(0.8));
  for (const double w_r : {-2.0, 0.0, 1.5}) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(task.parameterDim());
    w[w.size() - 1] = w_r;
    ThrowState s;
    const Rollout r = task.simulate(w, kNoContext, &s);
    const double t_r = 0.1 + 0.4 / (1.0 + std::exp(-w_r));
    EXPECT_NEAR(s.release_time, t_r, 1e-12);
    EXPECT_NEAR(s.release_velocity.norm(), 0.0, 1e-3) << "the servo holds the arm still";
    EXPECT_NEAR((s.release_position - hand).norm(), 0.0, 1e-3);
    EXPECT_NEAR(r.outcome[0], hand.x(), 1e-3);
    const double fall = std::sqrt(2.0 * (hand.y() - 0.03) / kG);
    EXPECT_NEAR(s.landing_time, t_r + fall, 1e-3);
    EXPECT_FALSE(s.capped);
    EXPECT_NEAR(r.trajectory.duration, std::max(t_r + fall, 0.6), 2e-3);
    for (Eigen::Index f = 0; f < r.trajectory.joint_angles.rows(); ++f) {
      EXPECT_NEAR((r.trajectory.joint_angles.row(f).transpose() - task.options().start).norm(), 0.0,
                  1e-3)
          << "frame " << f;
    }
  }
}

// A thrown ball leaves the hand at the hand's velocity (the Jacobian of the tracked DMP), then
// flies a parabola: the display frames in flight have second differences (0, -g h^2), the ball
// lands one radius high at the outcome's x after the projectile's flight time.
TEST(ThrowTaskTest, AThrownBallFliesAParabolaFromTheHand) {
  const ThrowTask task{ThrowOptions{}};
  const Eigen::VectorXd w = shoulderSwing(task, 1.0, 0.0);
  ThrowState s;
  const Rollout r = task.simulate(w, kNoContext, &s);
  ASSERT_GT(s.release_velocity.norm(), 1.0) << "not a throw";

  const DmpTrajectory d = task.desiredJoints(w);
  const double dt = task.options().time_step;
  const int k = static_cast<int>(std::lround(s.release_time / dt));
  const Eigen::Vector2d hand_velocity =
      (task.jointPositions(d.position.row(k + 1).transpose()).row(2) -
       task.jointPositions(d.position.row(k - 1).transpose()).row(2))
          .transpose() /
      (2.0 * dt);
  EXPECT_NEAR((s.release_velocity - hand_velocity).norm(), 0.0, 0.05 * hand_velocity.norm() + 0.02);
  EXPECT_NEAR(
      (s.release_position - task.jointPositions(d.position.row(k).transpose()).row(2).transpose())
          .norm(),
      0.0, 0.02);

  const double vx = s.release_velocity.x(), vy = s.release_velocity.y();
  const double h0 = s.release_position.y() - 0.03;
  const double flight = (vy + std::sqrt(vy * vy + 2.0 * kG * h0)) / kG;
  EXPECT_NEAR(s.landing_time, s.release_time + flight, 1e-9);
  EXPECT_NEAR(r.outcome[0], s.release_position.x() + vx * flight, 1e-9);

  const Eigen::MatrixXd& ball = r.trajectory.end_effector;
  const Eigen::Index frames = ball.rows();
  const double h = r.trajectory.duration / static_cast<double>(frames - 1);
  int checked = 0;
  for (Eigen::Index f = 1; f + 1 < frames; ++f) {
    if (h * static_cast<double>(f - 1) <= s.release_time ||
        h * static_cast<double>(f + 1) > s.landing_time) {
      continue;
    }
    const Eigen::RowVector2d second = ball.row(f + 1) - 2.0 * ball.row(f) + ball.row(f - 1);
    EXPECT_NEAR(second.x(), 0.0, 1e-9) << "frame " << f;
    EXPECT_NEAR(second.y(), -kG * h * h, 1e-9) << "frame " << f;
    ++checked;
  }
  EXPECT_GT(checked, 10);
  EXPECT_NEAR(ball(frames - 1, 0), r.outcome[0], 1e-9);
  EXPECT_NEAR(ball(frames - 1, 1), 0.03, 1e-9);
  // Energy: 1/2 v^2 + g y is the same at the release and at the landing.
  const double v_land_y = vy - kG * flight;
  EXPECT_NEAR(0.5 * (vx * vx + v_land_y * v_land_y) + kG * 0.03,
              0.5 * s.release_velocity.squaredNorm() + kG * s.release_position.y(), 1e-9);
}

// The ball's state is interpolated between the two steps around t_r: the landing moves
// continuously with the release parameter, not in 2 ms jumps.
TEST(ThrowTaskTest, LandingIsContinuousInTheRelease) {
  const ThrowTask task{ThrowOptions{}};
  Eigen::VectorXd w = shoulderSwing(task, 1.0, 0.0);
  const double x0 = task.execute(w, kNoContext, 0).outcome[0];
  w[w.size() - 1] = 1e-4;  // moves t_r by 10 us, a 200th of a step
  const double x1 = task.execute(w, kNoContext, 0).outcome[0];
  EXPECT_NE(x0, x1);
  EXPECT_LT(std::abs(x1 - x0), 1e-3);
}

TEST(ThrowTaskTest, MoreSwingAndEarlierReleaseOrderTheLanding) {
  const ThrowTask task{ThrowOptions{}};
  double previous = -1e9;
  for (double a = 0.0; a <= 1.25; a += 0.25) {
    const double x = task.execute(shoulderSwing(task, a, 0.0), kNoContext, 0).outcome[0];
    EXPECT_GT(x, previous + 0.05) << "swing " << a;
    previous = x;
  }
  // Shoulder weights -1: the arm swings forward first; a later release, past the swing's
  // peak, throws shorter.
  previous = 1e9;
  for (double w_r = -3.0; w_r <= -0.5; w_r += 0.5) {
    const double x = task.execute(shoulderSwing(task, -1.0, w_r), kNoContext, 0).outcome[0];
    EXPECT_LT(x, previous - 0.05) << "release parameter " << w_r;
    previous = x;
  }
}

// The servo reaches its velocity command exactly while the torque it needs stays under
// max_torque (ODE's hinge motor is a constraint): the ball's mass changes a throw only once
// the limit binds. At the default 100 N m a 0.5 kg ball does; with an unbounded servo it
// does not.
TEST(ThrowTaskTest, AHeavyBallLoadsATorqueLimitedServo) {
  auto landing = [](double ball_mass, double max_torque) {
    ThrowOptions o;
    o.ball_mass = ball_mass;
    o.max_torque = max_torque;
    const ThrowTask task{o};
    return task.execute(shoulderSwing(task, -1.0, 0.0), kNoContext, 0).outcome[0];
  };
  EXPECT_GT(std::abs(landing(0.5, 100.0) - landing(0.1, 100.0)), 0.05);
  EXPECT_GT(std::abs(landing(2.0, 100.0) - landing(0.1, 100.0)), 0.05);
  EXPECT_NEAR(landing(2.0, 1e6), landing(0.1, 1e6), 1e-4);
}

// Gravity acts on the arm too: holding the wind-up takes about 3.4 N m at the shoulder and
// 2 N m at the elbow, so a servo limited to 1 N m lets the arm sag and drops the ball lower.
TEST(ThrowTaskTest, AWeakServoLetsTheArmSag) {
  ThrowOptions o;
  o.max_torque = 1.0;
  const ThrowTask weak{o};
  const ThrowTask strong{ThrowOptions{}};
  ThrowState sagged, held;
  weak.simulate(Eigen::VectorXd::Zero(11), kNoContext, &sagged);
  strong.simulate(Eigen::VectorXd::Zero(11), kNoContext, &held);
  EXPECT_LT(sagged.release_position.y(), held.release_position.y() - 0.1);
  EXPECT_LT(sagged.release_velocity.y(), -0.1);
}

TEST(ThrowTaskTest, ContextIsTheBasket) {
  ThrowOptions o;
  o.contextual = true;
  const ThrowTask task{o};
  const Eigen::VectorXd w = shoulderSwing(task, 1.0, 0.0);
  const Rollout near = task.execute(w, Eigen::VectorXd::Constant(1, 1.0), 0);
  const Rollout far = task.execute(w, Eigen::VectorXd::Constant(1, 3.0), 0);
  ASSERT_EQ(near.outcome.size(), 2);
  EXPECT_EQ(near.outcome[1], 1.0);
  EXPECT_EQ(far.outcome[1], 3.0);
  EXPECT_EQ(near.outcome[0], far.outcome[0]);  // the basket does not change the throw
  EXPECT_NE(near.ground_truth, far.ground_truth);
  EXPECT_DOUBLE_EQ(near.ground_truth, 1000.0 - 100.0 * std::abs(near.outcome[0] - 1.0));
  EXPECT_EQ(*task.groundTruth(near.outcome), near.ground_truth);
  EXPECT_EQ(*task.groundTruth(far.outcome), far.ground_truth);
}

TEST(ThrowTaskTest, SceneDrawsTheArmTheBallAndTheBasket) {
  const ThrowTask task{ThrowOptions{}};
  ThrowState state;
  const Rollout r = task.simulate(shoulderSwing(task, 1.0, 0.0), kNoContext, &state);
  const Scene s = task.scene(r.trajectory);
  EXPECT_EQ(s.title, "throwing a ball");
  EXPECT_EQ(s.x_axis, "x (m)");
  EXPECT_EQ(s.y_axis, "y (m)");
  EXPECT_EQ(s.frames, kDisplayFrames);
  EXPECT_EQ(s.duration, r.trajectory.duration);
  ASSERT_EQ(s.chains.size(), 1u);
  EXPECT_EQ(s.chains[0].name, "arm");
  ASSERT_EQ(s.chains[0].joints.rows(), kDisplayFrames);
  ASSERT_EQ(s.chains[0].joints.cols(), 2 * 3);
  EXPECT_EQ(s.chains[0].joints(7, 0), 0.0);  // the base
  EXPECT_EQ(s.chains[0].joints(7, 1), 1.0);
  ASSERT_EQ(s.tracks.size(), 1u);
  EXPECT_EQ(s.tracks[0].name, "ball");
  EXPECT_TRUE(s.tracks[0].trail);
  EXPECT_TRUE(sameBits(s.tracks[0].positions, r.trajectory.end_effector));
  // In the hand the ball is at the chain's last point.
  EXPECT_NEAR(s.chains[0].joints(0, 4), r.trajectory.end_effector(0, 0), 1e-12);
  EXPECT_NEAR(s.chains[0].joints(0, 5), r.trajectory.end_effector(0, 1), 1e-12);
  const auto basket = std::find_if(s.markers.begin(), s.markers.end(),
                                   [](const SceneMarker& m) { return m.label == "basket"; });
  ASSERT_NE(basket, s.markers.end());
  EXPECT_EQ(basket->shape, SceneMarker::Shape::kRing);
  EXPECT_EQ(basket->at, Eigen::Vector2d(2.0, 0.0));
  EXPECT_GT(basket->radius, 0.0);
  const auto landing = std::find_if(s.markers.begin(), s.markers.end(),
                                    [](const SceneMarker& m) { return m.label == "landing"; });
  ASSERT_NE(landing, s.markers.end());
  EXPECT_NEAR(landing->at.x(), r.outcome[0], 1e-12);
  ASSERT_EQ(s.paths.size(), 1u);
  EXPECT_EQ(s.paths[0].name, "ground");
  EXPECT_EQ(s.paths[0].points(0, 0), -0.5);
  EXPECT_GT(s.paths[0].points(1, 0), 2.0);
  EXPECT_EQ(s.paths[0].points(1, 1), 0.0);
  ASSERT_EQ(s.phases.size(), 2u);
  EXPECT_EQ(s.phases[0], std::make_pair(std::string("swing"), 0.0));
  EXPECT_EQ(s.phases[1].first, "flight");
  // The first frame after the release, found from the frames alone.
  const double h = r.trajectory.duration / (kDisplayFrames - 1);
  EXPECT_GT(s.phases[1].second, state.release_time);
  EXPECT_LE(s.phases[1].second, state.release_time + h + 1e-12);
  EXPECT_EQ(s.outcome_names, std::vector<std::string>{"landing x (m)"});
  EXPECT_THROW(task.scene(Trajectory{}), std::invalid_argument);
}

TEST(ThrowTaskTest, ContextualSceneHasNoBasketButTheLanding) {
  ThrowOptions o;
  o.contextual = true;
  o.links = 3;
  const ThrowTask task{o};
  const Rollout r = task.execute(Eigen::VectorXd::Zero(task.parameterDim()),
                                 Eigen::VectorXd::Constant(1, 2.5), 0);
  const Scene s = task.scene(r.trajectory);
  ASSERT_EQ(s.chains.size(), 1u);
  EXPECT_EQ(s.chains[0].joints.cols(), 2 * 4);
  for (const SceneMarker& m : s.markers) EXPECT_NE(m.label, "basket");
  EXPECT_EQ(s.markers.size(), 1u);
  EXPECT_GE(s.paths[0].points(1, 0), 3.0);  // the ground spans the contexts' baskets
  EXPECT_EQ(s.outcome_names, (std::vector<std::string>{"landing x (m)", "basket (m)"}));
}

// REPS explores around omega = 0: the throws of an exploration of std 1 must reach the basket
// for it to find it. Also times a rollout.
TEST(ThrowTaskTest, ExplorationFromZeroCoversTheBasket) {
  const ThrowTask task{ThrowOptions{}};
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> landings;
  const int rollouts = 300;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < rollouts; ++k) {
    Eigen::VectorXd w(task.parameterDim());
    for (int i = 0; i < w.size(); ++i) w[i] = n(rng);
    landings.push_back(task.execute(w, kNoContext, 0).outcome[0]);
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      rollouts;
  std::cout << "[ throw    ] " << ms << " ms per rollout\n";
  const auto [lo, hi] = std::minmax_element(landings.begin(), landings.end());
  EXPECT_LT(*lo, 0.0);
  EXPECT_GT(*hi, 3.0);
  const auto near = std::count_if(landings.begin(), landings.end(),
                                  [](double x) { return std::abs(x - 2.0) < 0.5; });
  std::cout << "[ throw    ] " << near << " of " << rollouts << " within 0.5 m of the basket\n";
  EXPECT_GE(near, rollouts / 40);
}

// Hill climbing (keep a Gaussian step of std 0.5 if it scores higher) from omega = 0, 300
// rollouts: the task is learnable from the ground truth alone.
double hillClimb(const ThrowTask& task, const Eigen::VectorXd& context, int rollouts) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 0.5);
  Eigen::VectorXd best = Eigen::VectorXd::Zero(task.parameterDim());
  double best_r = task.execute(best, context, 0).ground_truth;
  for (int k = 0; k < rollouts; ++k) {
    Eigen::VectorXd w = best;
    for (int i = 0; i < w.size(); ++i) w[i] += n(rng);
    const double r = task.execute(w, context, 0).ground_truth;
    if (r > best_r) {
      best_r = r;
      best = w;
    }
  }
  return best_r;
}

TEST(ThrowTaskTest, HillClimbingFromZeroHitsTheBasket) {
  const ThrowTask two{ThrowOptions{}};
  const double start = two.execute(Eigen::VectorXd::Zero(11), kNoContext, 0).ground_truth;
  EXPECT_LT(start, 860.0);  // omega = 0 drops the ball 1.6 m short
  const double learned = hillClimb(two, kNoContext, 300);
  std::cout << "[ throw    ] hill climbing, 2 links: " << start << " -> " << learned << "\n";
  EXPECT_GT(learned, 950.0);

  ThrowOptions o;
  o.links = 3;
  const ThrowTask three{o};
  const double learned3 = hillClimb(three, kNoContext, 300);
  std::cout << "[ throw    ] hill climbing, 3 links: -> " << learned3 << "\n";
  EXPECT_GT(learned3, 950.0);

  o = ThrowOptions{};
  o.contextual = true;
  const ThrowTask contextual{o};
  const double far = hillClimb(contextual, Eigen::VectorXd::Constant(1, 3.0), 300);
  std::cout << "[ throw    ] hill climbing, basket at 3 m: -> " << far << "\n";
  EXPECT_GT(far, 900.0);
}

}  // namespace
}  // namespace arl
