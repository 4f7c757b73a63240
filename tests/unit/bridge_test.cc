// Tests the hardware bridge's pieces without a robot: the frame encoding byte for byte (as
// docs/HARDWARE.md documents it), bad and late frames, the frame size limit both ways, and the
// joint limits check, each bound in each direction.
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "hardware/bridge/frame_socket.h"
#include "hardware/bridge/joint_limits.h"
#include "sim/task_registry.h"

namespace arl::hw {
namespace {

using namespace std::chrono_literals;

struct Pair {
  Pair() {
    int fds[2];
    EXPECT_EQ(::socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK, 0, fds), 0);
    a = FrameSocket(fds[0]);
    raw = fds[1];
  }
  ~Pair() { ::close(raw); }
  FrameSocket a;
  int raw = -1;
};

TEST(BridgeFrameTest, HelloIsEncodedAsDocumented) {
  Pair p;
  pb::BridgeFrame f;
  f.mutable_hello()->set_protocol_version(1);
  f.mutable_hello()->set_bridge_id("b");
  p.a.send(f, Clock::now() + 1s);
  unsigned char buf[64];
  const ssize_t n = ::read(p.raw, buf, sizeof(buf));
  const unsigned char expected[] = {0, 0, 0, 7, 0x22, 0x05, 0x08, 0x01, 0x12, 0x01, 0x62};
  ASSERT_EQ(n, static_cast<ssize_t>(sizeof(expected)));
  for (std::size_t i = 0; i < sizeof(expected); ++i) EXPECT_EQ(buf[i], expected[i]) << i;
}

TEST(BridgeFrameTest, RoundTripAcrossPartialWrites) {
  Pair p;
  pb::BridgeFrame f;
  f.mutable_outcome()->set_episode_id(42);
  for (int i = 0; i < 1000; ++i) f.mutable_outcome()->add_outcome(i * 0.5);
  std::string body;
  f.SerializeToString(&body);
  const std::uint32_t n = static_cast<std::uint32_t>(body.size());
  std::string wire{static_cast<char>(n >> 24), static_cast<char>(n >> 16),
                   static_cast<char>(n >> 8), static_cast<char>(n)};
  wire += body;
  // Written in two pieces: the reader must assemble them.
  ASSERT_EQ(::write(p.raw, wire.data(), 3), 3);
  ASSERT_EQ(::write(p.raw, wire.data() + 3, wire.size() - 3),
            static_cast<ssize_t>(wire.size() - 3));
  const pb::BridgeFrame back = p.a.receive(Clock::now() + 1s);
  ASSERT_TRUE(back.has_outcome());
  EXPECT_EQ(back.outcome().episode_id(), 42u);
  EXPECT_EQ(back.outcome().outcome_size(), 1000);
  EXPECT_EQ(back.outcome().outcome(999), 499.5);
}

TEST(BridgeFrameTest, SilenceTimesOutAndOversizeIsAProtocolError) {
  {
    Pair p;
    const auto t0 = Clock::now();
    try {
      p.a.receive(Clock::now() + 150ms);
      FAIL() << "no timeout";
    } catch (const BridgeError& e) {
      EXPECT_EQ(e.kind(), BridgeError::Kind::kTimeout);
    }
    EXPECT_LT(Clock::now() - t0, 1s);
  }
  {
    Pair p;
    const unsigned char huge[] = {0xff, 0xff, 0xff, 0xff};
    ASSERT_EQ(::write(p.raw, huge, 4), 4);
    try {
      p.a.receive(Clock::now() + 1s);
      FAIL() << "oversize frame accepted";
    } catch (const BridgeError& e) {
      EXPECT_EQ(e.kind(), BridgeError::Kind::kProtocol);
    }
  }
  {
    Pair p;
    ::close(p.raw);
    p.raw = ::dup(0);  // keep the destructor's close harmless
    try {
      p.a.receive(Clock::now() + 1s);
      FAIL() << "closed peer not noticed";
    } catch (const BridgeError& e) {
      EXPECT_EQ(e.kind(), BridgeError::Kind::kClosed);
    }
  }
}

pb::JointTrajectory twoJoints() {
  pb::JointTrajectory t;
  t.set_joints(2);
  t.set_time_step(0.1);
  // Frame 0: rest; frame 1: joint 1 moves at 0.5 rad/s (acceleration 5 rad/s^2).
  for (double v : {0.0, 0.0, 0.0, 0.05}) t.add_positions(v);
  for (double v : {0.0, 0.0, 0.0, 0.5}) t.add_velocities(v);
  return t;
}

JointLimits limits(double q, double v, double a) {
  JointLimits l;
  l.position_min = {-q, -q};
  l.position_max = {q, q};
  l.velocity_max = {v, v};
  l.acceleration_max = {a, a};
  return l;
}

TEST(JointLimitsTest, AcceptsWithinAndNamesEachViolation) {
  EXPECT_FALSE(checkTrajectory(twoJoints(), limits(1, 1, 10)).has_value());
  const auto pos = checkTrajectory(twoJoints(), limits(0.01, 1, 10));
  ASSERT_TRUE(pos.has_value());
  EXPECT_NE(pos->find("position (max) limit: joint 1 at frame 1"), std::string::npos) << *pos;
  const auto vel = checkTrajectory(twoJoints(), limits(1, 0.4, 10));
  ASSERT_TRUE(vel.has_value());
  EXPECT_NE(vel->find("velocity limit: joint 1 at frame 1 (t = 0.1 s) is 0.5, the limit 0.4"),
            std::string::npos)
      << *vel;
  const auto acc = checkTrajectory(twoJoints(), limits(1, 1, 4));
  ASSERT_TRUE(acc.has_value());
  EXPECT_NE(acc->find("acceleration limit: joint 1 at frame 1"), std::string::npos) << *acc;
  pb::JointTrajectory three = twoJoints();
  three.set_joints(3);
  EXPECT_TRUE(checkTrajectory(three, limits(1, 1, 10)).has_value());
}

TEST(JointLimitsTest, RobotInfoListsMustMatchTheJoints) {
  pb::RobotInfo info;
  info.set_joints(2);
  for (int j = 0; j < 2; ++j) {
    info.add_position_min(-1);
    info.add_position_max(1);
    info.add_velocity_max(1);
  }
  info.add_acceleration_max(1);  // one short
  EXPECT_THROW(limitsFrom(info), BridgeError);
  info.add_acceleration_max(1);
  EXPECT_EQ(limitsFrom(info).acceleration_max.size(), 2u);
}

// Issue 21, item 8: every limit in both directions. One joint at rest, the other (joint 1)
// driven to a value; the limits are asymmetric and differ per joint, so that a bound taken from
// the wrong side or the wrong joint lets the frame through.
pb::JointTrajectory oneFrameOfJoint1(double q1_first, double v1_first, double q1, double v1) {
  pb::JointTrajectory t;
  t.set_joints(2);
  t.set_time_step(0.5);
  for (double v : {0.0, q1_first, 0.0, q1}) t.add_positions(v);
  for (double v : {0.0, v1_first, 0.0, v1}) t.add_velocities(v);
  return t;
}

JointLimits asymmetric() {
  JointLimits l;
  l.position_min = {-3.0, -0.5};  // joint 1 may go to -0.5 below and 2 above
  l.position_max = {3.0, 2.0};
  l.velocity_max = {9.0, 1.5};
  l.acceleration_max = {90.0, 4.0};
  return l;
}

std::string why(const pb::JointTrajectory& t) {
  const auto v = checkTrajectory(t, asymmetric());
  return v ? *v : std::string();
}

TEST(JointLimitsTest, EachPositionBoundHoldsOnItsSide) {
  EXPECT_EQ(why(oneFrameOfJoint1(0, 0, 1.9, 0)), "");
  EXPECT_EQ(why(oneFrameOfJoint1(0, 0, -0.4, 0)), "");
  EXPECT_EQ(why(oneFrameOfJoint1(2.0, 0, 2.0, 0)), "") << "the upper bound itself is allowed";
  EXPECT_EQ(why(oneFrameOfJoint1(-0.5, 0, -0.5, 0)), "") << "the lower bound itself is allowed";
  EXPECT_EQ(why(oneFrameOfJoint1(0, 0, 2.1, 0)),
            "position (max) limit: joint 1 at frame 1 (t = 0.5 s) is 2.1, the limit 2");
  EXPECT_EQ(why(oneFrameOfJoint1(0, 0, -0.6, 0)),
            "position (min) limit: joint 1 at frame 1 (t = 0.5 s) is -0.6, the limit -0.5");
  EXPECT_EQ(why(oneFrameOfJoint1(-0.6, 0, 0, 0)),
            "position (min) limit: joint 1 at frame 0 (t = 0 s) is -0.6, the limit -0.5");
}

TEST(JointLimitsTest, TheVelocityBoundHoldsInBothDirections) {
  EXPECT_EQ(why(oneFrameOfJoint1(0, 1.4, 0, 1.5)), "") << "the bound itself is allowed";
  EXPECT_EQ(why(oneFrameOfJoint1(0, -1.4, 0, -1.5)), "");
  EXPECT_EQ(why(oneFrameOfJoint1(0, 1.4, 0, 1.6)),
            "velocity limit: joint 1 at frame 1 (t = 0.5 s) is 1.6, the limit 1.5");
  EXPECT_EQ(why(oneFrameOfJoint1(0, -1.4, 0, -1.6)),
            "velocity limit: joint 1 at frame 1 (t = 0.5 s) is -1.6, the limit 1.5");
  EXPECT_EQ(why(oneFrameOfJoint1(0, -1.6, 0, -1.5)),
            "velocity limit: joint 1 at frame 0 (t = 0 s) is -1.6, the limit 1.5");
}

TEST(JointLimitsTest, TheAccelerationBoundHoldsSpeedingUpAndSlowingDown) {
  // dt = 0.5 s: a velocity change of 2 rad/s is 4 rad/s^2, the limit; 2.5 is 5.
  EXPECT_EQ(why(oneFrameOfJoint1(0, -1.0, 0, 1.0)), "");
  EXPECT_EQ(why(oneFrameOfJoint1(0, 1.0, 0, -1.0)), "");
  const std::string up = why(oneFrameOfJoint1(0, -1.0, 0, 1.25));
  EXPECT_EQ(up, "acceleration limit: joint 1 at frame 1 (t = 0.5 s) is 4.5, the limit 4");
  const std::string down = why(oneFrameOfJoint1(0, 1.0, 0, -1.0 - 0.25));
  EXPECT_EQ(down, "acceleration limit: joint 1 at frame 1 (t = 0.5 s) is -4.5, the limit 4");
}

TEST(JointLimitsTest, ANonFiniteValueAnywhereIsRefused) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(why(oneFrameOfJoint1(0, 0, nan, 0)).find("finite-value"), std::string::npos);
  EXPECT_NE(why(oneFrameOfJoint1(0, 0, 0, nan)).find("finite-value"), std::string::npos);
  EXPECT_NE(why(oneFrameOfJoint1(0, 0, 0, inf)).find("finite-value"), std::string::npos);
  EXPECT_NE(why(oneFrameOfJoint1(0, -inf, 0, 0)).find("finite-value"), std::string::npos);
}

