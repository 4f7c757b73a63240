// The via-point tasks of the paper's Table II: a planar point moved by one DMP per axis
// (10 basis functions each, 20 parameters) must pass one or two via points at given times.
//   ground truth R = 1000 - 100 sum_k |p(t_k) - v_k|
//   outcome: the distance to each via point at its time (one value per via point), or, the
//   harder variant, the position at each via time (two values per via point).
#pragma once

#include <vector>

#include "sim/dmp.h"
#include "sim/task.h"

namespace arl {

enum class ViaPointOutcome { kDistance, kPosition };

struct ViaPointOptions {
  std::vector<Eigen::Vector2d> points;  // empty: the defaults for `count` via points
  std::vector<double> times;
  int count = 1;
  double duration = 1.0;
  double time_step = 0.01;
  int basis_functions = 10;
  Eigen::Vector2d start{0.0, 0.0};
  Eigen::Vector2d goal{1.0, 0.0};
  ViaPointOutcome outcome = ViaPointOutcome::kDistance;
};

class ViaPointTask final : public Task {
 public:
  explicit ViaPointTask(ViaPointOptions options);
  std::string name() const override { return "via_point"; }
  int parameterDim() const override { return dmp_.parameterCount(); }
  int outcomeDim() const override;
  Rollout execute(const Eigen::VectorXd& omega, const Eigen::VectorXd& context,
                  std::uint64_t seed) const override;
  // 1000 - 100 sum of the distances (given, or from the positions at the via times).
  std::optional<double> groundTruth(const Outcome& outcome) const override;
  // Drawn in via_point_scene.cc (sim/scene.h).
  Scene scene(const Trajectory& trajectory) const override;
  const ViaPointOptions& options() const { return options_; }

 private:
  ViaPointOptions options_;
  Dmp dmp_;
};

}  // namespace arl
