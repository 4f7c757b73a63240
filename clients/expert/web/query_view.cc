#include "clients/expert/web/query_view.h"

#include <cmath>
#include <exception>

#include "services/wiring/config.h"
#include "sim/five_link/five_link_task.h"
#include "sim/grasp/grasp_task.h"
#include "sim/via_point/via_point_task.h"

namespace arl {
namespace {

nlohmann::json point(const Eigen::Vector2d& p) { return nlohmann::json::array({p.x(), p.y()}); }

template <class Seq>
nlohmann::json array(const Seq& s) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& v : s) a.push_back(v);
  return a;
}

// The grasping task seen from the side (looking along x): the fingers curl in the y-z plane.
// The frames carry the nine joint angles and the object's centre (y, z); the palm's height
// follows the wrist's script, resolved here per frame so that the page only draws.
nlohmann::json graspScene(const GraspTask& grasp, const arl::dds::DisplayTrajectory& t) {
  const GraspOptions& o = grasp.options();
  const GraspHandGeometry g = graspHandGeometry();
  nlohmann::json fingers = nlohmann::json::array();
  const char* names[3] = {"finger 1", "finger 2", "thumb"};
  for (int f = 0; f < 3; ++f) {
    fingers.push_back({{"name", names[f]}, {"x", g.finger_x[f]}, {"y", g.finger_y[f]}});
  }
  // The palm's centre (y, z) at each frame's time, sampled as the worker samples its frames.
  nlohmann::json palm = nlohmann::json::array();
  const double duration = grasp.duration();
  const long steps = std::lround(duration / o.time_step);
  const long frames = t.frame_count();
  for (long fr = 0; fr < frames; ++fr) {
    const long s = frames > 1 ? std::lround(static_cast<double>(fr) * steps / (frames - 1)) : 0;
    const Eigen::Vector3d p = grasp.palmPosition(static_cast<double>(s) * o.time_step);
    palm.push_back({p.y(), p.z()});
  }
  nlohmann::json outcome_names = {"finger 1 force (N)", "finger 2 force (N)", "thumb force (N)"};
  if (o.outcome_rotation) outcome_names.push_back("rotation (10°)");
  nlohmann::json phases = nlohmann::json::array();
  for (const auto& [name, from] : grasp.phases()) phases.push_back({name, from});
  nlohmann::json object;
  if (o.object == GraspObject::kBox) {
    object = {{"kind", "box"},
              {"width", o.box_size.y()},
              {"height", o.box_size.z()},
              {"label", "box 7.5 × 5.5 × 2 cm"}};
  } else {
    // Seen end on: the cross-section between the fingers (x = 0, halfway along the taper).
    object = {{"kind", "pestle"},
              {"radius", 0.5 * (o.pestle_thin_radius + o.pestle_thick_radius)},
              {"label", "pestle, seen end on"}};
  }
  return {{"kind", "grasp"},
          {"object", object},
          {"fingers", fingers},
          {"link_length", array(g.link_length)},
          {"link_radius", g.link_radius},
          {"palm_size", {g.palm_size.y(), g.palm_size.z()}},
          {"palm", palm},
          {"lift_height", o.lift_height},
          {"duration", duration},
          {"force_window", g.force_window},
          {"phases", phases},
          {"outcome_names", outcome_names}};
}

nlohmann::json scene(const std::string& task_config, const arl::dds::DisplayTrajectory& t) {
  try {
    const std::unique_ptr<Task> task = makeTask(parseTaskConfig(task_config));
    if (const auto* arm = dynamic_cast<const FiveLinkTask*>(task.get())) {
      const FiveLinkOptions& o = arm->options();
      Eigen::VectorXd goal = o.goal.size() ? o.goal : o.start;
      if (goal.size() == 0) goal = Eigen::VectorXd::Zero(o.links);
      return {{"kind", "five_link"},
              {"links", o.links},
              {"link_length", o.link_length},
              {"via_point", point(o.target)},
              {"via_time", o.via_time},
              {"duration", o.duration},
              {"goal", point(arm->endEffector(goal))}};
    }
    if (const auto* via = dynamic_cast<const ViaPointTask*>(task.get())) {
      const ViaPointOptions& o = via->options();
      nlohmann::json points = nlohmann::json::array();
      for (const auto& p : o.points) points.push_back(point(p));
      return {{"kind", "via_point"},     {"via_points", points},  {"via_times", array(o.times)},
              {"start", point(o.start)}, {"goal", point(o.goal)}, {"duration", o.duration}};
    }
    if (const auto* grasp = dynamic_cast<const GraspTask*>(task.get())) {
      return graspScene(*grasp, t);
    }
    return {{"kind", task->name()}};
  } catch (const std::exception& e) {
    // A task this client does not know: the page falls back to the generic view.
    return {{"kind", "unknown"}, {"error", e.what()}};
  }
}

}  // namespace

