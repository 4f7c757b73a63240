// The scene of every registered task (sim/scene.h) and its serialization for the rating page
// (clients/expert/web/query_view.h): sizes consistent with the rollout's display trajectory and
// the task's outcome, for a default config of each kind, reached through the registry alone.
#include <string>

#include <gtest/gtest.h>

#include "clients/expert/web/query_view.h"
#include "services/common/convert.h"
#include "services/wiring/config.h"
#include "sim/task_registry.h"

namespace arl {
namespace {

// The default config of a kind: its oneof field set (a TaskCase is its field's number).
pb::TaskConfig defaultConfig(const TaskKind& kind) {
  pb::TaskConfig config;
  const auto* field = config.GetDescriptor()->FindFieldByNumber(static_cast<int>(kind.field()));
  EXPECT_NE(field, nullptr) << kind.fieldName();
  if (field != nullptr) config.GetReflection()->MutableMessage(&config, field);
  return config;
}

TEST(SceneTest, EveryTaskDescribesItsRolloutConsistently) {
  ASSERT_GE(taskKinds().size(), 3u);
  for (const TaskKind* kind : taskKinds()) {
    SCOPED_TRACE(kind->fieldName());
    const pb::TaskConfig config = defaultConfig(*kind);
    ASSERT_EQ(config.task_case(), kind->field());
    const std::unique_ptr<Task> task = kind->make(config);
    const Rollout r = task->execute(Eigen::VectorXd::Zero(task->parameterDim()),
                                    Eigen::VectorXd::Zero(task->contextDim()), 1);
    const Scene s = task->scene(r.trajectory);
    const auto frames = r.trajectory.joint_angles.rows();
    EXPECT_FALSE(s.title.empty());
    EXPECT_EQ(s.frames, frames);
    EXPECT_DOUBLE_EQ(s.duration, r.trajectory.duration);
    EXPECT_EQ(static_cast<int>(s.outcome_names.size()), task->outcomeDim());
    // Something moves: a robot (a chain) or a body (a track), drawn at every frame.
    EXPECT_FALSE(s.chains.empty() && s.tracks.empty());
    for (const SceneChain& c : s.chains) {
      EXPECT_EQ(c.joints.rows(), frames) << c.name;
      EXPECT_EQ(c.joints.cols() % 2, 0) << c.name;
      EXPECT_TRUE(c.joints.allFinite()) << c.name;
    }
    for (const SceneTrack& k : s.tracks) {
      EXPECT_EQ(k.positions.rows(), frames) << k.name;
      EXPECT_EQ(k.positions.cols(), 2) << k.name;
    }
    for (const SceneObject& o : s.objects) {
      EXPECT_TRUE(o.centres.rows() == 1 || o.centres.rows() == frames) << o.label;
      EXPECT_EQ(o.centres.cols(), 2) << o.label;
    }
    for (const SceneForce& f : s.forces) {
      EXPECT_EQ(f.at.rows(), frames) << f.name;
      EXPECT_GE(f.outcome_index, 0);
      EXPECT_LT(f.outcome_index, task->outcomeDim());
    }
    EXPECT_TRUE(s.captions.empty() || static_cast<int>(s.captions.size()) == frames);
    for (const SceneMarker& m : s.markers) EXPECT_TRUE(m.at.allFinite()) << m.label;

    // The page's JSON of the same query carries all of it, under the registry's name.
    PendingQuery p;
    p.query.task_config(taskConfigText(config));
    p.query.trajectory(toWire(r.trajectory));
    p.query.outcome(toWire(r.outcome));
    const nlohmann::json view = queryView(p)["scene"];
    ASSERT_FALSE(view.contains("error")) << view.dump();
    EXPECT_EQ(view["kind"], kind->fieldName());
    EXPECT_EQ(view["title"], s.title);
    EXPECT_EQ(view["frames"], frames);
    ASSERT_EQ(view["chains"].size(), s.chains.size());
    for (std::size_t i = 0; i < s.chains.size(); ++i) {
      EXPECT_EQ(view["chains"][i]["joints"].size(), static_cast<std::size_t>(frames));
      EXPECT_EQ(view["chains"][i]["joints"][0].size(),
                static_cast<std::size_t>(s.chains[i].joints.cols() / 2));
    }
    EXPECT_EQ(view["tracks"].size(), s.tracks.size());
    EXPECT_EQ(view["markers"].size(), s.markers.size());
    EXPECT_EQ(view["objects"].size(), s.objects.size());
    EXPECT_EQ(view["forces"].size(), s.forces.size());
    EXPECT_EQ(view["outcome_names"].size(), static_cast<std::size_t>(task->outcomeDim()));
  }
}

TEST(SceneTest, AnUnknownTaskGivesTheGenericView) {
  PendingQuery p;
  p.query.task_config("not a task config {");
  const nlohmann::json view = queryView(p)["scene"];
  EXPECT_EQ(view["kind"], "unknown");
  EXPECT_TRUE(view.contains("error"));
}

}  // namespace
}  // namespace arl
