#include "sim/grasp/grasp_config.h"

#include <cmath>
#include <string>

#include "sim/task_kind.h"

namespace arl {
namespace {

void require(bool ok, const std::string& field, const std::string& why) {
  if (!ok) throw ConfigError("config field 'task.grasp." + field + "' " + why);
}

}  // namespace

void validateGraspConfig(const pb::GraspConfig& g) {
  require(g.gain_scale() > 0.0, "gain_scale", "must be > 0");
  require(g.shake_amplitude() >= 0.0, "shake_amplitude", "must be >= 0");
  require(g.shake_frequency() > 0.0, "shake_frequency", "must be > 0");
  require(g.shake_duration() >= 0.0, "shake_duration", "must be >= 0");
  require(g.lift_height() > 0.0, "lift_height", "must be > 0");
  require(g.upright_degrees() > 0.0 && g.upright_degrees() < 90.0, "upright_degrees",
          "must be in (0, 90)");
  require(!g.has_object_mass() || g.object_mass() > 0.0, "object_mass", "must be > 0");
  if (g.has_joint_failure()) {
    require(g.joint_failure().finger() <= 2, "joint_failure.finger", "must be 0, 1 or 2 (thumb)");
    require(g.joint_failure().joint() <= 2, "joint_failure.joint",
            "must be 0 (proximal), 1 or 2 (distal)");
  }
}

GraspOptions graspOptions(const pb::GraspConfig& g) {
  GraspOptions o;
  o.object = g.object() == pb::GRASP_PESTLE ? GraspObject::kPestle : GraspObject::kBox;
  o.gain_scale = g.gain_scale();
  o.shake_amplitude = g.shake_amplitude();
  o.shake_frequency = g.shake_frequency();
  o.shake_duration = g.shake_duration();
  o.lift_height = g.lift_height();
  o.upright_degrees = g.upright_degrees();
  o.outcome_rotation = g.outcome_rotation();
  if (g.has_object_mass()) {
    o.box_mass = g.object_mass();
    o.pestle_mass = g.object_mass();
  }
  return o;
}

void refuseJointFailureOverDds(const pb::TaskConfig& task) {
  if (task.has_grasp() && task.grasp().has_joint_failure()) {
    throw ConfigError(
        "config field 'task.grasp.joint_failure' runs in process only (`arl experiment`): over "
        "DDS the workers and the programmed expert would run the intact hand");
  }
}

bool graspJointFailed(const pb::GraspConfig& g, std::uint64_t episode_id) {
  return g.has_joint_failure() && episode_id >= g.joint_failure().after_episode();
}

GraspOptions graspOptionsFor(const pb::GraspConfig& g, std::uint64_t episode_id) {
  GraspOptions o = graspOptions(g);
  if (graspJointFailed(g, episode_id)) {
    const auto& f = g.joint_failure();
    const JointFailureMode mode = f.mode() == pb::JOINT_STUCK  ? JointFailureMode::kStuck
                                  : f.mode() == pb::JOINT_WEAK ? JointFailureMode::kWeak
                                                               : JointFailureMode::kLimp;
    o.failure = JointFailure{static_cast<int>(f.finger()), static_cast<int>(f.joint()), mode};
  }
  return o;
}

}  // namespace arl
