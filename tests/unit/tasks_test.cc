// Tests the tasks (FiveLinkTask in ODE, ViaPointTask): determinism, ground truth, kinematics,
// threads.
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "sim/dmp.h"
#include "sim/five_link/five_link_task.h"
#include "sim/via_point/via_point_task.h"

namespace arl {
namespace {

constexpr double kPi = 3.141592653589793;

Eigen::VectorXd randomOmega(int dim, double std, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, std);
  Eigen::VectorXd w(dim);
  for (int i = 0; i < dim; ++i) w[i] = n(rng);
  return w;
}

void expectIdentical(const Rollout& a, const Rollout& b) {
  ASSERT_EQ(a.outcome.size(), b.outcome.size());
  for (Eigen::Index i = 0; i < a.outcome.size(); ++i) EXPECT_EQ(a.outcome[i], b.outcome[i]);
  EXPECT_EQ(a.ground_truth, b.ground_truth);
  EXPECT_EQ(a.trajectory.duration, b.trajectory.duration);
  EXPECT_EQ(a.trajectory.joint_angles, b.trajectory.joint_angles);
  EXPECT_EQ(a.trajectory.end_effector, b.trajectory.end_effector);
}

// --- five-link arm ----------------------------------------------------------------------------

TEST(FiveLinkTaskTest, Dimensions) {
  const FiveLinkTask task{FiveLinkOptions{}};
  EXPECT_EQ(task.name(), "five_link");
  EXPECT_EQ(task.parameterDim(), 100);  // 20 basis functions x 5 joints
  EXPECT_EQ(task.outcomeDim(), 5);
  EXPECT_EQ(task.contextDim(), 0);
  EXPECT_TRUE(task.hasGroundTruth());
  const Rollout r = task.execute(Eigen::VectorXd::Zero(100), Eigen::VectorXd(0), 0);
  EXPECT_EQ(r.outcome.size(), 5);
  EXPECT_EQ(r.trajectory.joint_angles.cols(), 5);
  EXPECT_EQ(r.trajectory.end_effector.cols(), 2);
  EXPECT_EQ(r.trajectory.joint_angles.rows(), kDisplayFrames);
}

TEST(FiveLinkTaskTest, EndEffectorMatchesHandKinematics) {
  const FiveLinkTask task{FiveLinkOptions{}};
  // Straight along x: (5, 0).
  EXPECT_LT((task.endEffector(Eigen::VectorXd::Zero(5)) - Eigen::Vector2d(5.0, 0.0)).norm(), 1e-15);
  // Up, then back to x: (0, 1) + 4 (1, 0) = (4, 1).
  Eigen::VectorXd q(5);
  q << kPi / 2, -kPi / 2, 0.0, 0.0, 0.0;
  EXPECT_LT((task.endEffector(q) - Eigen::Vector2d(4.0, 1.0)).norm(), 1e-12);
  // 45 degrees at every joint: absolute angles 45, 90, 135, 180, 225 degrees; with
  // r = sqrt(1/2), x = r + 0 - r - 1 - r = -1 - r and y = r + 1 + r + 0 - r = 1 + r.
  q.setConstant(kPi / 4);
  const double r = std::sqrt(0.5);
  EXPECT_LT((task.endEffector(q) - Eigen::Vector2d(-1.0 - r, 1.0 + r)).norm(), 1e-12);
  // Folded back after the first link: absolute angles 0, 180, 180, 180, 180 -> x = 1 - 4.
  q << 0.0, kPi, 0.0, 0.0, 0.0;
  EXPECT_LT((task.endEffector(q) - Eigen::Vector2d(-3.0, 0.0)).norm(), 1e-12);

  // Link length scales the whole chain.
  FiveLinkOptions o;
  o.link_length = 0.5;
  o.links = 3;
  const FiveLinkTask shorter(o);
  Eigen::Vector3d q3(kPi / 2, 0.0, -kPi / 2);  // up, up, right
  EXPECT_LT((shorter.endEffector(q3) - Eigen::Vector2d(0.5, 1.0)).norm(), 1e-12);
}

TEST(FiveLinkTaskTest, ZeroOmegaGroundTruthIsTheRewardOfTheStartPosture) {
  // Goal = start = 0 and zero weights: the arm stays straight, p_ee = (5, 0), target (4, 2.5).
  const FiveLinkTask task{FiveLinkOptions{}};
  const Rollout r = task.execute(Eigen::VectorXd::Zero(100), Eigen::VectorXd(0), 3);
  const double expected = 1000.0 - 100.0 * std::sqrt(1.0 + 2.5 * 2.5);  // 730.74
  EXPECT_NEAR(r.ground_truth, expected, 1e-6);
  EXPECT_NEAR(task.reward(Eigen::Vector2d(5.0, 0.0)), expected, 1e-12);
  EXPECT_NEAR(task.reward(Eigen::Vector2d(4.0, 2.5)), 1000.0, 1e-12);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(r.outcome[i], 0.0, 1e-9);
  // The simulated tip sits at the forward kinematics of the joint angles throughout.
  for (Eigen::Index f = 0; f < r.trajectory.end_effector.rows(); ++f) {
    EXPECT_NEAR(r.trajectory.end_effector(f, 0), 5.0, 1e-6);
    EXPECT_NEAR(r.trajectory.end_effector(f, 1), 0.0, 1e-6);
  }
}

TEST(FiveLinkTaskTest, NonDefaultStartPosture) {
  // A bent start posture, still zero weights: the ground truth is that posture's reward.
  FiveLinkOptions o;
  o.start = Eigen::VectorXd::Constant(5, 0.3);
  const FiveLinkTask task(o);
  const Rollout r = task.execute(Eigen::VectorXd::Zero(100), Eigen::VectorXd(0), 0);
  double angle = 0.0, x = 0.0, y = 0.0;
  for (int i = 0; i < 5; ++i) {
    angle += 0.3;
    x += std::cos(angle);
    y += std::sin(angle);
  }
  EXPECT_NEAR(r.ground_truth, 1000.0 - 100.0 * std::hypot(x - 4.0, y - 2.5), 1e-4);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(r.outcome[i], 0.3, 1e-6);
}

TEST(FiveLinkTaskTest, SimulationTracksTheDmpAndMatchesKinematics) {
  const FiveLinkTask task{FiveLinkOptions{}};
  const Eigen::VectorXd omega = randomOmega(100, 0.3, 5);
  const Rollout r = task.execute(omega, Eigen::VectorXd(0), 0);
  EXPECT_GT(r.outcome.norm(), 0.05);  // the arm moved
  // The PD servo (velocity feed-forward + kp = 50 / s) tracks the DMP closely.
  const Dmp dmp(5, DmpParameters{20, 1.0});
  const DmpTrajectory desired =
      dmp.integrate(Eigen::VectorXd::Zero(5), Eigen::VectorXd::Zero(5), omega, 0.001);
  const Eigen::VectorXd at_via = desired.position.row(500).transpose();
  EXPECT_LT((r.outcome - at_via).cwiseAbs().maxCoeff(), 0.05)
      << "outcome " << r.outcome.transpose() << " desired " << at_via.transpose();
  // The ODE bodies agree with the planar kinematics of the measured joint angles.
  for (Eigen::Index f = 0; f < r.trajectory.joint_angles.rows(); ++f) {
    const Eigen::Vector2d fk = task.endEffector(r.trajectory.joint_angles.row(f).transpose());
    EXPECT_LT((fk - r.trajectory.end_effector.row(f).transpose()).norm(), 1e-3) << "frame " << f;
  }
  // Ground truth is the reward of the tip at t_v, i.e. of the kinematics of the outcome.
  EXPECT_NEAR(r.ground_truth, task.reward(task.endEffector(r.outcome)), 0.1);
}

// Issue 7, part 1: the arm follows its DMP at the largest exploration the configs use (initial
// std 1.5 on every weight), so that the outcome is the DMP's and not the motors' saturation. The
// tolerance is tight: an outcome read one step late (|q'| dt, up to ~1e-2 rad) or a servo without
// velocity feed-forward (|q'| / kp) fails it by orders of magnitude.
TEST(FiveLinkTaskTest, TracksTheDmpAtTheConfigsExploration) {
  const FiveLinkTask task{FiveLinkOptions{}};
  const Dmp dmp(5, DmpParameters{20, 1.0});
  double worst = 0.0;
  double largest_angle = 0.0;
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd omega = randomOmega(100, 1.5, 1000 + static_cast<std::uint64_t>(k));
    const Rollout r = task.execute(omega, Eigen::VectorXd(0), 0);
    const DmpTrajectory desired =
        dmp.integrate(Eigen::VectorXd::Zero(5), Eigen::VectorXd::Zero(5), omega, 0.001);
    worst =
        std::max(worst, (r.outcome - desired.position.row(500).transpose()).cwiseAbs().maxCoeff());
    // The whole display trajectory tracks too, not only the instant t_v.
    for (Eigen::Index f = 0; f < r.trajectory.joint_angles.rows(); ++f) {
      const Eigen::Index s = std::lround(static_cast<double>(f) * 1000.0 / 49.0);
      EXPECT_LT((r.trajectory.joint_angles.row(f) - desired.position.row(s)).cwiseAbs().maxCoeff(),
                1e-4)
          << "omega " << k << " frame " << f;
    }
    largest_angle = std::max(largest_angle, desired.position.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-4) << "worst-joint error at t_v over 100 random omega";
  EXPECT_GT(largest_angle, 1.0);  // the exploration really moved the joints
}

// A torque limit is a real limit: the old 1000 N m saturates the base joint at std 1.5.
TEST(FiveLinkTaskTest, ATorqueLimitBelowTheDemandLosesTracking) {
  FiveLinkOptions o;
  o.max_torque = 1000.0;
  const FiveLinkTask limited(o);
  const FiveLinkTask strong{FiveLinkOptions{}};
  const Eigen::VectorXd omega = randomOmega(100, 1.5, 1000);
  const Dmp dmp(5, DmpParameters{20, 1.0});
  const Eigen::VectorXd at_via =
      dmp.integrate(Eigen::VectorXd::Zero(5), Eigen::VectorXd::Zero(5), omega, 0.001)
          .position.row(500)
          .transpose();
  const double limited_error =
      (limited.execute(omega, Eigen::VectorXd(0), 0).outcome - at_via).cwiseAbs().maxCoeff();
  const double strong_error =
      (strong.execute(omega, Eigen::VectorXd(0), 0).outcome - at_via).cwiseAbs().maxCoeff();
  EXPECT_GT(limited_error, 100.0 * strong_error);
  EXPECT_GT(limited_error, 1e-2);
}

// ODE reports hinge angles in [-pi, pi]; a joint driven past pi must keep a continuous angle.
TEST(FiveLinkTaskTest, AJointPastPiDoesNotWrap) {
  FiveLinkOptions o;
  o.links = 2;
  o.basis_functions = 2;
  o.goal = Eigen::Vector2d(4.0, 0.0);  // the base joint turns to 4 rad (past pi), the elbow stays
  const FiveLinkTask task(o);
  const Rollout r = task.execute(Eigen::VectorXd::Zero(4), Eigen::VectorXd(0), 0);
  const Dmp dmp(2, DmpParameters{2, 1.0});
  const DmpTrajectory desired =
      dmp.integrate(Eigen::Vector2d::Zero(), o.goal, Eigen::VectorXd::Zero(4), 0.001);
  ASSERT_GT(desired.position.col(0).maxCoeff(), kPi + 0.5);
  for (Eigen::Index f = 0; f < r.trajectory.joint_angles.rows(); ++f) {
    const Eigen::Index s = std::lround(static_cast<double>(f) * 1000.0 / 49.0);
    EXPECT_NEAR(r.trajectory.joint_angles(f, 0), desired.position(s, 0), 1e-4) << "frame " << f;
  }
  EXPECT_GT(r.trajectory.joint_angles(r.trajectory.joint_angles.rows() - 1, 0), kPi);
}

TEST(FiveLinkTaskTest, Deterministic) {
  const FiveLinkTask task{FiveLinkOptions{}};
  const Eigen::VectorXd omega = randomOmega(100, 0.5, 9);
  const Rollout a = task.execute(omega, Eigen::VectorXd(0), 77);
  const Rollout b = task.execute(omega, Eigen::VectorXd(0), 77);
  expectIdentical(a, b);
  // A different omega gives a different outcome (the comparison above is not vacuous).
  const Rollout c = task.execute(randomOmega(100, 0.5, 10), Eigen::VectorXd(0), 77);
  EXPECT_NE(a.outcome, c.outcome);
  EXPECT_NE(a.ground_truth, c.ground_truth);
}

TEST(FiveLinkTaskTest, ConcurrentExecutionMatchesSequential) {
  const FiveLinkTask task{FiveLinkOptions{}};
  const int n = 8;
  std::vector<Eigen::VectorXd> omegas;
  for (int i = 0; i < n; ++i) omegas.push_back(randomOmega(100, 0.4, 100 + i));
  std::vector<Rollout> sequential;
  for (int i = 0; i < n; ++i) sequential.push_back(task.execute(omegas[i], Eigen::VectorXd(0), i));

  for (int round = 0; round < 3; ++round) {
    std::vector<Rollout> parallel(n);
    // Two threads, each running every other omega, at the same time.
    auto worker = [&](int first) {
      for (int i = first; i < n; i += 2) {
        parallel[static_cast<std::size_t>(i)] = task.execute(omegas[i], Eigen::VectorXd(0), i);
      }
    };
    std::thread t0(worker, 0), t1(worker, 1);
    t0.join();
    t1.join();
    for (int i = 0; i < n; ++i) {
      SCOPED_TRACE("round " + std::to_string(round) + " rollout " + std::to_string(i));
      expectIdentical(parallel[static_cast<std::size_t>(i)],
                      sequential[static_cast<std::size_t>(i)]);
    }
  }
}

TEST(FiveLinkTaskTest, RejectsBadInput) {
  const FiveLinkTask task{FiveLinkOptions{}};
  EXPECT_THROW(task.execute(Eigen::VectorXd::Zero(99), Eigen::VectorXd(0), 0),
               std::invalid_argument);
  EXPECT_THROW(task.execute(Eigen::VectorXd::Zero(100), Eigen::VectorXd::Zero(1), 0),
               std::invalid_argument);
  FiveLinkOptions o;
  o.via_time = 2.0;
  EXPECT_THROW(FiveLinkTask{o}, std::invalid_argument);
  FiveLinkOptions s;
  s.start = Eigen::VectorXd::Zero(4);
  EXPECT_THROW(FiveLinkTask{s}, std::invalid_argument);
}

// --- via points -------------------------------------------------------------------------------

ViaPointTask viaPoint(int count, ViaPointOutcome outcome) {
  ViaPointOptions o;
  o.count = count;
  o.outcome = outcome;
  return ViaPointTask(o);
}

TEST(ViaPointTaskTest, OutcomeDimensions) {
  EXPECT_EQ(viaPoint(1, ViaPointOutcome::kDistance).outcomeDim(), 1);
  EXPECT_EQ(viaPoint(2, ViaPointOutcome::kDistance).outcomeDim(), 2);
  EXPECT_EQ(viaPoint(1, ViaPointOutcome::kPosition).outcomeDim(), 2);
  EXPECT_EQ(viaPoint(2, ViaPointOutcome::kPosition).outcomeDim(), 4);
  for (int count : {1, 2}) {
    for (ViaPointOutcome kind : {ViaPointOutcome::kDistance, ViaPointOutcome::kPosition}) {
      const ViaPointTask task = viaPoint(count, kind);
      EXPECT_EQ(task.parameterDim(), 20);  // 2 axes x 10 basis functions
      const Rollout r = task.execute(randomOmega(20, 0.5, 1), Eigen::VectorXd(0), 0);
      EXPECT_EQ(r.outcome.size(), task.outcomeDim());
    }
  }
}

TEST(ViaPointTaskTest, GroundTruthIsThousandMinusHundredTimesDistances) {
  for (int count : {1, 2}) {
    const ViaPointTask distance = viaPoint(count, ViaPointOutcome::kDistance);
    const ViaPointTask position = viaPoint(count, ViaPointOutcome::kPosition);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd omega = randomOmega(20, 0.7, 40 + trial);
      const Rollout d = distance.execute(omega, Eigen::VectorXd(0), 0);
      const Rollout p = position.execute(omega, Eigen::VectorXd(0), 0);
      EXPECT_NEAR(d.ground_truth, 1000.0 - 100.0 * d.outcome.sum(), 1e-9);
      EXPECT_EQ(d.ground_truth, p.ground_truth);
      // The distances are those of the positions to the via points.
      double sum = 0.0;
      for (int k = 0; k < count; ++k) {
        const Eigen::Vector2d at = p.outcome.segment<2>(2 * k);
        const double dk = (at - position.options().points[static_cast<std::size_t>(k)]).norm();
        EXPECT_NEAR(d.outcome[k], dk, 1e-12);
        EXPECT_GE(d.outcome[k], 0.0);
        sum += dk;
      }
      EXPECT_NEAR(p.ground_truth, 1000.0 - 100.0 * sum, 1e-9);
    }
  }
}

