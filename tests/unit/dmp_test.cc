// Tests the discrete DMP (Dmp): convergence to the goal, basis locality, linearity, validation.
#include "sim/dmp.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace arl {
namespace {

TEST(DmpTest, ZeroWeightsReachTheGoal) {
  // Without forcing, the critically damped system (omega_n = sqrt(25 * 6.25) = 12.5 / s) leaves
  // (1 + 12.5) exp(-12.5) ~ 5e-5 of the initial error at t = tau = 1.
  const Dmp dmp(3, DmpParameters{});
  const Eigen::Vector3d start(0.0, 1.0, -2.0);
  const Eigen::Vector3d goal(1.0, -1.0, 0.5);
  const DmpTrajectory t = dmp.integrate(start, goal, Eigen::VectorXd::Zero(60), 0.001);
  ASSERT_EQ(t.position.rows(), 1001);
  ASSERT_EQ(t.position.cols(), 3);
  EXPECT_EQ(t.time_step, 0.001);
  EXPECT_EQ(Eigen::Vector3d(t.position.row(0).transpose()), start);
  const Eigen::Vector3d end = t.position.row(1000).transpose();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(end[i], goal[i], 1e-3) << "dof " << i;
    EXPECT_NE(end[i], start[i]);
  }
  // Starts from rest, and is nearly at rest at the end.
  EXPECT_EQ(t.velocity.row(0).norm(), 0.0);
  EXPECT_LT(t.velocity.row(1000).norm(), 0.05);
  // A critically damped approach from rest never overshoots: each dof moves monotonically.
  for (int i = 0; i < 3; ++i) {
    const double dir = goal[i] > start[i] ? 1.0 : -1.0;
    for (int s = 1; s <= 1000; ++s) {
      ASSERT_GE(dir * (t.position(s, i) - t.position(s - 1, i)), -1e-12)
          << "dof " << i << " step " << s;
    }
  }
}

TEST(DmpTest, ZeroWeightsAtGoalStayPut) {
  const Dmp dmp(2, DmpParameters{});
  const Eigen::Vector2d x(0.3, -0.7);
  const DmpTrajectory t = dmp.integrate(x, x, Eigen::VectorXd::Zero(40), 0.01);
  for (int s = 0; s < t.position.rows(); ++s) {
    EXPECT_EQ(Eigen::Vector2d(t.position.row(s).transpose()), x);
  }
}

TEST(DmpTest, OneWeightChangesTheTrajectoryMainlyNearItsBasis) {
  DmpParameters p;
  p.basis_functions = 20;
  const Dmp dmp(2, p);
  const double dt = 0.001;
  const Eigen::Vector2d start(0.0, 0.0), goal(1.0, 2.0);
  const DmpTrajectory base = dmp.integrate(start, goal, Eigen::VectorXd::Zero(40), dt);
  for (const int j : {5, 10, 15}) {
    Eigen::VectorXd omega = Eigen::VectorXd::Zero(40);
    const double w = 0.5;
    omega[j] = w;  // dof 0 (dof-major), basis j
    const DmpTrajectory t = dmp.integrate(start, goal, omega, dt);
    // dof 1 is untouched, bit for bit.
    EXPECT_EQ(t.position.col(1), base.position.col(1)) << "basis " << j;
    const Eigen::VectorXd diff = (t.position.col(0) - base.position.col(0)).cwiseAbs();
    Eigen::Index peak_step = 0;
    const double peak = diff.maxCoeff(&peak_step);
    ASSERT_GT(peak, 1e-3) << "basis " << j;
    // The attractor shift w x psi_j / sum psi is at most w, and a critically damped system
    // driven from rest does not overshoot its input.
    EXPECT_LE(peak, w) << "basis " << j;
    // Basis j is centred at t_j = j / (b - 1) of the duration; the response peaks there or
    // shortly after (the system's time constant is 1 / 12.5 s = 0.08 s).
    const double t_j = static_cast<double>(j) / 19.0;
    const double t_peak = static_cast<double>(peak_step) * dt;
    EXPECT_GE(t_peak, t_j - 0.05) << "basis " << j;
    EXPECT_LE(t_peak, t_j + 0.2) << "basis " << j;
    // Far before t_j the change is small.
    for (Eigen::Index s = 0; s < diff.size(); ++s) {
      if (static_cast<double>(s) * dt < t_j - 0.3) {
        ASSERT_LT(diff[s], 0.1 * peak) << "basis " << j << " t " << s * dt;
      }
    }
    // And the same weight on a neighbouring basis peaks later when its centre is later.
    if (j < 15) {
      Eigen::VectorXd later = Eigen::VectorXd::Zero(40);
      later[j + 5] = w;
      const DmpTrajectory t2 = dmp.integrate(start, goal, later, dt);
      Eigen::Index peak2 = 0;
      (t2.position.col(0) - base.position.col(0)).cwiseAbs().maxCoeff(&peak2);
      EXPECT_GT(peak2, peak_step) << "basis " << j;
    }
  }
}

