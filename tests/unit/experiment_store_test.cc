// The experiment store on real SQLite files: round trips of every record, one rating per query,
// ids that survive reopening, the schema migration from version 1, and refusals of a newer
// schema, a corrupt file, a locked store and a full one; the durability settings read back.
#include "services/store/experiment_store.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

namespace arl::store {
namespace {

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("arl-store-test-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    file_ = storeFile(dir_.string());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  static pb::EpisodeRecord episode(std::uint64_t id) {
    pb::EpisodeRecord e;
    e.set_episode_id(id);
    e.set_iteration(0);
    e.set_seed(1000 + id);
    e.add_outcome(0.5 * static_cast<double>(id));
    e.add_outcome(-1.0);
    e.add_omega(3.0);
    e.mutable_trajectory()->set_frame_count(2);
    return e;
  }
  static StoredRating rating(std::uint64_t query, double value) {
    StoredRating r;
    r.query_id = query;
    r.rating = value;
    r.expert_id = "expert-1";
    r.client_kind = "programmed";
    r.received_unix_ns = 42;
    r.expert_ns = 7;
    return r;
  }
  // An experiment with one request, two queries and one rating.
  static void fill(ExperimentStore& s) {
    s.openExperiment("exp-1", "seed: 3");
    pb::RewardRequestRecord req;
    req.set_iteration(0);
    req.add_episode_ids(0);
    req.add_episode_ids(1);
    s.recordRequest(req, {episode(0), episode(1)});
    s.recordQuery(StoredQuery{1, 1, 0, 100});
    s.recordQuery(StoredQuery{2, 0, 0, 200});
    s.recordRating(rating(1, 950.0));
  }

