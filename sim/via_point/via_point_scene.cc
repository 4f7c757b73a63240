// What a person sees of a via-point rollout (sim/scene.h): the point's path in the plane, the via
// points with their times, where the path was at each of those times, the start and the goal.
// The clients draw it with no via-point code.
#include <string>

#include "sim/via_point/via_point_task.h"

namespace arl {

Scene ViaPointTask::scene(const Trajectory& trajectory) const {
  const ViaPointOptions& o = options_;
  Scene s;
  s.title = "via-point task";
  s.x_axis = "x";
  s.y_axis = "y";
  s.duration = trajectory.duration;
  const bool has_path = trajectory.end_effector.cols() == 2 && trajectory.end_effector.rows() > 0;
  s.frames = static_cast<int>(trajectory.end_effector.rows());
  if (has_path) s.tracks.push_back({"path", trajectory.end_effector, true, "#1f6feb"});
  for (std::size_t k = 0; k < o.points.size(); ++k) {
    SceneMarker via;
    via.shape = SceneMarker::Shape::kCross;
    via.at = o.points[k];
    via.label = "via point " + std::to_string(k + 1) + " (t = " + sceneNumber(o.times[k]) + " s)";
    via.legend = "via point";
    via.time = o.times[k];
    via.colour = "#cf222e";
    s.markers.push_back(via);
  }
  SceneMarker start;
  start.shape = SceneMarker::Shape::kRing;
  start.at = o.start;
  start.label = "start";
  start.colour = "#69727d";
  s.markers.push_back(start);
  SceneMarker goal = start;
  goal.at = o.goal;
  goal.label = "goal";
  goal.colour = "#1a7f37";
  s.markers.push_back(goal);
  if (has_path) {
    for (double t : o.times) {
      SceneMarker was;
      was.shape = SceneMarker::Shape::kPoint;
      was.at =
          trajectory.end_effector.row(sceneFrameAt(t, trajectory.duration, s.frames)).transpose();
      was.label = "at t = " + sceneNumber(t) + " s";
      was.legend = "position at the via time";
      was.colour = "#9a6700";
      s.markers.push_back(was);
    }
  }
  s.legend = {{"#1f6feb", "path"},
              {"#cf222e", "via points"},
              {"#9a6700", "position at each via time"},
              {"#1a7f37", "goal"}};
  for (std::size_t k = 0; k < o.points.size(); ++k) {
    const std::string i = std::to_string(k + 1);
    if (o.outcome == ViaPointOutcome::kDistance) {
      s.outcome_names.push_back("distance " + i);
    } else {
      s.outcome_names.push_back("x " + i);
      s.outcome_names.push_back("y " + i);
    }
  }
  return s;
}

}  // namespace arl
