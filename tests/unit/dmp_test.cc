// Tests the discrete DMP (Dmp): convergence to the goal, basis locality, linearity, validation.
#include "sim/dmp.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace arl {
namespace {

// An independent reference: the continuous DMP of Ijspeert et al. written out from the formulas
// in sim/dmp.h (not with the Dmp class), integrated with classical RK4 at a fine step.
//   tau z' = a_z (b_z (g - y) - z) + f(x),  tau y' = z,  tau x' = -a_x x,
//   f(x) = a_z b_z x sum_i psi_i w_i / sum_i psi_i,  psi_i = exp(-h_i (x - c_i)^2),
//   c_i = exp(-a_x i / (B - 1)),  h_i = -ln(overlap) / (c_{i+1} - c_i)^2,  h_{B-1} = h_{B-2}.
struct ReferenceDmp {
  double tau, a_z = 25.0, b_z = 6.25, a_x = 2.0, overlap = 0.5;
  std::vector<double> c, h, w;
  double g, y0;

  double forcing(double x) const {
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const double psi = std::exp(-h[i] * (x - c[i]) * (x - c[i]));
      num += psi * w[i];
      den += psi;
    }
    return a_z * b_z * x * num / den;
  }
  // d/dt of (y, z, x).
  std::array<double, 3> derivative(const std::array<double, 3>& s) const {
    const double y = s[0], z = s[1], x = s[2];
    return {z / tau, (a_z * (b_z * (g - y) - z) + forcing(x)) / tau, -a_x * x / tau};
  }
  // y at each of the times (ascending).
  std::vector<double> positions(const std::vector<double>& times, double dt) const {
    std::array<double, 3> s{y0, 0.0, 1.0};
    std::vector<double> out;
    double t = 0.0;
    for (double target : times) {
      while (t + 0.5 * dt < target) {
        auto add = [](std::array<double, 3> a, const std::array<double, 3>& d, double k) {
          for (int i = 0; i < 3; ++i) a[i] += k * d[i];
          return a;
        };
        const auto k1 = derivative(s);
        const auto k2 = derivative(add(s, k1, 0.5 * dt));
        const auto k3 = derivative(add(s, k2, 0.5 * dt));
        const auto k4 = derivative(add(s, k3, dt));
        for (int i = 0; i < 3; ++i) s[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        t += dt;
      }
      out.push_back(s[0]);
    }
    return out;
  }
};

ReferenceDmp reference(double tau, int basis, const std::vector<double>& w, double y0, double g) {
  ReferenceDmp r;
  r.tau = tau;
  r.w = w;
  r.y0 = y0;
  r.g = g;
  for (int i = 0; i < basis; ++i) r.c.push_back(std::exp(-r.a_x * i / (basis - 1.0)));
  for (int i = 0; i + 1 < basis; ++i) {
    r.h.push_back(-std::log(r.overlap) / ((r.c[i + 1] - r.c[i]) * (r.c[i + 1] - r.c[i])));
  }
  r.h.push_back(r.h.back());
  return r;
}

// Against the independent reference at tau = 1 and tau = 2.5 (a DMP that ignored tau in the
// phase or in the transformation system, dropped the phase factor of the forcing term or
// flipped its sign would be off by far more than the tolerance).
TEST(DmpTest, MatchesAnIndependentIntegrationAtSeveralDurations) {
  for (const double tau : {1.0, 2.5}) {
    const int basis = 6;
    const std::vector<double> w = {0.8, -1.2, 0.5, 1.5, -0.7, 0.3};
    const double y0 = 0.2, g = -0.4;
    const Dmp dmp(1, DmpParameters{basis, tau});
    const double dt = 1e-4;
    const DmpTrajectory t =
        dmp.integrate(Eigen::VectorXd::Constant(1, y0), Eigen::VectorXd::Constant(1, g),
                      Eigen::Map<const Eigen::VectorXd>(w.data(), basis), dt);
    const std::vector<double> times = {0.1 * tau, 0.25 * tau, 0.5 * tau, 0.75 * tau, tau};
    const std::vector<double> expected = reference(tau, basis, w, y0, g).positions(times, 1e-5);
    double span = 0.0;
    for (std::size_t k = 0; k < times.size(); ++k) {
      const Eigen::Index s = std::lround(times[k] / dt);
      EXPECT_NEAR(t.position(s, 0), expected[k], 2e-3) << "tau " << tau << " t " << times[k];
      span = std::max(span, std::abs(expected[k] - y0));
    }
    EXPECT_GT(span, 0.3) << "the forcing term moved the trajectory visibly";
    // The reported velocity is dy/dt in seconds, not in phase time.
    const Eigen::Index mid = std::lround(0.5 * tau / dt);
    const double fd = (t.position(mid + 1, 0) - t.position(mid - 1, 0)) / (2.0 * dt);
    EXPECT_NEAR(t.velocity(mid, 0), fd, 1e-2 * std::max(1.0, std::abs(fd)));
  }
}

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