  std::filesystem::path dir_;
  std::string file_;
};

TEST_F(StoreTest, RecordsSurviveReopening) {
  {
    ExperimentStore s(file_);
    fill(s);
    pb::RewardReplyRecord reply;
    reply.set_iteration(0);
    reply.add_mean(1.5);
    s.recordReply(reply);
    pb::RolloutResultRecord result;
    result.set_episode_id(5);
    result.add_outcome(2.0);
    s.recordResults({result});
    pb::PolicyCheckpoint cp;
    cp.set_iteration(0);
    cp.set_next_episode_id(20);
    cp.add_window_episode_ids(3);
    s.recordCheckpoint(cp);
  }
  ExperimentStore s(file_);
  EXPECT_EQ(s.schemaVersion(), kSchemaVersion);
  ASSERT_TRUE(s.experiment());
  EXPECT_EQ(s.experiment()->experiment_id, "exp-1");
  EXPECT_EQ(s.experiment()->config_text, "seed: 3");
  ASSERT_EQ(s.requests().size(), 1u);
  EXPECT_EQ(s.requests()[0].episode_ids_size(), 2);
  ASSERT_EQ(s.episodes().size(), 2u);
  EXPECT_EQ(s.episodes().at(1).seed(), 1001u);
  EXPECT_EQ(s.maxQueryId(), 2u);
  const std::vector<StoredRating> ratings = s.ratings();
  ASSERT_EQ(ratings.size(), 1u);
  EXPECT_EQ(ratings[0].query_id, 1u);
  EXPECT_EQ(ratings[0].episode_id, 1u);
  EXPECT_EQ(ratings[0].rating, 950.0);
  EXPECT_EQ(ratings[0].expert_id, "expert-1");
  EXPECT_EQ(ratings[0].client_kind, "programmed");
  EXPECT_EQ(ratings[0].kind, "rating");
  EXPECT_EQ(ratings[0].outcome, (std::vector<double>{0.5, -1.0}));
  EXPECT_EQ(s.replies().at(0).mean(0), 1.5);
  EXPECT_EQ(s.results().at(5).outcome(0), 2.0);
  EXPECT_EQ(s.checkpoints().at(0).next_episode_id(), 20u);
  EXPECT_EQ(s.checkpoints().at(0).window_episode_ids(0), 3u);
}

TEST_F(StoreTest, OneRatingPerQueryAndOneExperimentPerStore) {
  ExperimentStore s(file_);
  fill(s);
  EXPECT_THROW(s.recordRating(rating(1, 10.0)), StoreError);   // query 1 is rated already
  EXPECT_THROW(s.recordRating(rating(99, 10.0)), StoreError);  // no such query
  EXPECT_EQ(s.ratings().size(), 1u);
  EXPECT_EQ(s.ratings()[0].rating, 950.0);
  EXPECT_NO_THROW(s.recordRating(rating(2, 10.0)));
  EXPECT_THROW(s.openExperiment("exp-2", "seed: 3"), StoreError);
  EXPECT_EQ(s.openExperiment("exp-1", "ignored").config_text, "seed: 3");
}

TEST_F(StoreTest, MigratesVersionOneInPlace) {
  {
    StoreOptions v1;
    v1.create_version = 1;
    ExperimentStore s(file_, v1);
    EXPECT_EQ(s.schemaVersion(), 1);
    // A version-1 rating, written as version 1 would (no kind column).
    Database db(file_, false, 1000);
    db.exec("INSERT INTO queries VALUES (7, 3, 0, 1)");
    db.exec(
        "INSERT INTO ratings (query_id, rating, expert_id, received_unix_ns) "
        "VALUES (7, 123.5, 'old-expert', 9)");
  }
  ExperimentStore s(file_);
  EXPECT_EQ(s.schemaVersion(), kSchemaVersion);
  const std::vector<StoredRating> ratings = s.ratings();
  ASSERT_EQ(ratings.size(), 1u);
  EXPECT_EQ(ratings[0].rating, 123.5);
  EXPECT_EQ(ratings[0].expert_id, "old-expert");
  EXPECT_EQ(ratings[0].kind, "rating");
  // Version 2's index applies to the migrated rows too.
  EXPECT_THROW(s.recordRating(rating(7, 1.0)), StoreError);
}

// Amend / undo: a correction is a row of its own naming the row it replaces; both are kept, a
// row is amended at most once, and a correction must name what it amends.
TEST_F(StoreTest, KeepsCorrectionsLinkedAndAmendsARatingOnce) {
  {
    ExperimentStore s(file_);
    fill(s);  // rating 1: query 1, 950
    StoredRating amended = rating(1, 400.0);
    amended.kind = kAmendmentKind;
    amended.amends_rating_id = 1;
    amended.applies_from_iteration = 1;
    EXPECT_EQ(s.recordRating(amended), 2);
    StoredRating again = amended;  // a second amendment of rating 1
    again.rating = 300.0;
    EXPECT_THROW(s.recordRating(again), StoreError);
    StoredRating unlinked = rating(1, 10.0);
    unlinked.kind = kAmendmentKind;  // names nothing
    EXPECT_THROW(s.recordRating(unlinked), StoreError);
    StoredRating undo = rating(1, std::nan(""));
    undo.kind = kUndoKind;
    undo.amends_rating_id = 2;
    undo.applies_from_iteration = 2;
    EXPECT_EQ(s.recordRating(undo), 3);
    StoredRating cant = rating(2, std::nan(""));
    EXPECT_EQ(s.recordRating(cant), 4);
    StoredRating to_value = rating(2, 5.0);
    to_value.kind = kAmendmentKind;
    to_value.amends_rating_id = 4;
    EXPECT_EQ(s.recordRating(to_value), 5);
    StoredRating back = rating(2, std::nan(""));
    back.kind = kAmendmentKind;  // amended to "can't judge": its own kind
    back.amends_rating_id = 5;
    EXPECT_EQ(s.recordRating(back), 6);
  }
  ExperimentStore s(file_);
  const std::vector<StoredRating> r = s.ratings();
  ASSERT_EQ(r.size(), 6u);
  EXPECT_EQ(r[0].kind, "rating");
  EXPECT_EQ(r[0].rating, 950.0);
  EXPECT_EQ(r[0].amends_rating_id, 0);
  EXPECT_EQ(r[1].kind, kAmendmentKind);
  EXPECT_EQ(r[1].rating, 400.0);
  EXPECT_EQ(r[1].amends_rating_id, 1);
  EXPECT_EQ(r[1].applies_from_iteration, 1u);
  EXPECT_EQ(r[1].episode_id, 1u);
  EXPECT_EQ(r[2].kind, kUndoKind);
  EXPECT_TRUE(std::isnan(r[2].rating));
  EXPECT_EQ(r[2].amends_rating_id, 2);
  EXPECT_EQ(r[3].kind, kCantJudgeKind);
  EXPECT_EQ(r[4].rating, 5.0);
  EXPECT_EQ(r[5].kind, kAmendCantJudgeKind);
  EXPECT_TRUE(std::isnan(r[5].rating));
  EXPECT_TRUE(isAmendmentKind(r[5].kind) && !isAmendmentKind(r[3].kind));
}

// arl-reward and arl-policy open one store; after a crash `arl run` restarts one while the other
// is starting, so two processes create and open the same new file at once. Neither may fail
// with "database is locked" (seen once in the crash loop: arl-policy's PRAGMA journal_mode=WAL
// returned SQLITE_BUSY while arl-reward was creating the store).
TEST_F(StoreTest, TwoProcessesOpeningANewStoreAtOnceBothSucceed) {
  for (int round = 0; round < 40; ++round) {
    const std::string file = (dir_ / ("race-" + std::to_string(round) + ".sqlite")).string();
    int ready[2];
    ASSERT_EQ(pipe(ready), 0);
    std::vector<pid_t> children;
    for (int c = 0; c < 2; ++c) {
      const pid_t pid = fork();
      ASSERT_GE(pid, 0);
      if (pid == 0) {
        char go;
        close(ready[1]);
        if (read(ready[0], &go, 1) != 0) _exit(3);  // both start when the pipe closes
        try {
          ExperimentStore s(file);
          s.openExperiment("exp-race", "seed: 1");
          _exit(0);
        } catch (const StoreError& e) {
          std::fprintf(stderr, "child %d: %s\n", c, e.what());
          _exit(1);
        }
      }
      children.push_back(pid);
    }
    close(ready[0]);
    close(ready[1]);
    for (const pid_t pid : children) {
      int status = 0;
      ASSERT_EQ(waitpid(pid, &status, 0), pid);
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "round " << round;
    }
  }
}

TEST_F(StoreTest, RefusesNewerSchema) {
  { ExperimentStore s(file_); }
  {
    Database db(file_, false, 1000);
    db.exec("INSERT INTO schema_version VALUES (99, 0)");
  }
  try {
    ExperimentStore s(file_);
    FAIL() << "opened a store of schema 99";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 99"), std::string::npos) << e.what();
  }
}

TEST_F(StoreTest, RefusesCorruptFile) {
  {
    std::ofstream f(file_);
    f << std::string(8192, 'x');
  }
  try {
    ExperimentStore s(file_);
    FAIL() << "opened a file of garbage";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
  }
}

TEST_F(StoreTest, DetectsDamagedPages) {
  {
    ExperimentStore s(file_);
    fill(s);
    for (std::uint64_t i = 10; i < 400; ++i) s.recordQuery(StoredQuery{i, 0, 0, 0});
    Database db(file_, false, 1000);
    db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  }
  {  // Overwrite part of the file's later pages (the header stays intact).
    std::fstream f(file_, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4096 * 2 + 100);
    const std::string junk(6000, '\x5a');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  EXPECT_THROW(ExperimentStore s(file_), StoreError);
}

TEST_F(StoreTest, LockedStoreRefusesTheRatingAndKeepsNothingHalfDone) {
  StoreOptions quick;
  quick.busy_ms = 100;
  ExperimentStore s(file_, quick);
  fill(s);
  Database other(file_, false, 100);
  other.exec("BEGIN EXCLUSIVE");
  try {
    s.recordRating(rating(2, 5.0));
    FAIL() << "stored a rating into a locked store";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.code(), SQLITE_BUSY);
    EXPECT_NE(std::string(e.what()).find("locked"), std::string::npos) << e.what();
  }
  other.exec("ROLLBACK");
  EXPECT_EQ(s.ratings().size(), 1u);
  EXPECT_NO_THROW(s.recordRating(rating(2, 5.0)));
  EXPECT_EQ(s.ratings().size(), 2u);
}

TEST_F(StoreTest, FullStoreRefusesTheRatingAndSaysWhy) {
  {
    ExperimentStore s(file_);
    fill(s);
  }
  StoreOptions small;
  small.max_bytes = 1;  // no page beyond those the file has
  ExperimentStore s(file_, small);
  StoredRating big = rating(2, 5.0);
  big.expert_id = std::string(100000, 'e');  // needs new pages
  try {
    s.recordRating(big);
    FAIL() << "stored a rating into a full store";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.code(), SQLITE_FULL);
    EXPECT_NE(std::string(e.what()).find("full"), std::string::npos) << e.what();
  }
  EXPECT_EQ(s.ratings().size(), 1u);
}

