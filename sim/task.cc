// The default scene of a task (sim/task.h): the end effector's path, outcome dimensions numbered.
#include "sim/task.h"

namespace arl {

Scene Task::scene(const Trajectory& trajectory) const {
  Scene s;
  s.title = name();
  s.x_axis = "x";
  s.y_axis = "y";
  s.duration = trajectory.duration;
  s.frames = static_cast<int>(trajectory.end_effector.rows());
  if (trajectory.end_effector.cols() == 2) {
    s.tracks.push_back({"end effector", trajectory.end_effector, true, ""});
  }
  for (int i = 0; i < outcomeDim(); ++i)
    s.outcome_names.push_back("outcome " + std::to_string(i + 1));
  return s;
}

}  // namespace arl
