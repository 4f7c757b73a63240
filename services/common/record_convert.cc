#include "services/common/record_convert.h"

#include <google/protobuf/text_format.h>

namespace arl {
namespace {

template <typename Repeated>
std::vector<double> vec(const Repeated& r) {
  return std::vector<double>(r.begin(), r.end());
}
template <typename Repeated, typename T>
void put(Repeated* r, const std::vector<T>& v) {
  r->Add(v.begin(), v.end());
}

}  // namespace

pb::DisplayTrajectoryRecord toRecord(const dds::DisplayTrajectory& t) {
  pb::DisplayTrajectoryRecord r;
  r.set_duration(t.duration());
  r.set_frame_count(t.frame_count());
  r.set_joint_count(t.joint_count());
  put(r.mutable_joint_angles(), t.joint_angles());
  put(r.mutable_end_effector(), t.end_effector());
  return r;
}

dds::DisplayTrajectory fromRecord(const pb::DisplayTrajectoryRecord& r) {
  dds::DisplayTrajectory t;
  t.duration(r.duration());
  t.frame_count(r.frame_count());
  t.joint_count(r.joint_count());
  t.joint_angles(vec(r.joint_angles()));
  t.end_effector(vec(r.end_effector()));
  return t;
}

pb::RewardReplyRecord toRecord(const dds::RewardReply& r) {
  pb::RewardReplyRecord out;
  out.set_iteration(r.iteration());
  put(out.mutable_mean(), r.mean());
  put(out.mutable_stddev(), r.stddev());
  out.set_queries(r.queries());
  out.set_ratings(r.ratings());
  out.mutable_query_episode_ids()->Add(r.query_episode_ids().begin(), r.query_episode_ids().end());
  put(out.mutable_query_ratings(), r.query_ratings());
  put(out.mutable_query_sigma_ratios(), r.query_sigma_ratios());
  out.set_signal_std(r.signal_std());
  put(out.mutable_length_scales(), r.length_scales());
  out.set_noise_std(r.noise_std());
  out.set_stops_rated_argmax(r.stops_rated_argmax());
  out.set_stops_threshold(r.stops_threshold());
  out.set_stops_budget(r.stops_budget());
  out.set_stops_exhausted(r.stops_exhausted());
  out.set_error(r.error());
  out.set_loop_asked(r.loop_asked());
  out.set_loop_stop(r.loop_stop());
  out.set_loop_utility(r.loop_utility());
  out.set_loop_sigma_ratio(r.loop_sigma_ratio());
  out.set_outcome_scale(r.outcome_scale());
  for (const std::string& s : r.query_expert_ids()) out.add_query_expert_ids(s);
  for (const std::string& s : r.query_client_kinds()) out.add_query_client_kinds(s);
  put(out.mutable_query_expert_seconds(), r.query_expert_seconds());
  for (const bool v : r.query_prediction_visible()) out.add_query_prediction_visible(v);
  return out;
}

dds::RewardReply fromRecord(const pb::RewardReplyRecord& r, const std::string& experiment_id) {
  dds::RewardReply out;
  out.experiment_id(experiment_id);
  out.iteration(r.iteration());
  out.mean(vec(r.mean()));
  out.stddev(vec(r.stddev()));
  out.queries(r.queries());
  out.ratings(r.ratings());
  out.query_episode_ids(
      std::vector<uint64_t>(r.query_episode_ids().begin(), r.query_episode_ids().end()));
  out.query_ratings(vec(r.query_ratings()));
  out.query_sigma_ratios(vec(r.query_sigma_ratios()));
  out.signal_std(r.signal_std());
  out.length_scales(vec(r.length_scales()));
  out.noise_std(r.noise_std());
  out.stops_rated_argmax(r.stops_rated_argmax());
  out.stops_threshold(r.stops_threshold());
  out.stops_budget(r.stops_budget());
  out.stops_exhausted(r.stops_exhausted());
  out.error(r.error());
  out.loop_asked(r.loop_asked());
  out.loop_stop(r.loop_stop());
  out.loop_utility(r.loop_utility());
  out.loop_sigma_ratio(r.loop_sigma_ratio());
  out.outcome_scale(r.outcome_scale());
  out.query_expert_ids(
      std::vector<std::string>(r.query_expert_ids().begin(), r.query_expert_ids().end()));
  out.query_client_kinds(
      std::vector<std::string>(r.query_client_kinds().begin(), r.query_client_kinds().end()));
  out.query_expert_seconds(vec(r.query_expert_seconds()));
  out.query_prediction_visible(
      std::vector<bool>(r.query_prediction_visible().begin(), r.query_prediction_visible().end()));
  return out;
}

pb::RolloutResultRecord toRecord(const dds::RolloutResult& r) {
  pb::RolloutResultRecord out;
  out.set_episode_id(r.episode_id());
  out.set_iteration(r.iteration());
  out.set_worker_id(r.worker_id());
  put(out.mutable_outcome(), r.outcome());
  *out.mutable_trajectory() = toRecord(r.trajectory());
  out.set_simulation_seconds(r.simulation_seconds());
  out.set_ground_truth(r.ground_truth());
  return out;
}

dds::RolloutResult fromRecord(const pb::RolloutResultRecord& r, const std::string& experiment_id) {
  dds::RolloutResult out;
  out.experiment_id(experiment_id);
  out.episode_id(r.episode_id());
  out.iteration(r.iteration());
  out.worker_id(r.worker_id());
  out.outcome(vec(r.outcome()));
  out.trajectory(fromRecord(r.trajectory()));
  out.simulation_seconds(r.simulation_seconds());
  out.ground_truth(r.ground_truth());
  return out;
}

std::string configText(const pb::ExperimentConfig& config) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(config, &text);
  return text;
}

}  // namespace arl
