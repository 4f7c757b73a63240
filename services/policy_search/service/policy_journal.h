// What arl-policy keeps in the experiment store, and how a restarted arl-policy finds its place.
// The policy search is deterministic given its rollout results and rewards, so a restart runs
// the iteration loop again and takes, for every iteration with a checkpoint, the stored results
// and the stored reward reply instead of dispatching and asking; the checkpoint's policy
// parameters must then match the replayed ones (else the restart stops, saying so). Episodes
// without a stored result (in flight at the crash) are dispatched again: the same ids, hence
// the same seeds and omegas. Without a store directory nothing is durable.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "arl.h"
#include "arl.pb.h"
#include "services/policy_search/policy_search.h"
#include "services/store/experiment_store.h"

namespace arl {

class PolicyJournal {
 public:
  // `dir` empty: no store. Throws store::StoreError.
  PolicyJournal(const std::string& dir, const std::string& experiment_id,
                const pb::ExperimentConfig& config);

  bool durable() const { return store_.has_value(); }
  const std::string& file() const { return file_; }
  int storedIterations() const { return static_cast<int>(checkpoints_.size()); }

  const arl::dds::RolloutResult* result(std::uint64_t episode_id) const;
  // Stores the results not stored yet, in one transaction.
  void recordResults(const std::map<std::uint64_t, arl::dds::RolloutResult>& results);
  // The reward reply a checkpointed iteration used.
  std::optional<arl::dds::RewardReply> reply(int iteration) const;
  // After the update of `iteration`: stores its checkpoint, or (replaying) checks it.
  void checkpoint(int iteration, const PolicySearch& search, const arl::dds::RewardReply& reply);
  void finished(const std::string& summary_json);

 private:
  std::string experiment_id_;
  std::uint64_t seed_ = 0;
  std::string file_;
  std::optional<store::ExperimentStore> store_;
  std::map<std::uint64_t, arl::dds::RolloutResult> results_;
  std::map<std::uint32_t, pb::PolicyCheckpoint> checkpoints_;
};

}  // namespace arl