TEST(ViaPointTaskTest, ZeroOmegaFollowsTheUnforcedDmp) {
  // Zero weights: the point moves along the x axis from (0, 0) toward the goal (1, 0); at t = 0.5
  // it is at (x, 0) with x from the unforced DMP, so its distance to the via point (0.5, 0.5) is
  // hypot(x - 0.5, 0.5).
  const ViaPointTask task = viaPoint(1, ViaPointOutcome::kPosition);
  const Rollout r = task.execute(Eigen::VectorXd::Zero(20), Eigen::VectorXd(0), 0);
  const Dmp dmp(2, DmpParameters{10, 1.0});
  const DmpTrajectory t =
      dmp.integrate(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::VectorXd::Zero(20), 0.01);
  EXPECT_EQ(r.outcome[0], t.position(50, 0));
  EXPECT_EQ(r.outcome[1], 0.0);
  EXPECT_GT(r.outcome[0], 0.0);
  EXPECT_LT(r.outcome[0], 1.0);
  const double dist = std::hypot(r.outcome[0] - 0.5, 0.5);
  EXPECT_NEAR(r.ground_truth, 1000.0 - 100.0 * dist, 1e-9);
}

TEST(ViaPointTaskTest, Deterministic) {
  const ViaPointTask task = viaPoint(2, ViaPointOutcome::kPosition);
  const Eigen::VectorXd omega = randomOmega(20, 1.0, 3);
  expectIdentical(task.execute(omega, Eigen::VectorXd(0), 5),
                  task.execute(omega, Eigen::VectorXd(0), 5));
  EXPECT_NE(task.execute(omega, Eigen::VectorXd(0), 5).outcome,
            task.execute(randomOmega(20, 1.0, 4), Eigen::VectorXd(0), 5).outcome);
}

