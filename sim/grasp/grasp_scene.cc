// What a person sees of a grasp rollout (sim/scene.h): the hand seen from the side (looking
// along x, world y to the right, z up). The frames carry the nine joint angles and the object's
// centre (y, z); the palm's height follows the wrist's script and each finger's links follow from
// the frame's joint angles, both resolved here so that the clients only draw.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "sim/grasp/grasp_task.h"

namespace arl {
namespace {

constexpr const char* kFingerNames[3] = {"finger 1", "finger 2", "thumb"};
constexpr const char* kFingerColours[3] = {"#3b4450", "#8c959f", "#8250df"};

// Finger f's four joint points (y, z) with the palm's centre at (py, pz): from the palm's
// underside, each link turned by the sum of the angles so far (0 straight down, positive curls
// toward y = 0), as graspHandGeometry() describes the hand.
void fingerPoints(const GraspHandGeometry& g, int f, double py, double pz, const double* angles,
                  double* out) {
  const double toward = g.finger_y[f] > 0 ? -1.0 : 1.0;
  double y = py + g.finger_y[f], z = pz - g.palm_size.z() / 2;
  out[0] = y;
  out[1] = z;
  double a = 0.0;
  for (int l = 0; l < 3; ++l) {
    a += angles[l];
    y += toward * g.link_length[l] * std::sin(a);
    z -= g.link_length[l] * std::cos(a);
    out[2 * (l + 1)] = y;
    out[2 * (l + 1) + 1] = z;
  }
}

}  // namespace

Scene GraspTask::scene(const Trajectory& trajectory) const {
  const auto frames = trajectory.joint_angles.rows();
  if (trajectory.joint_angles.cols() != 9 || trajectory.end_effector.rows() != frames ||
      trajectory.end_effector.cols() != 2) {
    throw std::invalid_argument(
        "grasp: a trajectory needs frames x 9 joint angles and frames x 2 object centres");
  }
  const GraspOptions& o = options_;
  const GraspHandGeometry g = graspHandGeometry();
  const double total = duration();
  Scene s;
  s.title = "grasping";
  s.x_axis = "y (m)";
  s.y_axis = "z (m)";
  s.duration = trajectory.duration;
  s.frames = static_cast<int>(frames);

  // The table, and the height the wrist lifts to (measured from the object's start).
  SceneObject table;
  table.label = "table";
  table.centres = Eigen::MatrixXd(1, 2);
  table.centres << 0.0, -0.005;
  table.half_size = Eigen::Vector2d(0.08, 0.005);
  table.filled = true;
  table.colour = "#9aa4ae";
  table.fill_opacity = 0.25;
  s.objects.push_back(table);
  const double z0 = frames > 0 ? trajectory.end_effector(0, 1) : 0.0;
  ScenePath lift{"lift height", Eigen::MatrixXd(2, 2), true, "#1a7f37",
                 "lift " + sceneNumber(std::round(100.0 * o.lift_height)) + " cm"};
  lift.points << -0.08, z0 + o.lift_height, 0.08, z0 + o.lift_height;
  s.paths.push_back(std::move(lift));

  // The object at each frame's centre (the frames carry no rotation), with its path.
  SceneObject object;
  object.centres = trajectory.end_effector;
  object.filled = true;
  object.colour = "#9a6700";
  object.fill_opacity = 0.35;
  object.path = true;
  if (o.object == GraspObject::kBox) {
    object.shape = SceneObject::Shape::kBox;
    object.half_size = Eigen::Vector2d(o.box_size.y() / 2, o.box_size.z() / 2);
    object.label = "box " + sceneNumber(100 * o.box_size.x()) + " × " +
                   sceneNumber(100 * o.box_size.y()) + " × " + sceneNumber(100 * o.box_size.z()) +
                   " cm";
  } else {
    // Seen end on: the cross-section between the fingers (x = 0, halfway along the taper).
    object.shape = SceneObject::Shape::kCircle;
    object.radius = 0.5 * (o.pestle_thin_radius + o.pestle_thick_radius);
    object.label = "pestle, seen end on";
  }
  const std::string object_label = object.label;
  s.objects.push_back(std::move(object));

  // The palm's centre (y, z) at each frame's time, sampled as the worker samples its frames.
  SceneObject palm;
  palm.label = "palm";
  palm.centres = Eigen::MatrixXd(frames, 2);
  palm.half_size = Eigen::Vector2d(g.palm_size.y() / 2, g.palm_size.z() / 2);
  palm.filled = true;
  palm.colour = "#3b4450";
  const long steps = std::lround(total / o.time_step);
  for (Eigen::Index f = 0; f < frames; ++f) {
    const long k = frames > 1 ? std::lround(static_cast<double>(f) * steps / (frames - 1)) : 0;
    const Eigen::Vector3d p = palmPosition(static_cast<double>(k) * o.time_step);
    palm.centres.row(f) << p.y(), p.z();
  }

  // The fingers: finger 2 stands behind finger 1 (same y, another x), so it comes first.
  SceneChain fingers[3];
  for (int f = 0; f < 3; ++f) {
    fingers[f].name = kFingerNames[f];
    fingers[f].joints = Eigen::MatrixXd(frames, 8);
    fingers[f].width = 2.0 * g.link_radius;
    fingers[f].colour = kFingerColours[f];
  }
  for (Eigen::Index fr = 0; fr < frames; ++fr) {
    for (int f = 0; f < 3; ++f) {
      double angles[3], points[8];
      for (int l = 0; l < 3; ++l) angles[l] = trajectory.joint_angles(fr, 3 * f + l);
      fingerPoints(g, f, palm.centres(fr, 0), palm.centres(fr, 1), angles, points);
      for (int k = 0; k < 8; ++k) fingers[f].joints(fr, k) = points[k];
    }
  }
  s.objects.push_back(std::move(palm));
  const double window_start = total - g.force_window;
  s.forces_heading = "fingertip forces";
  for (int f : {1, 0, 2}) {
    // The fingertip force: the outcome is its mean over the last force_window seconds.
    SceneForce force;
    force.name = kFingerNames[f];
    force.at = fingers[f].joints.rightCols(2);
    force.outcome_index = f;
    force.unit = "N";
    force.from_time = window_start;
    force.colour = "#cf222e";
    s.chains.push_back(fingers[f]);
    s.forces.push_back(std::move(force));
  }

  // What is happening, and how high the object is.
  const auto script = phases();
  for (const auto& [name, from] : script) s.phases.push_back({name, from});
  for (Eigen::Index f = 0; f < frames; ++f) {
    const double t =
        frames > 1 ? trajectory.duration * static_cast<double>(f) / static_cast<double>(frames - 1)
                   : 0.0;
    std::string phase;
    for (const auto& [name, from] : script) {
      if (t >= from - 1e-9) phase = name;
    }
    char rise[32];
    std::snprintf(rise, sizeof rise, "%.1f", 100.0 * (trajectory.end_effector(f, 1) - z0));
    std::string caption = phase + " · object " + rise + " cm above its start";
    if (t >= window_start - 1e-9) {
      caption += " · forces: mean over the last " + sceneNumber(g.force_window) + " s";
    }
    s.captions.push_back(caption);
  }
  s.outcome_names = {"finger 1 force (N)", "finger 2 force (N)", "thumb force (N)"};
  if (o.outcome_rotation) s.outcome_names.push_back("rotation (10°)");
  s.legend = {{"#3b4450", "finger 1, palm"},
              {"#8c959f", "finger 2 (behind finger 1)"},
              {"#8250df", "thumb"},
              {"#9a6700", object_label + " (its centre; no rotation in the frames)"},
              {"#1f6feb", "object's path"},
              {"#cf222e", "fingertip force"},
              {"#1a7f37", "lift height"}};
  s.parameters = {{"finger_y", {g.finger_y.begin(), g.finger_y.end()}},
                  {"link_length", {g.link_length.begin(), g.link_length.end()}},
                  {"palm_size", {g.palm_size.y(), g.palm_size.z()}},
                  {"lift_height", {o.lift_height}},
                  {"force_window", {g.force_window}}};
  return s;
}

}  // namespace arl
