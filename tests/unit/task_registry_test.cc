// The task registry (sim/task_registry.h): every field of TaskConfig's oneof has exactly one kind,
// and every kind's task runs, names itself, checks its config and describes its scene.
#include "sim/task_registry.h"

#include <set>

#include <gtest/gtest.h>

namespace arl {
namespace {

// A TaskConfig with only `field` of the oneof set, at its defaults.
pb::TaskConfig defaultConfigFor(const google::protobuf::FieldDescriptor* field) {
  pb::TaskConfig c;
  c.GetReflection()->MutableMessage(&c, field);
  return c;
}

const google::protobuf::OneofDescriptor* taskOneof() {
  return pb::TaskConfig::descriptor()->FindOneofByName("task");
}

TEST(TaskRegistryTest, EveryOneofFieldHasOneKindNamedAfterIt) {
  const auto* oneof = taskOneof();
  ASSERT_NE(oneof, nullptr);
  EXPECT_EQ(static_cast<int>(taskKinds().size()), oneof->field_count());
  for (int i = 0; i < oneof->field_count(); ++i) {
    const auto* field = oneof->field(i);
    const TaskKind& kind = taskKind(defaultConfigFor(field));
    EXPECT_EQ(kind.fieldName(), field->name());
    EXPECT_EQ(static_cast<int>(kind.field()), field->number());
  }
}

TEST(TaskRegistryTest, AnEmptyConfigIsTheFiveLinkArm) {
  EXPECT_EQ(taskKind(pb::TaskConfig()).fieldName(), "five_link");
}

TEST(TaskRegistryTest, EveryKindRunsAtItsDefaults) {
  const auto* oneof = taskOneof();
  std::set<std::string> names;
  for (int i = 0; i < oneof->field_count(); ++i) {
    const pb::TaskConfig c = defaultConfigFor(oneof->field(i));
    SCOPED_TRACE(oneof->field(i)->name());
    const TaskKind& kind = taskKind(c);
    pb::ExperimentConfig experiment;
    *experiment.mutable_task() = c;
    EXPECT_NO_THROW(kind.validate(experiment));
    names.insert(kind.name(c));
    const std::unique_ptr<Task> task = kind.make(c);
    ASSERT_GT(task->parameterDim(), 0);
    ASSERT_GT(task->outcomeDim(), 0);
    const Task::ContextRange range = task->contextRange();
    ASSERT_EQ(range.low.size(), task->contextDim());
    const Eigen::VectorXd context = range.low;
    const Rollout r = task->execute(Eigen::VectorXd::Zero(task->parameterDim()), context, 1);
    ASSERT_EQ(r.outcome.size(), task->outcomeDim());
    if (const auto gt = task->groundTruth(r.outcome)) {
      EXPECT_DOUBLE_EQ(*gt, r.ground_truth);
    }
    const Scene scene = task->scene(r.trajectory);
    EXPECT_EQ(static_cast<int>(scene.outcome_names.size()), task->outcomeDim());
    EXPECT_FALSE(scene.title.empty());
    for (const SceneChain& chain : scene.chains) {
      EXPECT_EQ(chain.joints.rows(), r.trajectory.joint_angles.rows()) << chain.name;
    }
    EXPECT_FALSE(kind.changesAtEpisode(c).has_value());
    EXPECT_NO_THROW(kind.checkOverDds(c));
  }
  EXPECT_EQ(static_cast<int>(names.size()), oneof->field_count()) << "two kinds share a name";
}

TEST(TaskRegistryTest, AKindNamesTheFieldAtFault) {
  pb::ExperimentConfig c;
  c.mutable_task()->mutable_throwing()->set_links(4);
  try {
    taskKind(c.task()).validate(c);
    FAIL() << "four links accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("task.throwing.links"), std::string::npos) << e.what();
  }
}

TEST(TaskRegistryTest, TheThrowingArmHasAJointTrajectoryFromItsFolder) {
  pb::TaskConfig c;
  c.mutable_throwing();
  const TaskKind& kind = taskKind(c);
  const int dim = kind.make(c)->parameterDim();
  const pb::JointTrajectory t = kind.desiredTrajectory(c, Eigen::VectorXd::Zero(dim));
  EXPECT_EQ(t.joints(), 2u);
  EXPECT_EQ(t.positions_size(), 2 * 301);  // 0.6 s at 2 ms, both ends
  EXPECT_EQ(t.velocities_size(), t.positions_size());
  EXPECT_THROW(kind.desiredTrajectory(c, Eigen::VectorXd::Zero(dim + 1)), std::invalid_argument);
}

}  // namespace
}  // namespace arl
