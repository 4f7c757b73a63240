#include "services/reward_model/service/reward_journal.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "services/common/record_convert.h"

namespace arl {
namespace {

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

RewardJournal::RewardJournal(const std::string& dir, const std::string& experiment_id,
                             const pb::ExperimentConfig& config, const store::StoreOptions& options)
    : experiment_id_(experiment_id) {
  if (dir.empty()) return;
  std::filesystem::create_directories(dir);
  file_ = store::storeFile(dir);
  store_.emplace(file_, options);
  const store::ExperimentInfo info = store_->openExperiment(experiment_id, configText(config));
  if (info.config_text != configText(config)) {
    throw store::StoreError("store " + file_ + " was written with another configuration than " +
                                "this one (see its config with `arl export`); resume it with " +
                                "`arl run --resume` or use a new store",
                            0);
  }
  for (const store::StoredQuery& q : store_->queries()) {
    unreplayed_[q.iteration].push_back(q);
    episode_of_[q.query_id] = q.episode_id;
    next_query_id_ = std::max(next_query_id_, q.query_id + 1);
  }
  for (store::StoredRating& r : store_->ratings()) {
    versions_[r.query_id].push_back(r);  // by rating id: each amendment after what it amends
    if (store::isAmendmentKind(r.kind)) {
      stored_amendments_.push_back(r);
    } else if (r.kind == "rating" || r.kind == store::kCantJudgeKind) {
      ratings_[r.query_id] = std::move(r);
    }
  }
  replies_ = store_->replies();
}

std::vector<dds::RewardRequest> RewardJournal::storedRequests() {
  std::vector<dds::RewardRequest> out;
  if (!store_) return out;
  const std::map<std::uint64_t, pb::EpisodeRecord> episodes = store_->episodes();
  for (const pb::RewardRequestRecord& r : store_->requests()) {
    dds::RewardRequest q;
    q.experiment_id(experiment_id_);
    q.iteration(r.iteration());
    q.outcome_dim(r.outcome_dim());
    q.omega_dim(r.omega_dim());
    q.task_config(r.task_config());
    for (const std::uint64_t id : r.episode_ids()) {
      const auto e = episodes.find(id);
      if (e == episodes.end()) {
        throw store::StoreError("store " + file_ + ": the request of iteration " +
                                    std::to_string(r.iteration()) + " names episode " +
                                    std::to_string(id) + ", which it does not hold",
                                0);
      }
      q.episode_ids().push_back(id);
      q.outcomes().insert(q.outcomes().end(), e->second.outcome().begin(),
                          e->second.outcome().end());
      q.seeds().push_back(e->second.seed());
      q.omegas().insert(q.omegas().end(), e->second.omega().begin(), e->second.omega().end());
      q.trajectories().push_back(fromRecord(e->second.trajectory()));
    }
    out.push_back(std::move(q));
  }
  return out;
}

void RewardJournal::recordRequest(const dds::RewardRequest& request) {
  if (!store_) return;
  pb::RewardRequestRecord r;
  r.set_iteration(request.iteration());
  r.mutable_episode_ids()->Add(request.episode_ids().begin(), request.episode_ids().end());
  r.set_task_config(request.task_config());
  r.set_outcome_dim(request.outcome_dim());
  r.set_omega_dim(request.omega_dim());
  std::vector<pb::EpisodeRecord> episodes;
  const std::size_t d = request.outcome_dim(), w = request.omega_dim();
  for (std::size_t i = 0; i < request.episode_ids().size(); ++i) {
    pb::EpisodeRecord e;
    e.set_episode_id(request.episode_ids()[i]);
    e.set_iteration(request.iteration());
    e.set_seed(request.seeds()[i]);
    e.mutable_outcome()->Add(request.outcomes().begin() + static_cast<std::ptrdiff_t>(i * d),
                             request.outcomes().begin() + static_cast<std::ptrdiff_t>((i + 1) * d));
    e.mutable_omega()->Add(request.omegas().begin() + static_cast<std::ptrdiff_t>(i * w),
                           request.omegas().begin() + static_cast<std::ptrdiff_t>((i + 1) * w));
    *e.mutable_trajectory() = toRecord(request.trajectories()[i]);
    episodes.push_back(std::move(e));
  }
  store_->recordRequest(r, episodes);  // episodes already stored are left as they are
}

void RewardJournal::recordReply(const dds::RewardReply& reply) {
  pb::RewardReplyRecord r = toRecord(reply);
  if (store_) store_->recordReply(r);
  replies_[reply.iteration()] = std::move(r);
}

std::optional<pb::RewardReplyRecord> RewardJournal::storedReply(std::uint32_t iteration) const {
  const auto it = replies_.find(iteration);
  if (it == replies_.end()) return std::nullopt;
  return it->second;
}

RewardJournal::Slot RewardJournal::openQuery(std::uint32_t iteration, std::uint64_t episode_id) {
  auto stored = unreplayed_.find(iteration);
  if (stored != unreplayed_.end() && !stored->second.empty()) {
    const store::StoredQuery q = stored->second.front();
    stored->second.pop_front();
    if (q.episode_id != episode_id) {
      throw std::runtime_error(
          "store " + file_ + ": the replay of iteration " + std::to_string(iteration) +
          " asks about episode " + std::to_string(episode_id) + " where the stored query " +
          std::to_string(q.query_id) + " asked about episode " + std::to_string(q.episode_id) +
          ": the store and this build's algorithm disagree");
    }
    Slot slot{q.query_id, q.asked_unix_ns, std::nullopt, "", ""};
    const auto r = ratings_.find(q.query_id);
    if (r != ratings_.end()) {
      slot.rating = r->second.rating;
      slot.expert_id = r->second.expert_id;
      slot.client_kind = r->second.client_kind;
    }
    return slot;  // stored and unrated: re-opened under its own id
  }
  Slot slot{next_query_id_++, nowNs(), std::nullopt, "", ""};
  episode_of_[slot.query_id] = episode_id;
  if (store_)
    store_->recordQuery(
        store::StoredQuery{slot.query_id, episode_id, iteration, slot.asked_unix_ns});
  return slot;
}

void RewardJournal::recordRating(const Slot& query, const dds::ExpertRating& rating) {
  store::StoredRating r;
  r.query_id = query.query_id;
  r.rating = rating.rating();
  r.expert_id = rating.expert_id();
  r.client_kind = rating.client_kind();
  r.received_unix_ns = nowNs();
  r.expert_ns = r.received_unix_ns - query.asked_unix_ns;
  r.episode_id = episodeOf(r.query_id);
  r.rating_id = store_ ? store_->recordRating(r) : next_memory_rating_id_++;
  versions_[r.query_id].push_back(r);
  ratings_[r.query_id] = std::move(r);
}

const std::vector<store::StoredRating>& RewardJournal::versionsOf(std::uint64_t query_id) const {
  static const std::vector<store::StoredRating> none;
  const auto it = versions_.find(query_id);
  return it == versions_.end() ? none : it->second;
}

std::uint64_t RewardJournal::episodeOf(std::uint64_t query_id) const {
  const auto it = episode_of_.find(query_id);
  return it == episode_of_.end() ? 0 : it->second;
}

const store::StoredRating& RewardJournal::recordAmendment(const dds::ExpertRating& rating,
                                                          const std::string& kind,
                                                          std::uint32_t applies_from) {
  std::vector<store::StoredRating>& chain = versions_.at(rating.query_id());
  store::StoredRating r;
  r.query_id = rating.query_id();
  r.episode_id = episodeOf(r.query_id);
  r.rating = kind == store::kUndoKind ? std::nan("") : rating.rating();
  r.expert_id = rating.expert_id();
  r.client_kind = rating.client_kind();
  r.received_unix_ns = nowNs();
  // The expert's time of a correction: from the version it replaces to its arrival.
  r.expert_ns = r.received_unix_ns - chain.back().received_unix_ns;
  r.kind =
      std::isnan(r.rating) && kind == store::kAmendmentKind ? store::kAmendCantJudgeKind : kind;
  r.amends_rating_id = chain.back().rating_id;
  r.applies_from_iteration = applies_from;
  r.rating_id = store_ ? store_->recordRating(r) : next_memory_rating_id_++;
  chain.push_back(std::move(r));
  return chain.back();
}

const store::StoredRating* RewardJournal::ratingOf(std::uint64_t query_id) const {
  const auto it = ratings_.find(query_id);
  return it == ratings_.end() ? nullptr : &it->second;
}

}  // namespace arl
