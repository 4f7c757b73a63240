// What arl-reward keeps in the experiment store, and how a restarted arl-reward finds its place:
// the stored requests are handled again in iteration order, and the acquisition loop's questions
// are answered from the stored queries and ratings in the order they were asked (the loop is
// deterministic), until the replay reaches a question the store has no rating for. That query
// keeps its id (an expert's pending rating for it is accepted); new queries get ids above every
// stored one, so an id is never re-used. Without a store directory nothing is durable.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "arl.h"
#include "arl.pb.h"
#include "services/store/experiment_store.h"

namespace arl {

class RewardJournal {
 public:
  // `dir` empty: no store. Throws store::StoreError (unusable store, another experiment's store,
  // or a store written with another configuration).
  RewardJournal(const std::string& dir, const std::string& experiment_id,
                const pb::ExperimentConfig& config, const store::StoreOptions& options = {});

  bool durable() const { return store_.has_value(); }
  const std::string& file() const { return file_; }

  // The stored requests, rebuilt as received, in iteration order (what a restart replays).
  std::vector<dds::RewardRequest> storedRequests();
  // Stores the request and its episodes not yet stored (throws store::StoreError).
  void recordRequest(const dds::RewardRequest& request);
  void recordReply(const dds::RewardReply& reply);
  std::optional<pb::RewardReplyRecord> storedReply(std::uint32_t iteration) const;

  struct Slot {
    std::uint64_t query_id = 0;
    std::int64_t asked_unix_ns = 0;
    std::optional<double> rating;        // set: answered from the store, nothing to ask
    std::string expert_id, client_kind;  // with `rating`: who gave it, through what
  };
  // The query for the acquisition loop's next question about `episode_id` in `iteration`:
  // the stored one while replaying (throws std::runtime_error if the store disagrees with the
  // replay), else a new one, stored before it is published.
  Slot openQuery(std::uint32_t iteration, std::uint64_t episode_id);
  // Commits an accepted rating; throws store::StoreError if it could not be stored.
  void recordRating(const Slot& query, const dds::ExpertRating& rating);
  // The stored rating of a query, if any (to acknowledge an expert's repeated copy).
  const store::StoredRating* ratingOf(std::uint64_t query_id) const;
  std::size_t ratings() const { return ratings_.size(); }  // stored (or kept) ratings

  // Amend / undo. The versions of a query's rating, oldest first (the first rating is version
  // 1, each amendment the next); empty if the query has no rating.
  const std::vector<store::StoredRating>& versionsOf(std::uint64_t query_id) const;
  std::uint32_t versionOf(std::uint64_t query_id) const {
    return static_cast<std::uint32_t>(versionsOf(query_id).size());
  }
  // The episode a stored query asked about (0 if the query is unknown).
  std::uint64_t episodeOf(std::uint64_t query_id) const;
  // Commits a correction of the query's current version (kind: kAmendmentKind or kUndoKind;
  // a NaN rating is "can't judge"), used from `applies_from` on; throws store::StoreError.
  const store::StoredRating& recordAmendment(const dds::ExpertRating& rating,
                                             const std::string& kind, std::uint32_t applies_from);
  // The amendments the store held when opened, in the order they were stored.
  const std::vector<store::StoredRating>& storedAmendments() const { return stored_amendments_; }

 private:
  std::string experiment_id_;
  std::string file_;
  std::optional<store::ExperimentStore> store_;
  std::map<std::uint32_t, std::deque<store::StoredQuery>> unreplayed_;  // by iteration, in order
  std::map<std::uint64_t, store::StoredRating> ratings_;                // by query id
  std::map<std::uint32_t, pb::RewardReplyRecord> replies_;
  std::uint64_t next_query_id_ = 1;
  std::map<std::uint64_t, std::vector<store::StoredRating>> versions_;  // by query id
  std::map<std::uint64_t, std::uint64_t> episode_of_;                   // query id -> episode
  std::vector<store::StoredRating> stored_amendments_;
  std::int64_t next_memory_rating_id_ = 1;  // rating ids without a store
};

}  // namespace arl