nlohmann::json trajectoryView(const arl::dds::DisplayTrajectory& t) {
  return {{"duration", t.duration()},
          {"frame_count", t.frame_count()},
          {"joint_count", t.joint_count()},
          {"joint_angles", array(t.joint_angles())},
          {"end_effector", array(t.end_effector())}};
}

nlohmann::json demoView(const DemoEvent& d) {
  const bool done = d.state == DemoEvent::State::kDone;
  return {{"request_id", d.request_id},
          {"sequence", d.sequence},
          {"experiment_id", d.experiment_id},
          {"episode_id", d.episode_id},
          {"query_id", d.query_id ? nlohmann::json(*d.query_id) : nlohmann::json(nullptr)},
          {"state", demoStateName(d.state)},
          {"reason", d.reason},
          {"worker_id", d.worker_id},
          {"round_trip_ms", d.round_trip_ms},
          {"outcome", done ? array(d.outcome) : nlohmann::json::array()},
          {"trajectory", done ? trajectoryView(d.trajectory) : nlohmann::json(nullptr)}};
}

nlohmann::json queryView(const PendingQuery& p) {
  const arl::dds::RewardQuery& q = p.query;
  return {{"experiment_id", q.experiment_id()},
          {"query_id", q.query_id()},
          {"episode_id", q.episode_id()},
          {"iteration", q.iteration()},
          {"arrival", p.arrival},
          {"published_ms", p.published_ms},
          {"outcome", array(q.outcome())},
          {"scale_min", q.scale_min()},
          {"scale_max", q.scale_max()},
          {"prediction", q.prediction_std() >= 0.0 ? nlohmann::json{{"mean", q.prediction_mean()},
                                                                    {"std", q.prediction_std()}}
                                                   : nlohmann::json(nullptr)},
          {"scene", scene(q.task_config(), q.trajectory())},
          {"trajectory", trajectoryView(q.trajectory())}};
}

std::string verdictWords(const AckEvent& a) {
  switch (a.verdict) {
    case arl::dds::RATING_ACCEPTED:
      return "accepted";
    case arl::dds::RATING_ALREADY_RATED:
      return a.rated_by.empty() ? "already rated" : "already rated by " + a.rated_by;
    case arl::dds::RATING_UNKNOWN_QUERY:
      return "no longer pending";
    case arl::dds::RATING_NOT_FINITE:
      return "not a number";
    case arl::dds::RATING_OUT_OF_RANGE:
      return "out of range";
    case arl::dds::RATING_NOT_ALLOWED:
      return "not allowed";
    case arl::dds::RATING_NOT_STORED:
      return "not stored (the reward service could not save it): submit it again";
    case arl::dds::RATING_INVALID:
      return "invalid (malformed)";
    case arl::dds::RATING_AMENDED:
      return "amended";
    case arl::dds::RATING_WITHDRAWN:
      return "withdrawn (undone)";
    case arl::dds::RATING_NOT_YOURS:
      return a.rated_by.empty() ? "not yours to amend"
                                : "not yours to amend (rated by " + a.rated_by + ")";
    case arl::dds::RATING_STALE_VERSION:
      return "already amended (stale version)";
    case arl::dds::RATING_NOTHING_TO_AMEND:
      return "nothing to amend";
  }
  return "refused";
}

nlohmann::json ownView(const OwnRating& r) {
  const arl::dds::RewardQuery& q = r.query.query;
  nlohmann::json versions = nlohmann::json::array();
  for (const OwnRating::Version& v : r.versions) {
    versions.push_back({{"rating", v.cant_judge || v.withdrawn ? nlohmann::json(nullptr)
                                                               : nlohmann::json(v.rating)},
                        {"cant_judge", v.cant_judge},
                        {"withdrawn", v.withdrawn}});
  }
  return {{"experiment_id", q.experiment_id()},
          {"query_id", q.query_id()},
          {"episode_id", q.episode_id()},
          {"iteration", q.iteration()},
          {"scale_min", q.scale_min()},
          {"scale_max", q.scale_max()},
          {"versions", versions}};
}

nlohmann::json ackView(const AckEvent& a) {
  return {{"sequence", a.sequence},
          {"experiment_id", a.experiment_id},
          {"query_id", a.query_id},
          {"rating", a.cant_judge ? nlohmann::json(nullptr) : nlohmann::json(a.rating)},
          {"cant_judge", a.cant_judge},
          {"accepted", storedVerdict(a.verdict)},
          {"amendment", a.amends_version > 0},
          {"withdraw", a.withdraw},
          {"version", a.version},
          {"words", verdictWords(a)},
          {"reason", a.reason},
          {"rated_by", a.rated_by}};
}

}  // namespace arl