TEST(DmpTest, TrajectoryIsAffineInTheWeights) {
  // The forcing term is linear in omega and so is the (linear) transformation system.
  const Dmp dmp(2, DmpParameters{10, 1.0});
  const Eigen::Vector2d start(0.0, 0.0), goal(1.0, 0.0);
  Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(20, -1.0, 1.0);
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(20, 0.5, -0.25);
  const auto y = [&](const Eigen::VectorXd& w) {
    return dmp.integrate(start, goal, w, 0.01).position;
  };
  const Eigen::MatrixXd zero = y(Eigen::VectorXd::Zero(20));
  const Eigen::MatrixXd lhs = y(a + 2.0 * b) - zero;
  const Eigen::MatrixXd rhs = (y(a) - zero) + 2.0 * (y(b) - zero);
  EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(lhs.cwiseAbs().maxCoeff(), 0.1);
}

TEST(DmpTest, BasisIsNormalisedAndPeaksAtItsCentre) {
  const Dmp dmp(1, DmpParameters{});
  ASSERT_EQ(dmp.centres().size(), 20);
  EXPECT_NEAR(dmp.centres()[0], 1.0, 1e-15);              // phase at t = 0
  EXPECT_NEAR(dmp.centres()[19], std::exp(-2.0), 1e-15);  // phase at t = tau
  for (int j = 0; j < 20; ++j) {
    const Eigen::VectorXd psi = dmp.basis(dmp.centres()[j]);
    EXPECT_NEAR(psi.sum(), 1.0, 1e-12);
    Eigen::Index best = 0;
    psi.maxCoeff(&best);
    EXPECT_EQ(best, j);
    EXPECT_GE(psi.minCoeff(), 0.0);
  }
  // Neighbours meet at `overlap`: psi_j(c_{j+1}) = exp(-h_j (c_{j+1} - c_j)^2) = 0.5.
  const double c0 = dmp.centres()[0], c1 = dmp.centres()[1];
  EXPECT_NEAR(std::exp(-dmp.widths()[0] * (c1 - c0) * (c1 - c0)), 0.5, 1e-12);
}

TEST(DmpTest, WrongSizesThrow) {
  const Dmp dmp(2, DmpParameters{10, 1.0});
  EXPECT_EQ(dmp.parameterCount(), 20);
  const Eigen::Vector2d x(0.0, 0.0);
  EXPECT_THROW(dmp.integrate(x, x, Eigen::VectorXd::Zero(19), 0.01), std::invalid_argument);
  EXPECT_THROW(dmp.integrate(x, x, Eigen::VectorXd::Zero(21), 0.01), std::invalid_argument);
  EXPECT_THROW(dmp.integrate(x, x, Eigen::VectorXd::Zero(0), 0.01), std::invalid_argument);
  EXPECT_THROW(dmp.integrate(Eigen::Vector3d::Zero(), x, Eigen::VectorXd::Zero(20), 0.01),
               std::invalid_argument);
  EXPECT_THROW(dmp.integrate(x, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(20), 0.01),
               std::invalid_argument);
  EXPECT_THROW(dmp.integrate(x, x, Eigen::VectorXd::Zero(20), 0.0), std::invalid_argument);
  EXPECT_NO_THROW(dmp.integrate(x, x, Eigen::VectorXd::Zero(20), 0.01));
}

TEST(DmpTest, InvalidParametersThrow) {
  EXPECT_THROW(Dmp(0, DmpParameters{}), std::invalid_argument);
  EXPECT_THROW(Dmp(1, DmpParameters{1, 1.0}), std::invalid_argument);
  EXPECT_THROW(Dmp(1, DmpParameters{10, 0.0}), std::invalid_argument);
  DmpParameters bad_overlap;
  bad_overlap.overlap = 1.0;
  EXPECT_THROW(Dmp(1, bad_overlap), std::invalid_argument);
}

}  // namespace
}  // namespace arl