TEST(JointLimitsTest, AMalformedTrajectoryIsRefusedBeforeItsValues) {
  pb::JointTrajectory t = oneFrameOfJoint1(0, 0, 0, 0);
  t.set_time_step(0.0);
  EXPECT_EQ(why(t), "malformed trajectory: time_step must be > 0");
  t = oneFrameOfJoint1(0, 0, 0, 0);
  t.add_velocities(0.0);
  EXPECT_NE(why(t).find("malformed trajectory"), std::string::npos);
  t = oneFrameOfJoint1(0, 0, 0, 0);
  t.add_positions(0.0);
  EXPECT_NE(why(t).find("malformed trajectory"), std::string::npos);
}

// The frame size limit in both directions: a frame beyond it is neither sent nor read (an
// announced length just above it is refused before any body is read; one at it is awaited).
TEST(BridgeFrameTest, TheFrameLimitHoldsInBothDirections) {
  {
    Pair p;
    pb::BridgeFrame big;
    for (std::uint32_t i = 0; i <= kMaxFrameBytes / 8; ++i) big.mutable_outcome()->add_outcome(1.0);
    try {
      p.a.send(big, Clock::now() + 300ms);
      FAIL() << "a frame beyond the limit was sent";
    } catch (const BridgeError& e) {
      EXPECT_EQ(e.kind(), BridgeError::Kind::kProtocol) << e.what();
    }
    char byte;
    EXPECT_EQ(::recv(p.raw, &byte, 1, MSG_DONTWAIT), -1) << "bytes of a refused frame were written";
  }
  const auto announce = [](Pair& p, std::uint32_t n) {
    const unsigned char head[] = {
        static_cast<unsigned char>(n >> 24), static_cast<unsigned char>(n >> 16),
        static_cast<unsigned char>(n >> 8), static_cast<unsigned char>(n)};
    ASSERT_EQ(::write(p.raw, head, 4), 4);
  };
  {
    Pair p;
    announce(p, kMaxFrameBytes + 1);
    try {
      p.a.receive(Clock::now() + 200ms);
      FAIL() << "a frame announced beyond the limit was awaited";
    } catch (const BridgeError& e) {
      EXPECT_EQ(e.kind(), BridgeError::Kind::kProtocol) << e.what();
    }
  }
  {
    Pair p;
    announce(p, kMaxFrameBytes);
    try {
      p.a.receive(Clock::now() + 200ms);
      FAIL() << "no body came, yet a frame was read";
    } catch (const BridgeError& e) {
      EXPECT_EQ(e.kind(), BridgeError::Kind::kTimeout)
          << "a frame at the limit is allowed: " << e.what();
    }
  }
}

TEST(DesiredTrajectoryTest, FiveLinkAndGraspHaveJointsViaPointDoesNot) {
  pb::TaskConfig five;
  five.mutable_five_link();
  const pb::JointTrajectory t = taskKind(five).desiredTrajectory(five, Eigen::VectorXd::Zero(100));
  EXPECT_EQ(t.joints(), 5u);
  EXPECT_EQ(t.positions_size(), 5 * 1001);  // 1 s at 1 ms, both ends
  EXPECT_EQ(t.velocities_size(), t.positions_size());
  pb::TaskConfig grasp;
  grasp.mutable_grasp();
  const pb::JointTrajectory g =
      taskKind(grasp).desiredTrajectory(grasp, Eigen::VectorXd::Constant(9, 1.0));
  EXPECT_EQ(g.joints(), 9u);
  EXPECT_EQ(g.positions(0), 0.0);  // starts open
  pb::TaskConfig via;
  via.mutable_via_point();
  EXPECT_THROW(taskKind(via).desiredTrajectory(via, Eigen::VectorXd::Zero(20)),
               std::invalid_argument);
}

}  // namespace
}  // namespace arl::hw
