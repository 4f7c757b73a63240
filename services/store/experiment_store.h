// The experiment store: everything an experiment must not lose, in one SQLite file per
// experiment (WAL, synchronous=FULL, so a committed transaction survives a crash or power cut).
// Both services of an experiment write to the same file through their own connections: the
// reward service its episodes, queries, ratings and replies, the policy service its rollout
// results and per-iteration checkpoints. A service restarted on the file replays it to the state
// it had (services/store/ is plain storage: the replay lives in the service shells).
//
// Rows hold their key columns in SQL and the structured record as a protobuf blob
// (idl/arl.proto), so the schema changes rarely; the schema is versioned and migrated forward
// in place (migrations run in one transaction); a file from a newer version is refused.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "arl.pb.h"
#include "services/store/sqlite.h"

namespace arl::store {

// The schema this build writes. Version history (each step in migrate() of the .cc):
//   1  experiment, episodes, reward_requests, reward_replies, queries, ratings,
//      rollout_results, policy_checkpoints
//   2  ratings: kind ('rating', 'amendment', 'cant_judge') and amends_rating_id, and at most
//      one kind='rating' row per query (a unique partial index)
//   3  ratings: applies_from_iteration (the reward model's iteration from which an amendment is
//      used), and a rating event is amended at most once (a unique partial index)
constexpr int kSchemaVersion = 3;

// The store file of an experiment whose store directory is `dir`.
std::string storeFile(const std::string& dir);

struct StoreOptions {
  int busy_ms = 5000;          // how long a write waits for another process's lock
  bool existing = false;       // open only an existing store, as it is: no creation, no migration
  std::int64_t max_bytes = 0;  // >0: a size limit (writes beyond it fail as on a full disk)
  int create_version = kSchemaVersion;  // tests: create (and stop migrating) at this version
};

struct StoredQuery {
  std::uint64_t query_id = 0;
  std::uint64_t episode_id = 0;
  std::uint32_t iteration = 0;
  std::int64_t asked_unix_ns = 0;
};

// The kind of a "can't judge" event: no value, never asked again, no observation.
inline constexpr const char* kCantJudgeKind = "cant_judge";
// Amend / undo: rating events that name the event they replace (amends_rating_id).
inline constexpr const char* kAmendmentKind = "amendment";                  // a new value
inline constexpr const char* kAmendCantJudgeKind = "amendment_cant_judge";  // now "can't judge"
inline constexpr const char* kUndoKind = "undo";  // withdrawn: the rating is taken back
bool isAmendmentKind(const std::string& kind);

struct StoredRating {
  std::int64_t rating_id = 0;
  std::uint64_t query_id = 0;
  std::uint64_t episode_id = 0;
  std::uint32_t iteration = 0;
  double rating = 0.0;
  std::string expert_id;
  std::string client_kind;  // empty if the client did not say
  std::int64_t received_unix_ns = 0;
  std::int64_t expert_ns = 0;   // from the query's first announcement to the rating's arrival
  std::string kind = "rating";  // a NaN rating ("can't judge") is stored as kCantJudgeKind
  std::vector<double> outcome;
  std::int64_t amends_rating_id = 0;         // an amendment: the rating event it replaces
  std::uint32_t applies_from_iteration = 0;  // an amendment: used from this iteration on
};

struct ExperimentInfo {
  std::string experiment_id;
  std::string config_text;  // the effective ExperimentConfig, protobuf text format
  std::int64_t created_unix_ns = 0;
  std::int64_t finished_unix_ns = 0;  // 0: not finished
  std::string summary_json;           // summary.json of a finished experiment
};

class ExperimentStore {
 public:
  // Opens or creates the store file; checks its integrity and migrates it to kSchemaVersion.
  // Throws StoreError: corrupt, newer schema, locked for longer than busy_ms, unwritable.
  explicit ExperimentStore(const std::string& file, StoreOptions options = {});

  int schemaVersion();
  const std::string& file() const { return db_.path(); }
  // The value of one of this connection's settings, `PRAGMA <name>` as text: "synchronous" is
  // "2" (FULL), "journal_mode" "wal", "foreign_keys" "1" (what the durability tests read back).
  std::string setting(const std::string& name);

  // The first service to open the store records the experiment; later openers must agree on
  // the experiment id (a store holds one experiment).
  ExperimentInfo openExperiment(const std::string& experiment_id, const std::string& config_text);
  std::optional<ExperimentInfo> experiment();
  void markFinished(const std::string& summary_json);

  // --- reward service
  // One transaction: the request and the episodes not stored yet.
  void recordRequest(const pb::RewardRequestRecord& request,
                     const std::vector<pb::EpisodeRecord>& new_episodes);
  std::vector<pb::RewardRequestRecord> requests();  // by iteration
  std::map<std::uint64_t, pb::EpisodeRecord> episodes();
  void recordQuery(const StoredQuery& query);
  std::vector<StoredQuery> queries();  // by query id
  std::uint64_t maxQueryId();
  // Commits the rating (the caller acknowledges it only after this returns); returns its id.
  // Throws StoreError if not stored; a second kind='rating' row for a query violates the
  // unique index and throws too, and so does a second amendment of the same rating event.
  // An amendment (kind kAmendmentKind, NaN rating: kAmendCantJudgeKind) or kUndoKind names
  // amends_rating_id.
  std::int64_t recordRating(const StoredRating& rating);
  std::vector<StoredRating> ratings();  // by rating id, with the episode's outcome
  void recordReply(const pb::RewardReplyRecord& reply);
  std::map<std::uint32_t, pb::RewardReplyRecord> replies();

  // --- policy service
  void recordResults(const std::vector<pb::RolloutResultRecord>& results);
  std::map<std::uint64_t, pb::RolloutResultRecord> results();
  void recordCheckpoint(const pb::PolicyCheckpoint& checkpoint);
  std::map<std::uint32_t, pb::PolicyCheckpoint> checkpoints();

 private:
  void switchToWal(int busy_ms);
  void migrate(int target);
  Database db_;
};

}  // namespace arl::store
