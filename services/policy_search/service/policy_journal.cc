#include "services/policy_search/service/policy_journal.h"

#include <filesystem>
#include <stdexcept>

#include "services/common/record_convert.h"

namespace arl {

PolicyJournal::PolicyJournal(const std::string& dir, const std::string& experiment_id,
                             const pb::ExperimentConfig& config)
    : experiment_id_(experiment_id), seed_(config.seed()) {
  if (dir.empty()) return;
  std::filesystem::create_directories(dir);
  file_ = store::storeFile(dir);
  store_.emplace(file_);
  const store::ExperimentInfo info = store_->openExperiment(experiment_id, configText(config));
  if (info.config_text != configText(config)) {
    throw store::StoreError("store " + file_ + " was written with another configuration than " +
                                "this one; resume it with `arl run --resume` or use a new store",
                            0);
  }
  for (const auto& [id, r] : store_->results()) results_.emplace(id, fromRecord(r, experiment_id));
  checkpoints_ = store_->checkpoints();
}

const arl::dds::RolloutResult* PolicyJournal::result(std::uint64_t episode_id) const {
  const auto it = results_.find(episode_id);
  return it == results_.end() ? nullptr : &it->second;
}

void PolicyJournal::recordResults(const std::map<std::uint64_t, arl::dds::RolloutResult>& results) {
  std::vector<pb::RolloutResultRecord> fresh;
  for (const auto& [id, r] : results) {
    if (results_.emplace(id, r).second) fresh.push_back(toRecord(r));
  }
  if (store_ && !fresh.empty()) store_->recordResults(fresh);
}

std::optional<arl::dds::RewardReply> PolicyJournal::reply(int iteration) const {
  const auto it = checkpoints_.find(static_cast<std::uint32_t>(iteration));
  if (it == checkpoints_.end()) return std::nullopt;
  return fromRecord(it->second.reply(), experiment_id_);
}

void PolicyJournal::checkpoint(int iteration, const PolicySearch& search,
                               const arl::dds::RewardReply& reply) {
  const GaussianPolicy& pi = search.learner().policy();
  pb::PolicyCheckpoint cp;
  cp.set_experiment_id(experiment_id_);
  cp.set_iteration(static_cast<std::uint32_t>(iteration));
  cp.set_dim(static_cast<std::uint32_t>(pi.dim()));
  cp.set_context_dim(static_cast<std::uint32_t>(pi.contextDim()));
  cp.mutable_mean()->Add(pi.mean().data(), pi.mean().data() + pi.mean().size());
  for (Eigen::Index r = 0; r < pi.gain().rows(); ++r) {
    for (Eigen::Index c = 0; c < pi.gain().cols(); ++c) cp.add_gain(pi.gain()(r, c));
  }
  for (Eigen::Index r = 0; r < pi.covariance().rows(); ++r) {
    for (Eigen::Index c = 0; c < pi.covariance().cols(); ++c) {
      cp.add_covariance(pi.covariance()(r, c));
    }
  }
  cp.set_next_episode_id(search.nextEpisodeId());
  cp.set_experiment_seed(seed_);
  for (const Episode& e : search.window()) cp.add_window_episode_ids(e.id);
  *cp.mutable_reply() = toRecord(reply);
  const auto stored = checkpoints_.find(cp.iteration());
  if (stored != checkpoints_.end()) {
    if (stored->second.SerializeAsString() != cp.SerializeAsString()) {
      throw std::runtime_error("store " + file_ + ": the replay of iteration " +
                               std::to_string(iteration) +
                               " gives another policy than its checkpoint: the store and this "
                               "build's algorithm disagree");
    }
    return;
  }
  if (store_) store_->recordCheckpoint(cp);
  checkpoints_.emplace(cp.iteration(), std::move(cp));
}

void PolicyJournal::finished(const std::string& summary_json) {
  if (store_) store_->markFinished(summary_json);
}

}  // namespace arl
