#include "clients/expert/web/query_view.h"

#include <cmath>
#include <exception>

#include "clients/expert/query_scene.h"
#include "sim/scene.h"

namespace arl {
namespace {

template <class Seq>
nlohmann::json array(const Seq& s) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& v : s) a.push_back(v);
  return a;
}

nlohmann::json point(const Eigen::Vector2d& p) { return nlohmann::json::array({p.x(), p.y()}); }

// Rows of an n x 2 matrix as [[x, y], ...].
nlohmann::json points(const Eigen::MatrixXd& m) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    a.push_back(row);
  }
  return a;
}

const char* shapeName(SceneMarker::Shape s) {
  switch (s) {
    case SceneMarker::Shape::kCross:
      return "cross";
    case SceneMarker::Shape::kRing:
      return "ring";
    case SceneMarker::Shape::kPoint:
      break;
  }
  return "point";
}

nlohmann::json scene(const std::string& task_config, const arl::dds::DisplayTrajectory& t) {
  try {
    const QueryScene q = queryScene(task_config, t);
    nlohmann::json j = sceneView(q.scene);
    j["kind"] = q.kind;
    return j;
  } catch (const std::exception& e) {
    // A task this client does not know: the page falls back to the generic view.
    return {{"kind", "unknown"}, {"error", e.what()}};
  }
}

}  // namespace

nlohmann::json sceneView(const Scene& s) {
  nlohmann::json markers = nlohmann::json::array(), tracks = nlohmann::json::array(),
                 chains = nlohmann::json::array(), paths = nlohmann::json::array(),
                 objects = nlohmann::json::array(), forces = nlohmann::json::array(),
                 phases = nlohmann::json::array(), legend = nlohmann::json::array(),
                 parameters = nlohmann::json::object();
  for (const SceneMarker& m : s.markers) {
    markers.push_back({{"shape", shapeName(m.shape)},
                       {"at", point(m.at)},
                       {"radius", m.radius},
                       {"label", m.label},
                       {"legend", m.legend.empty() ? m.label : m.legend},
                       {"time", m.time},
                       {"colour", m.colour}});
  }
  for (const SceneTrack& k : s.tracks) {
    tracks.push_back({{"name", k.name},
                      {"positions", points(k.positions)},
                      {"trail", k.trail},
                      {"colour", k.colour}});
  }
  for (const SceneChain& c : s.chains) {
    // Per frame the chain's points: [[[x0, y0], [x1, y1], ...], ...].
    nlohmann::json frames = nlohmann::json::array();
    for (Eigen::Index f = 0; f < c.joints.rows(); ++f) {
      nlohmann::json pts = nlohmann::json::array();
      for (Eigen::Index k = 0; k + 1 < c.joints.cols(); k += 2)
        pts.push_back({c.joints(f, k), c.joints(f, k + 1)});
      frames.push_back(pts);
    }
    chains.push_back(
        {{"name", c.name}, {"joints", frames}, {"width", c.width}, {"colour", c.colour}});
  }
  for (const ScenePath& p : s.paths) {
    paths.push_back({{"name", p.name},
                     {"points", points(p.points)},
                     {"dashed", p.dashed},
                     {"colour", p.colour},
                     {"label", p.label}});
  }
  for (const SceneObject& o : s.objects) {
    objects.push_back({{"shape", o.shape == SceneObject::Shape::kBox ? "box" : "circle"},
                       {"label", o.label},
                       {"centres", points(o.centres)},
                       {"half_size", point(o.half_size)},
                       {"radius", o.radius},
                       {"filled", o.filled},
                       {"fill_opacity", o.fill_opacity},
                       {"path", o.path},
                       {"colour", o.colour}});
  }
  for (const SceneForce& f : s.forces) {
    forces.push_back({{"name", f.name},
                      {"at", points(f.at)},
                      {"outcome_index", f.outcome_index},
                      {"unit", f.unit},
                      {"from_time", f.from_time},
                      {"colour", f.colour}});
  }
  for (const auto& [name, from] : s.phases) phases.push_back({name, from});
  for (const SceneLegendEntry& e : s.legend) legend.push_back({e.colour, e.text});
  for (const auto& [name, values] : s.parameters) parameters[name] = array(values);
  return {{"title", s.title},
          {"x_axis", s.x_axis},
          {"y_axis", s.y_axis},
          {"duration", s.duration},
          {"frames", s.frames},
          {"markers", markers},
          {"tracks", tracks},
          {"chains", chains},
          {"paths", paths},
          {"objects", objects},
          {"forces", forces},
          {"forces_heading", s.forces_heading.empty() ? "forces" : s.forces_heading},
          {"phases", phases},
          {"outcome_names", array(s.outcome_names)},
          {"legend", legend},
          {"captions", array(s.captions)},
          {"parameters", parameters}};
}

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