// The durability settings (issue 21, item 8): WAL with a sync on every commit and foreign keys on,
// read back from the connection; a reopened store keeps WAL; a write waits busy_ms for a lock.
TEST_F(StoreTest, DurabilitySettingsAreThoseOfTheHeader) {
  {
    ExperimentStore s(file_);
    EXPECT_EQ(s.setting("journal_mode"), "wal");
    EXPECT_EQ(s.setting("synchronous"), "2");  // FULL: the log is synced on every commit
    EXPECT_EQ(s.setting("foreign_keys"), "1");
    fill(s);
  }
  StoreOptions existing;
  existing.existing = true;
  ExperimentStore again(file_, existing);
  EXPECT_EQ(again.setting("journal_mode"), "wal");
  EXPECT_EQ(again.setting("synchronous"), "2");
  EXPECT_EQ(again.setting("foreign_keys"), "1");
  Database plain(file_, false, 100);  // WAL is a property of the file, not the connection
  Statement mode(plain, "PRAGMA journal_mode");
  ASSERT_TRUE(mode.step());
  EXPECT_EQ(mode.text(0), "wal");
}

TEST_F(StoreTest, ARatingOfAQueryNeverAskedIsRefusedByTheForeignKey) {
  ExperimentStore s(file_);
  fill(s);
  try {
    s.recordRating(rating(99, 10.0));
    FAIL() << "stored a rating of query 99, which was never asked";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.code(), SQLITE_CONSTRAINT) << e.what();
  }
}

TEST_F(StoreTest, AWriteWaitsBusyMsForAnotherConnectionsLock) {
  StoreOptions patient;
  patient.busy_ms = 400;
  ExperimentStore s(file_, patient);
  fill(s);
  Database other(file_, false, 100);
  other.exec("BEGIN EXCLUSIVE");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(s.recordRating(rating(2, 5.0)), StoreError);
  const auto waited = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(waited, std::chrono::milliseconds(300)) << "the write gave up without waiting";
  EXPECT_LT(waited, std::chrono::seconds(5));
  other.exec("ROLLBACK");
}

}  // namespace
}  // namespace arl::store
