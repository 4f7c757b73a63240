// What a person sees of a five-link rollout (sim/scene.h): the arm of every frame from its joint
// angles, the end effector's path, the via point with its time, where the end effector was at
// that time, and the goal of the motion. The clients draw it with no five-link code.
#include <cmath>
#include <string>

#include "sim/five_link/five_link_task.h"

namespace arl {

Scene FiveLinkTask::scene(const Trajectory& trajectory) const {
  const int n = options_.links;
  const auto frames = trajectory.joint_angles.rows();
  Scene s;
  s.title = "five-link arm";
  s.x_axis = "x (m)";
  s.y_axis = "y (m)";
  s.duration = trajectory.duration;
  s.frames = static_cast<int>(frames);
  const double l = options_.link_length;
  if (trajectory.joint_angles.cols() == n && frames > 0) {
    // The base, under the first joint: a plate as wide as half a link.
    SceneObject base;
    base.shape = SceneObject::Shape::kBox;
    base.label = "base";
    base.centres = Eigen::MatrixXd(1, 2);
    base.centres << 0.0, -0.06 * l;
    base.half_size = Eigen::Vector2d(0.25 * l, 0.06 * l);
    base.filled = true;
    base.colour = "#3b4450";
    s.objects.push_back(base);
    // Forward kinematics, as endEffector(): each angle relative to its parent link.
    SceneChain arm;
    arm.name = "arm";
    arm.joints = Eigen::MatrixXd(frames, 2 * (n + 1));
    arm.width = 0.0;
    arm.colour = "#3b4450";
    for (Eigen::Index f = 0; f < frames; ++f) {
      Eigen::Vector2d p = Eigen::Vector2d::Zero();
      double angle = 0.0;
      arm.joints.block<1, 2>(f, 0) = p.transpose();
      for (int j = 0; j < n; ++j) {
        angle += trajectory.joint_angles(f, j);
        p += l * Eigen::Vector2d(std::cos(angle), std::sin(angle));
        arm.joints.block<1, 2>(f, 2 * (j + 1)) = p.transpose();
      }
    }
    s.chains.push_back(std::move(arm));
  }
  const bool has_path = trajectory.end_effector.cols() == 2 && trajectory.end_effector.rows() > 0;
  if (has_path) {
    s.tracks.push_back({"end-effector path", trajectory.end_effector, true, "#1f6feb"});
  }
  const std::string at_via = "t = " + sceneNumber(options_.via_time) + " s";
  SceneMarker via;
  via.shape = SceneMarker::Shape::kCross;
  via.at = options_.target;
  via.label = "via point (" + at_via + ")";
  via.legend = "via point";
  via.time = options_.via_time;
  via.colour = "#cf222e";
  s.markers.push_back(via);
  Eigen::VectorXd goal = options_.goal.size() ? options_.goal : options_.start;
  if (goal.size() == 0) goal = Eigen::VectorXd::Zero(n);
  SceneMarker g;
  g.shape = SceneMarker::Shape::kRing;
  g.at = endEffector(goal);
  g.label = "goal";
  g.colour = "#1a7f37";
  s.markers.push_back(g);
  if (has_path) {
    const int k = sceneFrameAt(options_.via_time, trajectory.duration,
                               static_cast<int>(trajectory.end_effector.rows()));
    SceneMarker was;
    was.shape = SceneMarker::Shape::kPoint;
    was.at = trajectory.end_effector.row(k).transpose();
    was.label = "at " + at_via;
    was.legend = "end effector at " + at_via;
    was.colour = "#9a6700";
    s.markers.push_back(was);
  }
  s.legend = {{"#3b4450", "arm"},
              {"#1f6feb", "end-effector path"},
              {"#cf222e", "via point"},
              {"#9a6700", "end effector at the via time"},
              {"#1a7f37", "goal (end of the motion)"}};
  for (int j = 0; j < n; ++j)
    s.outcome_names.push_back("joint " + std::to_string(j + 1) + " (rad)");
  s.parameters = {{"link_length", {l}}, {"via_time", {options_.via_time}}};
  return s;
}

}  // namespace arl