TEST(ViaPointTaskTest, CustomPointsAndValidation) {
  ViaPointOptions o;
  o.points = {{0.2, 0.1}, {0.4, 0.3}, {0.9, -0.2}};
  o.times = {0.2, 0.5, 0.8};
  const ViaPointTask three(o);
  EXPECT_EQ(three.outcomeDim(), 3);
  ViaPointOptions mismatch;
  mismatch.points = {{0.2, 0.1}};
  mismatch.times = {0.2, 0.4};
  EXPECT_THROW(ViaPointTask{mismatch}, std::invalid_argument);
  ViaPointOptions late;
  late.points = {{0.2, 0.1}};
  late.times = {1.5};
  EXPECT_THROW(ViaPointTask{late}, std::invalid_argument);
  ViaPointOptions count;
  count.count = 3;  // no defaults for three via points
  EXPECT_THROW(ViaPointTask{count}, std::invalid_argument);
  const ViaPointTask one = viaPoint(1, ViaPointOutcome::kDistance);
  EXPECT_THROW(one.execute(Eigen::VectorXd::Zero(10), Eigen::VectorXd(0), 0),
               std::invalid_argument);
  EXPECT_THROW(one.execute(Eigen::VectorXd::Zero(20), Eigen::VectorXd::Zero(2), 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace arl
