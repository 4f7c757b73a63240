// What a person sees of a rollout, described by its task as generic primitives in world units
// (DESIGN §6): the page, the terminal client and `arl plot --scene` draw any task from a Scene
// alone, with no task code of their own. A task builds it from the display trajectory it
// returned (Task::scene), so a client needs only the task config and the query's trajectory.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace arl {

// A static mark: a target, a via point, a basket, a goal.
struct SceneMarker {
  enum class Shape { kPoint, kCross, kRing };
  Shape shape = Shape::kPoint;
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  double radius = 0.0;  // world units; 0: a fixed size on screen
  std::string label;
  double time = -1.0;  // s: when the skill should be there (drawn on the time line); < 0: none
};

// A body that moves: one position per display frame. With `trail`, the path travelled so far
// is drawn behind it (the end effector, a ball in flight).
struct SceneTrack {
  std::string name;
  Eigen::MatrixXd positions;  // frames x 2
  bool trail = true;
};

// A chain of links (an arm, a finger): per frame the positions of its joints, base first.
struct SceneChain {
  std::string name;
  Eigen::MatrixXd joints;  // frames x 2k: x0 y0 x1 y1 ... of k points
  double width = 0.0;      // world units of a link's thickness; 0: a thin line
};

// A static polyline: the ground, a demonstrated path, a table.
struct ScenePath {
  std::string name;
  Eigen::MatrixXd points;  // n x 2
  bool dashed = false;
};

// An object with an extent: a box (half sizes) or a circle (radius), fixed (one row of centres)
// or moving (one row per frame).
struct SceneObject {
  enum class Shape { kBox, kCircle };
  Shape shape = Shape::kBox;
  std::string label;
  Eigen::MatrixXd centres;                              // 1 x 2 or frames x 2
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();  // box: half width, half height
  double radius = 0.0;                                  // circle
  bool filled = false;
};

struct Scene {
  std::string title;           // "five-link arm", "throwing a ball"
  std::string x_axis, y_axis;  // the plane drawn, with units: "x (m)", "z (m)"
  double duration = 0.0;       // s of the display trajectory
  int frames = 0;
  std::vector<SceneMarker> markers;
  std::vector<SceneTrack> tracks;
  std::vector<SceneChain> chains;
  std::vector<ScenePath> paths;
  std::vector<SceneObject> objects;
  std::vector<std::pair<std::string, double>> phases;  // named stages and their start times (s)
  std::vector<std::string> outcome_names;              // one per outcome dimension, with units
};

}  // namespace arl
