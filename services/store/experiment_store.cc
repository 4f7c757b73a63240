#include "services/store/experiment_store.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <thread>

namespace arl::store {
namespace {

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

template <typename Message>
std::string blob(const Message& m) {
  std::string out;
  if (!m.SerializeToString(&out)) throw StoreError("cannot serialise a store record", 0);
  return out;
}

template <typename Message>
Message parse(const std::string& bytes, const std::string& table) {
  Message m;
  if (!m.ParseFromString(bytes)) {
    throw StoreError("a record of table " + table + " does not parse: the store is corrupt",
                     SQLITE_CORRUPT);
  }
  return m;
}

// Migrations: the SQL that takes the schema from version i-1 to version i (index i-1).
const char* const kMigrations[] = {
    // 1: the initial schema.
    R"sql(
CREATE TABLE experiment (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  experiment_id TEXT NOT NULL,
  config_text TEXT NOT NULL,
  created_unix_ns INTEGER NOT NULL,
  finished_unix_ns INTEGER NOT NULL DEFAULT 0,
  summary_json TEXT NOT NULL DEFAULT '');
CREATE TABLE episodes (
  episode_id INTEGER PRIMARY KEY,
  iteration INTEGER NOT NULL,
  seed INTEGER NOT NULL,
  record BLOB NOT NULL);
CREATE TABLE reward_requests (
  iteration INTEGER PRIMARY KEY,
  received_unix_ns INTEGER NOT NULL,
  record BLOB NOT NULL);
CREATE TABLE reward_replies (
  iteration INTEGER PRIMARY KEY,
  sent_unix_ns INTEGER NOT NULL,
  record BLOB NOT NULL);
CREATE TABLE queries (
  query_id INTEGER PRIMARY KEY,
  episode_id INTEGER NOT NULL,
  iteration INTEGER NOT NULL,
  asked_unix_ns INTEGER NOT NULL);
CREATE TABLE ratings (
  rating_id INTEGER PRIMARY KEY AUTOINCREMENT,
  query_id INTEGER NOT NULL REFERENCES queries (query_id),
  rating REAL NOT NULL,
  expert_id TEXT NOT NULL,
  client_kind TEXT NOT NULL DEFAULT '',
  received_unix_ns INTEGER NOT NULL,
  expert_ns INTEGER NOT NULL DEFAULT 0);
CREATE TABLE rollout_results (
  episode_id INTEGER PRIMARY KEY,
  iteration INTEGER NOT NULL,
  record BLOB NOT NULL);
CREATE TABLE policy_checkpoints (
  iteration INTEGER PRIMARY KEY,
  written_unix_ns INTEGER NOT NULL,
  record BLOB NOT NULL);
)sql",
    // 2: amendments and "can't judge" are rating events of their own kind; one plain rating
    // per query at most.
    R"sql(
ALTER TABLE ratings ADD COLUMN kind TEXT NOT NULL DEFAULT 'rating';
ALTER TABLE ratings ADD COLUMN amends_rating_id INTEGER REFERENCES ratings (rating_id);
CREATE UNIQUE INDEX ratings_one_per_query ON ratings (query_id) WHERE kind = 'rating';
)sql",
    // 3: when an amendment takes effect (so a restart replays it at the same point), and no
    // rating event is amended twice.
    R"sql(
ALTER TABLE ratings ADD COLUMN applies_from_iteration INTEGER NOT NULL DEFAULT 0;
CREATE UNIQUE INDEX ratings_amended_once ON ratings (amends_rating_id)
  WHERE amends_rating_id IS NOT NULL;
)sql",
};
static_assert(sizeof(kMigrations) / sizeof(kMigrations[0]) == kSchemaVersion);

}  // namespace

bool isAmendmentKind(const std::string& kind) {
  return kind == kAmendmentKind || kind == kAmendCantJudgeKind || kind == kUndoKind;
}

std::string storeFile(const std::string& dir) {
  return (std::filesystem::path(dir) / "experiment.sqlite").string();
}

void ExperimentStore::switchToWal(int busy_ms) {
  // Two processes creating one store at once (arl-reward and arl-policy, or a service restarted
  // by `arl run` while the other starts) race in the switch to WAL: SQLite answers the loser
  // SQLITE_BUSY without calling the busy handler, or SQLITE_IOERR while the winner creates the
  // -wal file. Both are transient: try again until the busy time-out.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(busy_ms);
  for (int attempt = 0;; ++attempt) {
    try {
      db_.exec("PRAGMA journal_mode=WAL");
      return;
    } catch (const StoreError& e) {
      const bool transient = e.code() == SQLITE_BUSY || e.code() == SQLITE_IOERR;
      if (!transient || std::chrono::steady_clock::now() >= deadline) throw;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(std::min(2 + 2 * attempt, 50)));
  }
}

