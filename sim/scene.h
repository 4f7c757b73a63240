// What a person sees of a rollout, described by its task as generic primitives in world units
// (DESIGN §6): the page, the terminal client and `arl plot --scene` draw any task from a Scene
// alone, with no task code of their own. A task builds it from the display trajectory it
// returned (Task::scene), so a client needs only the task config and the query's trajectory.
#pragma once

#include <sstream>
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
  std::string colour;  // "#rrggbb"; empty: the client's default for markers
  // Its entry in a text legend, shared by markers of a kind ("via point" for each of several);
  // empty: the label. The terminal client names its symbols by it.
  std::string legend;
};

// A body that moves: one position per display frame. With `trail`, the path travelled so far
// is drawn behind it (the end effector, a ball in flight).
struct SceneTrack {
  std::string name;
  Eigen::MatrixXd positions;  // frames x 2
  bool trail = true;
  std::string colour;  // "#rrggbb"; empty: the client's default for tracks
};

// A chain of links (an arm, a finger): per frame the positions of its joints, base first.
struct SceneChain {
  std::string name;
  Eigen::MatrixXd joints;  // frames x 2k: x0 y0 x1 y1 ... of k points
  double width = 0.0;      // world units of a link's thickness; 0: a thin line
  std::string colour;      // "#rrggbb"; empty: the client's default for chains
};

// A static polyline: the ground, a demonstrated path, a table.
struct ScenePath {
  std::string name;
  Eigen::MatrixXd points;  // n x 2
  bool dashed = false;
  std::string colour;  // "#rrggbb"; empty: the client's default for paths
  std::string label;   // drawn beside its last point ("lift 10 cm"); empty: none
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
  std::string colour;         // "#rrggbb" of its outline (and fill); empty: the client's default
  double fill_opacity = 1.0;  // of the fill, when filled: a translucent object shows what it hides
  bool path = false;          // a moving object's centre path is drawn faintly (where it went)
};

// A value of the outcome shown where it acts, per frame: a fingertip force as a disc at the
// fingertip whose area grows with the value. The outcome is not part of the display trajectory,
// so the force names its dimension and the client, which has the query's outcome, reads it there.
struct SceneForce {
  std::string name;        // "thumb"
  Eigen::MatrixXd at;      // frames x 2: where it acts
  int outcome_index = 0;   // the outcome dimension whose value it shows
  std::string unit;        // "N"
  double from_time = 0.0;  // s: drawn strongly from here on (the window the outcome measures),
                           // faintly before it
  std::string colour;      // "#rrggbb"; empty: the client's default for forces
};

// An entry of the legend a viewer shows beside the scene: a colour and what it stands for.
struct SceneLegendEntry {
  std::string colour;  // "#rrggbb"
  std::string text;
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
  std::vector<SceneForce> forces;
  std::string forces_heading;  // over the forces in numbers ("fingertip forces"); empty: "forces"
  // The legend, in the task's words; empty: a viewer names the primitives itself.
  std::vector<SceneLegendEntry> legend;
  // Per frame, a line of text saying what happens ("lifting · object 3.2 cm above its start");
  // empty, or one per frame.
  std::vector<std::string> captions;
  // The constants the primitives were computed from, by name ("link_length"), not drawn: for a
  // reader that checks the drawing independently (tests/integration/web_grasp_test.py) or shows
  // them.
  std::vector<std::pair<std::string, std::vector<double>>> parameters;
};

// A number as a person writes it in a label: 0.5, 10, 0.075 (up to 6 significant digits).
inline std::string sceneNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// The display frame nearest to time t of a trajectory of `frames` frames over `duration`.
inline int sceneFrameAt(double t, double duration, int frames) {
  if (frames <= 1 || !(duration > 0.0)) return 0;
  const double f = t / duration * (frames - 1);
  const int k = static_cast<int>(f + 0.5);
  return k < 0 ? 0 : k > frames - 1 ? frames - 1 : k;
}

}  // namespace arl
