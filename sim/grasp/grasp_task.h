// The robot grasping task of the paper's §IV-B, simulated in ODE: a three-fingered hand (two
// fingers and an opposing thumb, three hinge joints each) on a wrist that closes on an object
// lying on a table, lifts it 10 cm and shakes it (the perturbation of Fig. 3), then holds it.
//   omega (9)    : the finger joint targets, squashed into each joint's range by a logistic
//   outcome (3)  : fingertip force magnitudes, one per finger (and, optionally, a fourth
//                  feature: the object's final rotation / 10 degrees): |sum of the object's contact
//                  forces on that finger's links| (ODE contact feedback), mean over the last
//                  0.4 s of the hold. The paper computes them from joint torques through the
//                  hand's kinematics; in simulation the contact forces are the direct measure.
//   ground truth : the Fig. 3 grading on +-1000 from the object's final state (not a function
//                  of the outcome): failed (not lifted or dropped) in [-1000, -700], stable but
//                  rotated in [-100, 300], stable and upright in [700, 1000], each falling
//                  continuously with the lost height or the rotation. graspLabel() maps it to the
//                  evaluation labels -1 / 0 / 1.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/task.h"

namespace arl {

enum class GraspObject { kBox, kPestle };

// A finger joint that no longer follows its servo (Fig. 10, third trial).
enum class JointFailureMode {
  kStuck,  // held at the open pose: the joint does not move
  kLimp,   // no torque: the joint swings freely
  kWeak,   // its motor gives a quarter of its torque (gain and limit)
};

struct JointFailure {
  int finger = 2;  // 0, 1: the fingers; 2: the thumb
  int joint = 2;   // 0 proximal .. 2 distal
  JointFailureMode mode = JointFailureMode::kLimp;
};

struct GraspOptions {
  GraspObject object = GraspObject::kBox;
  // The paper's box: 7.5 x 5.5 x 2 cm, 350 g, lying flat.
  Eigen::Vector3d box_size{0.075, 0.055, 0.02};
  double box_mass = 0.35;
  // The paper's pestle: 18 cm long, radius 1.5 cm at the thin end, 2.25 cm at the thick end.
  double pestle_length = 0.18;
  double pestle_thin_radius = 0.015;
  double pestle_thick_radius = 0.0225;
  double pestle_mass = 0.2;  // the paper gives none: a wooden pestle of this size
  // Joint ranges, radians: proximal, middle, distal.
  std::array<double, 3> joint_min{-0.1745, 0.0, 0.0};
  std::array<double, 3> joint_max{0.5236, 1.0472, 1.0472};
  // Servo (ODE hinge motor as an implicit spring): velocity clamp(15 e, +-6 rad/s), force limit
  // min(max_torque, 0.02 + kp |e|); the thumb's limits are doubled (it opposes two fingers).
  std::array<double, 3> kp{3.0, 2.0, 1.0};          // N m / rad
  std::array<double, 3> max_torque{1.5, 1.0, 0.6};  // N m
  double gain_scale = 0.5;                          // scales kp and max_torque
  // The perturbation: a sinusoidal shake of the wrist along x, then along y.
  double shake_amplitude = 0.02;  // m
  double shake_frequency = 5.0;   // Hz
  double shake_duration = 0.5;    // s per axis
  double lift_height = 0.10;      // m
  double time_step = 0.001;       // s
  double upright_degrees = 10.0;  // rotation (box) or axis tilt (pestle) still upright
  std::optional<JointFailure> failure;
  // A departure from the paper (docs/RESULTS.md, Grasping): a fourth outcome feature, the
  // object's final rotation in units of 10 degrees, as a camera on the scene would measure it.
  // Forces alone separate "rotated" from "upright" only weakly.
  bool outcome_rotation = false;
};

// The object's final state, from which the ground truth is graded.
struct GraspState {
  double lift = 0.0;      // m, rise of the object's centre at the end
  double rotation = 0.0;  // degrees: total rotation (box) or tilt of the axis (pestle)
};

class GraspTask final : public Task {
 public:
  explicit GraspTask(GraspOptions options);
  std::string name() const override;
  int parameterDim() const override { return 9; }
  int outcomeDim() const override { return options_.outcome_rotation ? 4 : 3; }
  Rollout execute(const Eigen::VectorXd& omega, const Eigen::VectorXd& context,
                  std::uint64_t seed) const override;

  // The hand seen from the side, drawn in grasp_scene.cc (sim/scene.h).
  Scene scene(const Trajectory& trajectory) const override;
  const GraspOptions& options() const { return options_; }
  // omega -> the nine joint targets (finger-major: finger 0 joints 0..2, finger 1, thumb).
  Eigen::VectorXd jointTargets(const Eigen::VectorXd& omega) const;
  // Inverse of jointTargets (for tests and hand-made grasps); targets strictly inside the ranges.
  Eigen::VectorXd omegaFor(const Eigen::VectorXd& targets) const;
  // Runs the simulation and also returns the object's final state.
  Rollout simulate(const Eigen::VectorXd& omega, GraspState* state) const;
  // The Fig. 3 grade of a final state.
  double grade(const GraspState& state) const;
  // The wrist's script: the palm's centre at time t (s) of a rollout (close, lift, shake, hold).
  Eigen::Vector3d palmPosition(double t) const;
  double duration() const;  // s, of every rollout
  // The script's phases in words with their start times (s): closing, lifting, shaking, holding.
  std::vector<std::pair<std::string, double>> phases() const;

 private:
  GraspOptions options_;
};

// The hand's fixed geometry, for drawing it (the rating page): three fingers of three links
// hang from the palm's underside at (finger_x, finger_y); joint angle 0 is straight down, a
// positive angle curls the finger about x toward y = 0 (each angle relative to its parent).
struct GraspHandGeometry {
  std::array<double, 3> finger_x, finger_y;  // m, on the palm; fingers 0, 1 and the thumb
  std::array<double, 3> link_length;         // m, proximal .. distal
  double link_radius = 0.0;                  // m
  double palm_bottom = 0.0;                  // m: the palm's underside above the table at rest
  Eigen::Vector3d palm_size{0, 0, 0};        // m
  double force_window = 0.0;                 // s: the outcome is the mean over the rollout's last
};
GraspHandGeometry graspHandGeometry();

// -1 failed, 0 stable but rotated, 1 stable and upright, from a GraspTask ground truth.
int graspLabel(double ground_truth);

// The paper's naive hand-coded reward (Fig. 10): the total fingertip force magnitude should
// reach a target, R = 1000 - 100 |sum_f o_f - target| (N), on the forces o_0..o_2.
double handCodedGraspReward(const Outcome& forces, double target_total_force);

}  // namespace arl