ExperimentStore::ExperimentStore(const std::string& file, StoreOptions options)
    : db_(file, !options.existing, options.busy_ms) {
  // A power cut loses nothing committed: WAL with a sync of the log on every commit.
  if (!options.existing) switchToWal(options.busy_ms);
  db_.exec("PRAGMA synchronous=FULL");
  db_.exec("PRAGMA foreign_keys=ON");
  {
    Statement check(db_, "PRAGMA quick_check");
    if (check.step() && check.text(0) != "ok") {
      throw StoreError("store " + file + " fails its integrity check: " + check.text(0),
                       SQLITE_CORRUPT);
    }
  }
  if (!options.existing) {
    db_.exec(
        "CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL, "
        "applied_unix_ns INTEGER NOT NULL)");
  }
  const int version = schemaVersion();
  if (version > kSchemaVersion) {
    throw StoreError("store " + file + " has schema version " + std::to_string(version) +
                         ", newer than this build's " + std::to_string(kSchemaVersion) +
                         ": open it with a newer ARL",
                     0);
  }
  if (!options.existing) migrate(std::min(options.create_version, kSchemaVersion));
  if (options.max_bytes > 0) {
    // SQLite never shrinks max_page_count below the pages in use, so 1 byte means "no growth".
    Statement page(db_, "PRAGMA page_size");
    page.step();
    const std::int64_t pages = std::max<std::int64_t>(1, options.max_bytes / page.integer(0));
    db_.exec("PRAGMA max_page_count=" + std::to_string(pages));
  }
}

int ExperimentStore::schemaVersion() {
  Statement table(db_, "SELECT 1 FROM sqlite_master WHERE name = 'schema_version'");
  if (!table.step()) return 0;  // a file created but never initialised (a crash at creation)
  Statement s(db_, "SELECT COALESCE(MAX(version), 0) FROM schema_version");
  s.step();
  return static_cast<int>(s.integer(0));
}

std::string ExperimentStore::setting(const std::string& name) {
  Statement s(db_, "PRAGMA " + name);
  return s.step() ? s.text(0) : std::string();
}

void ExperimentStore::migrate(int target) {
  int version = schemaVersion();
  if (version >= target) return;
  Transaction t(db_);
  version = schemaVersion();  // another process may have migrated it meanwhile
  for (; version < target; ++version) {
    db_.exec(kMigrations[version]);
    Statement(db_, "INSERT INTO schema_version VALUES (?, ?)")
        .bind(1, std::int64_t{version + 1})
        .bind(2, nowNs())
        .run();
  }
  t.commit();
}

ExperimentInfo ExperimentStore::openExperiment(const std::string& experiment_id,
                                               const std::string& config_text) {
  Transaction t(db_);
  std::optional<ExperimentInfo> info = experiment();
  if (!info) {
    Statement(db_,
              "INSERT INTO experiment (id, experiment_id, config_text, created_unix_ns) "
              "VALUES (1, ?, ?, ?)")
        .bind(1, experiment_id)
        .bind(2, config_text)
        .bind(3, nowNs())
        .run();
    t.commit();
    return *experiment();
  }
  if (info->experiment_id != experiment_id) {
    throw StoreError("store " + db_.path() + " holds experiment '" + info->experiment_id +
                         "', not '" + experiment_id + "'",
                     0);
  }
  t.commit();
  return *info;
}

std::optional<ExperimentInfo> ExperimentStore::experiment() {
  if (schemaVersion() == 0) return std::nullopt;
  Statement s(db_,
              "SELECT experiment_id, config_text, created_unix_ns, finished_unix_ns, "
              "summary_json FROM experiment WHERE id = 1");
  if (!s.step()) return std::nullopt;
  return ExperimentInfo{s.text(0), s.text(1), s.integer(2), s.integer(3), s.text(4)};
}

void ExperimentStore::markFinished(const std::string& summary_json) {
  Transaction t(db_);
  Statement(db_, "UPDATE experiment SET finished_unix_ns = ?, summary_json = ? WHERE id = 1")
      .bind(1, nowNs())
      .bind(2, summary_json)
      .run();
  t.commit();
}

