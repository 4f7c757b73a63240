// Tests the grasping task in ODE (sim/grasp_task): determinism, physics sanity (a closed grasp
// lifts the box and the pestle, an open hand leaves them on the table), the Fig. 3 grading and
// its labels, a failed joint, the geometry the rating page draws it with, and the task's
// configuration.
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "services/wiring/config.h"
#include "sim/grasp/grasp_config.h"
#include "sim/grasp/grasp_task.h"

namespace arl {
namespace {

constexpr double kDeg = 3.141592653589793 / 180.0;

// The same three joint targets (degrees) on every finger.
Eigen::VectorXd perFinger(const GraspTask& task, double q1, double q2, double q3) {
  Eigen::VectorXd q(9);
  for (int f = 0; f < 3; ++f) q.segment<3>(3 * f) << q1 * kDeg, q2 * kDeg, q3 * kDeg;
  return task.omegaFor(q);
}

TEST(GraspTaskTest, Dimensions) {
  const GraspTask task{GraspOptions{}};
  EXPECT_EQ(task.parameterDim(), 9);
  EXPECT_EQ(task.outcomeDim(), 3);
  EXPECT_EQ(task.name(), "grasp_box");
  EXPECT_THROW(task.execute(Eigen::VectorXd::Zero(8), Eigen::VectorXd(0), 0),
               std::invalid_argument);
}

TEST(GraspTaskTest, JointTargetsStayInRangeAndInvert) {
  const GraspTask task{GraspOptions{}};
  Eigen::VectorXd w(9);
  w << -30, -1, 0, 1, 30, 2, -2, 0.5, 5;
  const Eigen::VectorXd q = task.jointTargets(w);
  for (int i = 0; i < 9; ++i) {
    EXPECT_GE(q[i], task.options().joint_min[i % 3]);
    EXPECT_LE(q[i], task.options().joint_max[i % 3]);
  }
  const Eigen::VectorXd inner = task.jointTargets(Eigen::VectorXd::Constant(9, 0.7));
  EXPECT_TRUE(task.jointTargets(task.omegaFor(inner)).isApprox(inner, 1e-12));
}

TEST(GraspTaskTest, ClosedGraspLiftsTheBoxUpright) {
  const GraspTask task{GraspOptions{}};
  GraspState s;
  const Rollout r = task.simulate(perFinger(task, 25, 30, 30), &s);
  EXPECT_NEAR(s.lift, 0.10, 0.01);  // lifted with the wrist, and held through the shake
  EXPECT_LT(s.rotation, task.options().upright_degrees);
  EXPECT_EQ(graspLabel(r.ground_truth), 1);
  for (int f = 0; f < 3; ++f) EXPECT_GT(r.outcome[f], 2.0) << "finger " << f;
  // The thumb opposes two fingers: its force balances theirs.
  EXPECT_NEAR(r.outcome[2], r.outcome[0] + r.outcome[1], 0.25 * r.outcome[2]);
}

// What the rating page draws (graspHandGeometry, palmPosition, the frames) is where the
// simulation put things: in a closed grasp that lifts the box, the last frame's fingertips,
// placed by forward kinematics from the palm and the joint angles, hold the box between them at
// its height; at rest the fingers hang straight down, clear of the table.
TEST(GraspTaskTest, DrawingGeometryMatchesTheSimulation) {
  const GraspTask task{GraspOptions{}};
  const GraspHandGeometry g = graspHandGeometry();
  GraspState s;
  const Rollout r = task.simulate(perFinger(task, 25, 30, 30), &s);
  const auto& t = r.trajectory;
  ASSERT_EQ(t.joint_angles.cols(), 9);
  EXPECT_DOUBLE_EQ(t.duration, task.duration());
  EXPECT_DOUBLE_EQ(task.palmPosition(0.0).z(), g.palm_bottom + g.palm_size.z() / 2);
  EXPECT_NEAR(task.palmPosition(task.duration()).z() - task.palmPosition(0.0).z(),
              task.options().lift_height, 1e-12);
  const auto phases = task.phases();
  ASSERT_EQ(phases.size(), 4u);
  for (std::size_t i = 1; i < phases.size(); ++i) EXPECT_GT(phases[i].second, phases[i - 1].second);
  EXPECT_LT(phases.back().second, task.duration() - g.force_window + 1e-9);
  const auto tip = [&](int frame, int f) {
    const Eigen::Vector3d palm =
        task.palmPosition(t.duration * frame / (t.joint_angles.rows() - 1));
    double y = palm.y() + g.finger_y[f], z = palm.z() - g.palm_size.z() / 2, a = 0.0;
    const double toward = g.finger_y[f] > 0 ? -1.0 : 1.0;
    for (int l = 0; l < 3; ++l) {
      a += t.joint_angles(frame, 3 * f + l);
      y += toward * g.link_length[l] * std::sin(a);
      z -= g.link_length[l] * std::cos(a);
    }
    return Eigen::Vector2d(y, z);  // (y, z)
  };
  const double rest_length = g.link_length[0] + g.link_length[1] + g.link_length[2];
  for (int f = 0; f < 3; ++f) {
    EXPECT_NEAR(tip(0, f)[0], g.finger_y[f], 1e-9) << "finger " << f;
    EXPECT_NEAR(tip(0, f)[1], g.palm_bottom - rest_length, 1e-9) << "finger " << f;
    EXPECT_GT(tip(0, f)[1], 0.0) << "finger " << f;
  }
  const int last = static_cast<int>(t.joint_angles.rows()) - 1;
  const Eigen::Vector2d box = t.end_effector.row(last).transpose();  // the object's (y, z)
  const double half_width = task.options().box_size.y() / 2, reach = 2 * g.link_radius + 0.005;
  for (int f : {0, 2}) {  // a finger (finger 2 sits behind it) and the thumb
    const Eigen::Vector2d p = tip(last, f);
    EXPECT_NEAR(std::abs(p[0] - box[0]), half_width, reach) << "finger " << f << " at " << p;
    EXPECT_NEAR(p[1], box[1], 0.02) << "finger " << f << " at " << p;
  }
}

TEST(GraspTaskTest, OpenHandLeavesTheBoxOnTheTable) {
  const GraspTask task{GraspOptions{}};
  GraspState s;
  const Rollout r = task.simulate(perFinger(task, -5, 5, 5), &s);
  EXPECT_LT(std::abs(s.lift), 0.005);
  EXPECT_EQ(r.outcome.norm(), 0.0);  // no finger touches the box
  EXPECT_EQ(graspLabel(r.ground_truth), -1);
}

TEST(GraspTaskTest, ClosedGraspLiftsThePestle) {
  GraspOptions o;
  o.object = GraspObject::kPestle;
  const GraspTask task{o};
  EXPECT_EQ(task.name(), "grasp_pestle");
  GraspState s;
  const Rollout r = task.simulate(perFinger(task, 25, 30, 30), &s);
  EXPECT_GT(s.lift, 0.09);
  EXPECT_EQ(graspLabel(r.ground_truth), 1);
  GraspState open;
  EXPECT_EQ(graspLabel(task.simulate(perFinger(task, -5, 5, 5), &open).ground_truth), -1);
}

TEST(GraspTaskTest, DeterministicAcrossRunsAndThreads) {
  const GraspTask task{GraspOptions{}};
  Eigen::VectorXd w(9);
  w << 0.3, -0.2, 0.9, 1.1, 0.1, -0.4, 0.6, 0.2, 0.0;
  const Rollout a = task.execute(w, Eigen::VectorXd(0), 7);
  Rollout b, c;
  std::thread t1([&] { b = task.execute(w, Eigen::VectorXd(0), 7); });
  std::thread t2([&] { c = task.execute(w, Eigen::VectorXd(0), 7); });
  t1.join();
  t2.join();
  for (const Rollout* r : {&b, &c}) {
    EXPECT_EQ(a.outcome, r->outcome);  // bit for bit
    EXPECT_EQ(a.ground_truth, r->ground_truth);
    EXPECT_EQ(a.trajectory.joint_angles, r->trajectory.joint_angles);
    EXPECT_EQ(a.trajectory.end_effector, r->trajectory.end_effector);
  }
}

TEST(GraspTaskTest, GradeFollowsFigure3) {
  const GraspTask task{GraspOptions{}};
  // Failed: not lifted, or dropped.
  EXPECT_EQ(task.grade({0.0, 0.0}), -1000.0);
  EXPECT_EQ(graspLabel(task.grade({0.04, 0.0})), -1);
  EXPECT_GT(task.grade({0.04, 0.0}), task.grade({0.01, 0.0}));
  // Stable but rotated, falling with the rotation.
  EXPECT_EQ(graspLabel(task.grade({0.1, 30.0})), 0);
  EXPECT_GT(task.grade({0.1, 20.0}), task.grade({0.1, 60.0}));
  EXPECT_EQ(graspLabel(task.grade({0.1, 170.0})), 0);
  // Stable and upright.
  EXPECT_EQ(task.grade({0.1, 0.0}), 1000.0);
  EXPECT_EQ(graspLabel(task.grade({0.1, 9.9})), 1);
  EXPECT_GT(task.grade({0.1, 1.0}), task.grade({0.1, 8.0}));
  // Every upright grade beats every rotated one, which beats every failed one.
  EXPECT_GT(task.grade({0.1, 9.99}), task.grade({0.1, 10.01}) + 300.0);
  EXPECT_GT(task.grade({0.1, 89.0}), task.grade({0.049, 0.0}) + 300.0);
}

TEST(GraspTaskTest, LimpThumbJointBreaksTheBoxGrasp) {
  GraspOptions o;
  o.failure = JointFailure{2, 2, JointFailureMode::kLimp};
  const GraspTask broken{o};
  const GraspTask intact{GraspOptions{}};
  const Eigen::VectorXd w = perFinger(intact, 25, 30, 30);
  EXPECT_EQ(graspLabel(intact.execute(w, Eigen::VectorXd(0), 0).ground_truth), 1);
  EXPECT_EQ(graspLabel(broken.execute(w, Eigen::VectorXd(0), 0).ground_truth), -1);
}

TEST(GraspTaskTest, WeakThumbJointBreaksTheBoxGraspAndIsConfigurable) {
  const pb::ExperimentConfig c = parseConfig(
      "task { grasp { joint_failure { finger: 2 joint: 2 mode: JOINT_WEAK after_episode: 1 } } }",
      "test");
  const GraspOptions o = graspOptionsFor(c.task().grasp(), 1);
  ASSERT_TRUE(o.failure.has_value());
  EXPECT_EQ(o.failure->mode, JointFailureMode::kWeak);
  const GraspTask broken{o};
  EXPECT_EQ(
      graspLabel(broken.execute(perFinger(broken, 25, 30, 30), Eigen::VectorXd(0), 0).ground_truth),
      -1);
}

// The failure of configs/grasp_box_joint_failure.txtpb (read from it): finger 0's middle joint
// stuck at the open pose. The good grasp no longer holds the box upright, but it is still lifted by
// the other finger and the thumb (its outcome moves to a new region, not to the one "failed"
// point), and the hand can compensate with another grasp (found by sampling around the good one,
// grasp_labels 40 box 0.5 0.02 5 1.0 0:1:stuck).
TEST(GraspTaskTest, StuckMiddleJointRotatesTheGraspButAdmitsAnother) {
  const pb::ExperimentConfig c =
      loadConfig(std::string(ARL_SOURCE_DIR) + "/configs/grasp_box_joint_failure.txtpb", {});
  const pb::GraspConfig& g = c.task().grasp();
  const GraspOptions o = graspOptionsFor(g, g.joint_failure().after_episode());
  ASSERT_TRUE(o.failure.has_value());
  EXPECT_EQ(o.failure->finger, 0);
  EXPECT_EQ(o.failure->joint, 1);
  EXPECT_EQ(o.failure->mode, JointFailureMode::kStuck);
  const GraspTask broken{o};
  const GraspTask intact{GraspOptions{}};
  const Eigen::VectorXd good = perFinger(intact, 25, 30, 30);
  EXPECT_EQ(graspLabel(intact.execute(good, Eigen::VectorXd(0), 0).ground_truth), 1);
  const Rollout rotated = broken.execute(good, Eigen::VectorXd(0), 0);
  EXPECT_EQ(graspLabel(rotated.ground_truth), 0);
  EXPECT_GT(rotated.outcome[1], 1.0);  // the other finger and the thumb still hold it
  EXPECT_GT(rotated.outcome[2], 1.0);
  EXPECT_GT(rotated.outcome[3], 1.0);  // the rotation feature: > 10 degrees
  Eigen::VectorXd q(9);
  q << 20.8, 26.2, 40.8, 29.1, 35.8, 21.1, 27.7, 33.0, 36.8;
  EXPECT_EQ(
      graspLabel(broken.execute(broken.omegaFor(q * kDeg), Eigen::VectorXd(0), 0).ground_truth), 1);
}

TEST(GraspConfigTest, ParsesIntoTheTask) {
  const pb::ExperimentConfig c = parseConfig(
      "task { grasp { object: GRASP_PESTLE gain_scale: 0.7 joint_failure { finger: 1 joint: 0 "
      "mode: JOINT_STUCK after_episode: 60 } } }",
      "test");
  validateConfig(c);
  EXPECT_EQ(taskName(c), "grasp_pestle");
  const std::unique_ptr<Task> task = makeTask(c.task());
  EXPECT_EQ(task->name(), "grasp_pestle");
  EXPECT_EQ(task->outcomeDim(), 3);
  EXPECT_FALSE(graspJointFailed(c.task().grasp(), 59));
  EXPECT_TRUE(graspJointFailed(c.task().grasp(), 60));
  EXPECT_FALSE(graspOptionsFor(c.task().grasp(), 59).failure.has_value());
  const GraspOptions broken = graspOptionsFor(c.task().grasp(), 60);
  ASSERT_TRUE(broken.failure.has_value());
  EXPECT_EQ(broken.failure->finger, 1);
  EXPECT_EQ(broken.failure->joint, 0);
  EXPECT_EQ(broken.failure->mode, JointFailureMode::kStuck);
  EXPECT_DOUBLE_EQ(broken.gain_scale, 0.7);
  // The task travels to workers as text and comes back the same.
  EXPECT_EQ(parseTaskConfig(taskConfigText(c.task())).DebugString(), c.task().DebugString());
}

TEST(GraspConfigTest, BadFieldsNameThemselves) {
  auto error = [](const std::string& text) {
    try {
      validateConfig(parseConfig(text, "test"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("task { grasp { gain_scale: 0 } }").find("task.grasp.gain_scale"),
            std::string::npos);
  EXPECT_NE(error("task { grasp { upright_degrees: 95 } }").find("task.grasp.upright_degrees"),
            std::string::npos);
  EXPECT_NE(error("task { grasp { joint_failure { finger: 3 } } }")
                .find("task.grasp.joint_failure.finger"),
            std::string::npos);
}

}  // namespace
}  // namespace arl
