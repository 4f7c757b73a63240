// The task interface (DESIGN §5): what a rollout worker executes. A task maps control parameters
// omega (and a context s) to an outcome o = phi(tau) plus a compact trajectory to show the expert.
// Ground truth is for the programmed expert and for evaluation only; the learner never sees it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "services/reward_model/outcome.h"
#include "sim/scene.h"

namespace arl {

// A rollout reduced for display: frames evenly spaced in time.
struct Trajectory {
  double duration = 0.0;
  Eigen::MatrixXd joint_angles;  // frames x joints
  Eigen::MatrixXd end_effector;  // frames x 2 (planar)
};

struct Rollout {
  Outcome outcome;
  Trajectory trajectory;
  double ground_truth = 0.0;  // the task's hand-coded reward (valid if the task has one)
};

class Task {
 public:
  virtual ~Task() = default;
  virtual std::string name() const = 0;
  virtual int parameterDim() const = 0;  // dim(omega)
  virtual int outcomeDim() const = 0;    // dim(o)
  virtual int contextDim() const { return 0; }
  // The context distribution mu(s) of a contextual task (§III-A: pi(omega | s), s ~ mu(s)):
  // uniform over [low, high], contextDim() values each; empty for a task without context.
  struct ContextRange {
    Eigen::VectorXd low, high;
  };
  virtual ContextRange contextRange() const { return {}; }
  virtual bool hasGroundTruth() const { return true; }
  // The span of the ratings an expert gives on this task (the hand-coded rewards of five-link
  // and via points run up to 1000): the unit of every reward-valued constant of the recipe.
  virtual double ratingScale() const { return 1000.0; }
  // Deterministic in (omega, context, seed). Throws std::invalid_argument on a wrong size.
  virtual Rollout execute(const Eigen::VectorXd& omega, const Eigen::VectorXd& context,
                          std::uint64_t seed) const = 0;
  // The ground truth as a function of the outcome alone, where the task's reward is one
  // (execute() then reports exactly this value): the programmed expert and the evaluation of
  // a policy then need the outcome, not a re-run. Nothing for tasks whose reward is not.
  virtual std::optional<double> groundTruth(const Outcome& outcome) const {
    (void)outcome;
    return std::nullopt;
  }
  // What a person sees of a rollout with this display trajectory (sim/scene.h). The default
  // shows the end effector's path and numbers the outcome's dimensions; a task overrides it
  // to draw its robot, its targets and the units of its outcome.
  virtual Scene scene(const Trajectory& trajectory) const;
};

// Frames of a display trajectory: how many rows to keep from a densely sampled one.
constexpr int kDisplayFrames = 50;

}  // namespace arl