void ExperimentStore::recordRequest(const pb::RewardRequestRecord& request,
                                    const std::vector<pb::EpisodeRecord>& new_episodes) {
  Transaction t(db_);
  Statement e(db_, "INSERT OR IGNORE INTO episodes VALUES (?, ?, ?, ?)");
  for (const pb::EpisodeRecord& ep : new_episodes) {
    e.bind(1, static_cast<std::int64_t>(ep.episode_id()))
        .bind(2, std::int64_t{ep.iteration()})
        .bind(3, static_cast<std::int64_t>(ep.seed()))
        .bindBlob(4, blob(ep))
        .run();
  }
  Statement(db_, "INSERT OR IGNORE INTO reward_requests VALUES (?, ?, ?)")
      .bind(1, std::int64_t{request.iteration()})
      .bind(2, nowNs())
      .bindBlob(3, blob(request))
      .run();
  t.commit();
}

std::vector<pb::RewardRequestRecord> ExperimentStore::requests() {
  std::vector<pb::RewardRequestRecord> out;
  Statement s(db_, "SELECT record FROM reward_requests ORDER BY iteration");
  while (s.step()) out.push_back(parse<pb::RewardRequestRecord>(s.text(0), "reward_requests"));
  return out;
}

std::map<std::uint64_t, pb::EpisodeRecord> ExperimentStore::episodes() {
  std::map<std::uint64_t, pb::EpisodeRecord> out;
  Statement s(db_, "SELECT episode_id, record FROM episodes");
  while (s.step()) {
    out[static_cast<std::uint64_t>(s.integer(0))] = parse<pb::EpisodeRecord>(s.text(1), "episodes");
  }
  return out;
}

void ExperimentStore::recordQuery(const StoredQuery& q) {
  Transaction t(db_);
  Statement(db_, "INSERT INTO queries VALUES (?, ?, ?, ?)")
      .bind(1, static_cast<std::int64_t>(q.query_id))
      .bind(2, static_cast<std::int64_t>(q.episode_id))
      .bind(3, std::int64_t{q.iteration})
      .bind(4, q.asked_unix_ns)
      .run();
  t.commit();
}

std::vector<StoredQuery> ExperimentStore::queries() {
  std::vector<StoredQuery> out;
  Statement s(db_,
              "SELECT query_id, episode_id, iteration, asked_unix_ns FROM queries "
              "ORDER BY query_id");
  while (s.step()) {
    out.push_back(StoredQuery{static_cast<std::uint64_t>(s.integer(0)),
                              static_cast<std::uint64_t>(s.integer(1)),
                              static_cast<std::uint32_t>(s.integer(2)), s.integer(3)});
  }
  return out;
}

std::uint64_t ExperimentStore::maxQueryId() {
  Statement s(db_, "SELECT COALESCE(MAX(query_id), 0) FROM queries");
  s.step();
  return static_cast<std::uint64_t>(s.integer(0));
}

std::int64_t ExperimentStore::recordRating(const StoredRating& r) {
  const bool amendment = isAmendmentKind(r.kind);
  if (amendment != (r.amends_rating_id > 0)) {
    throw StoreError("a rating event of kind '" + r.kind + "' " +
                         (amendment ? "must name" : "cannot name") + " the rating it amends",
                     0);
  }
  // "Can't judge" has no value (NaN, which SQLite would store as NULL): its own kind instead.
  std::string kind = r.kind;
  if (std::isnan(r.rating) && kind == "rating") kind = kCantJudgeKind;
  if (std::isnan(r.rating) && kind == kAmendmentKind) kind = kAmendCantJudgeKind;
  Transaction t(db_);
  Statement insert(db_,
                   "INSERT INTO ratings (query_id, rating, expert_id, client_kind, "
                   "received_unix_ns, expert_ns, kind, amends_rating_id, applies_from_iteration) "
                   "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  insert.bind(1, static_cast<std::int64_t>(r.query_id))
      .bind(2, std::isnan(r.rating) ? 0.0 : r.rating)
      .bind(3, r.expert_id)
      .bind(4, r.client_kind)
      .bind(5, r.received_unix_ns)
      .bind(6, r.expert_ns)
      .bind(7, kind);
  if (amendment) {
    insert.bind(8, r.amends_rating_id);
  } else {
    insert.bindNull(8);
  }
  insert.bind(9, std::int64_t{r.applies_from_iteration}).run();
  const std::int64_t id = sqlite3_last_insert_rowid(db_.raw());
  t.commit();
  return id;
}

std::vector<StoredRating> ExperimentStore::ratings() {
  std::vector<StoredRating> out;
  Statement s(db_,
              "SELECT r.rating_id, r.query_id, q.episode_id, q.iteration, r.rating, r.expert_id, "
              "r.client_kind, r.received_unix_ns, r.expert_ns, r.kind, e.record, "
              "COALESCE(r.amends_rating_id, 0), r.applies_from_iteration "
              "FROM ratings r JOIN queries q ON q.query_id = r.query_id "
              "LEFT JOIN episodes e ON e.episode_id = q.episode_id ORDER BY r.rating_id");
  while (s.step()) {
    StoredRating r;
    r.rating_id = s.integer(0);
    r.query_id = static_cast<std::uint64_t>(s.integer(1));
    r.episode_id = static_cast<std::uint64_t>(s.integer(2));
    r.iteration = static_cast<std::uint32_t>(s.integer(3));
    r.rating = s.real(4);
    r.expert_id = s.text(5);
    r.client_kind = s.text(6);
    r.received_unix_ns = s.integer(7);
    r.expert_ns = s.integer(8);
    r.kind = s.text(9);
    if (r.kind == kCantJudgeKind || r.kind == kAmendCantJudgeKind || r.kind == kUndoKind) {
      r.rating = std::numeric_limits<double>::quiet_NaN();
    }
    r.amends_rating_id = s.integer(11);
    r.applies_from_iteration = static_cast<std::uint32_t>(s.integer(12));
    if (!s.isNull(10)) {
      const auto e = parse<pb::EpisodeRecord>(s.text(10), "episodes");
      r.outcome.assign(e.outcome().begin(), e.outcome().end());
    }
    out.push_back(std::move(r));
  }
  return out;
}

void ExperimentStore::recordReply(const pb::RewardReplyRecord& reply) {
  Transaction t(db_);
  Statement(db_, "INSERT OR REPLACE INTO reward_replies VALUES (?, ?, ?)")
      .bind(1, std::int64_t{reply.iteration()})
      .bind(2, nowNs())
      .bindBlob(3, blob(reply))
      .run();
  t.commit();
}

std::map<std::uint32_t, pb::RewardReplyRecord> ExperimentStore::replies() {
  std::map<std::uint32_t, pb::RewardReplyRecord> out;
  Statement s(db_, "SELECT iteration, record FROM reward_replies");
  while (s.step()) {
    out[static_cast<std::uint32_t>(s.integer(0))] =
        parse<pb::RewardReplyRecord>(s.text(1), "reward_replies");
  }
  return out;
}

void ExperimentStore::recordResults(const std::vector<pb::RolloutResultRecord>& results) {
  Transaction t(db_);
  Statement s(db_, "INSERT OR IGNORE INTO rollout_results VALUES (?, ?, ?)");
  for (const pb::RolloutResultRecord& r : results) {
    s.bind(1, static_cast<std::int64_t>(r.episode_id()))
        .bind(2, std::int64_t{r.iteration()})
        .bindBlob(3, blob(r))
        .run();
  }
  t.commit();
}

std::map<std::uint64_t, pb::RolloutResultRecord> ExperimentStore::results() {
  std::map<std::uint64_t, pb::RolloutResultRecord> out;
  Statement s(db_, "SELECT episode_id, record FROM rollout_results");
  while (s.step()) {
    out[static_cast<std::uint64_t>(s.integer(0))] =
        parse<pb::RolloutResultRecord>(s.text(1), "rollout_results");
  }
  return out;
}

void ExperimentStore::recordCheckpoint(const pb::PolicyCheckpoint& checkpoint) {
  Transaction t(db_);
  Statement(db_, "INSERT OR REPLACE INTO policy_checkpoints VALUES (?, ?, ?)")
      .bind(1, std::int64_t{checkpoint.iteration()})
      .bind(2, nowNs())
      .bindBlob(3, blob(checkpoint))
      .run();
  t.commit();
}

std::map<std::uint32_t, pb::PolicyCheckpoint> ExperimentStore::checkpoints() {
  std::map<std::uint32_t, pb::PolicyCheckpoint> out;
  Statement s(db_, "SELECT iteration, record FROM policy_checkpoints");
  while (s.step()) {
    out[static_cast<std::uint32_t>(s.integer(0))] =
        parse<pb::PolicyCheckpoint>(s.text(1), "policy_checkpoints");
  }
  return out;
}

}  // namespace arl::store
