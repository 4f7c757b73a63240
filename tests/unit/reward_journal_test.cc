// Guards arl-reward's journal (reward_journal.h) on real SQLite stores in a temporary directory:
// requests, replies, queries and ratings recorded and found again after reopening; the replay on
// resume answers the acquisition loop's questions in the order they were asked, with the stored
// ratings ("can't judge" included), and refuses a replay that disagrees with the store; query ids
// are never re-used; another experiment's or another configuration's store is refused with a
// StoreError; without a directory nothing is durable.
#include "services/reward_model/service/reward_journal.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace arl {
namespace {

class JournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (std::filesystem::temp_directory_path() /
            ("arl-journal-test-" + std::to_string(getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    std::filesystem::remove_all(dir_);
    config_.set_seed(7);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Iteration `it`'s request for episodes first..first+n-1 (outcome dim 2, omega dim 1).
  static dds::RewardRequest request(std::uint32_t it, std::uint64_t first, int n) {
    dds::RewardRequest r;
    r.experiment_id("exp");
    r.iteration(it);
    r.outcome_dim(2);
    r.omega_dim(1);
    r.task_config("five_link {}");
    for (int i = 0; i < n; ++i) {
      const std::uint64_t id = first + static_cast<std::uint64_t>(i);
      r.episode_ids().push_back(id);
      r.outcomes().push_back(0.5 * static_cast<double>(id));
      r.outcomes().push_back(-1.0);
      r.seeds().push_back(1000 + id);
      r.omegas().push_back(3.0 + static_cast<double>(id));
      dds::DisplayTrajectory t;
      t.frame_count(1);
      t.joint_count(1);
      t.duration(0.5);
      t.joint_angles({0.25});
      t.end_effector({1.0, 2.0});
      r.trajectories().push_back(t);
    }
    return r;
  }
  static dds::ExpertRating rating(std::uint64_t query, double value) {
    dds::ExpertRating r;
    r.experiment_id("exp");
    r.query_id(query);
    r.rating(value);
    r.expert_id("anna");
    r.client_kind("web");
    return r;
  }

  std::string dir_;
  pb::ExperimentConfig config_;
};

TEST_F(JournalTest, WithoutADirectoryNothingIsDurable) {
  RewardJournal j("", "exp", config_);
  EXPECT_FALSE(j.durable());
  EXPECT_TRUE(j.file().empty());
  j.recordRequest(request(0, 0, 2));
  EXPECT_TRUE(j.storedRequests().empty());
  const RewardJournal::Slot a = j.openQuery(0, 1);
  const RewardJournal::Slot b = j.openQuery(0, 0);
  EXPECT_EQ(a.query_id, 1u);
  EXPECT_EQ(b.query_id, 2u);
  j.recordRating(a, rating(a.query_id, 40.0));
  ASSERT_NE(j.ratingOf(a.query_id), nullptr);  // kept in memory for the acknowledgements
  EXPECT_EQ(j.ratingOf(a.query_id)->rating, 40.0);
  EXPECT_EQ(j.ratingOf(b.query_id), nullptr);
}

TEST_F(JournalTest, RequestsAndRepliesAreFoundAgainAfterReopening) {
  {
    RewardJournal j(dir_, "exp", config_);
    EXPECT_TRUE(j.durable());
    EXPECT_EQ(j.file(), store::storeFile(dir_));
    j.recordRequest(request(0, 0, 2));
    j.recordRequest(request(1, 2, 1));
    dds::RewardReply reply;
    reply.experiment_id("exp");
    reply.iteration(0);
    reply.mean({1.5, 2.5});
    reply.queries(1);
    j.recordReply(reply);
  }
  RewardJournal j(dir_, "exp", config_);
  const std::vector<dds::RewardRequest> stored = j.storedRequests();
  ASSERT_EQ(stored.size(), 2u);
  const dds::RewardRequest want = request(1, 2, 1);
  EXPECT_EQ(stored[0].iteration(), 0u);
  EXPECT_EQ(stored[0].episode_ids(), request(0, 0, 2).episode_ids());
  EXPECT_EQ(stored[1].iteration(), 1u);
  EXPECT_EQ(stored[1].experiment_id(), "exp");
  EXPECT_EQ(stored[1].episode_ids(), want.episode_ids());
  EXPECT_EQ(stored[1].outcomes(), want.outcomes());
  EXPECT_EQ(stored[1].seeds(), want.seeds());
  EXPECT_EQ(stored[1].omegas(), want.omegas());
  EXPECT_EQ(stored[1].outcome_dim(), 2u);
  EXPECT_EQ(stored[1].task_config(), "five_link {}");
  ASSERT_EQ(stored[1].trajectories().size(), 1u);
  EXPECT_EQ(stored[1].trajectories()[0].end_effector(), (std::vector<double>{1.0, 2.0}));
  ASSERT_TRUE(j.storedReply(0));
  EXPECT_EQ(j.storedReply(0)->mean_size(), 2);
  EXPECT_EQ(j.storedReply(0)->mean(1), 2.5);
  EXPECT_FALSE(j.storedReply(1));
}

TEST_F(JournalTest, TheReplayAnswersTheQuestionsInTheOrderAskedThenAsksTheRest) {
  std::uint64_t q1 = 0, q2 = 0, q3 = 0;
  {
    RewardJournal j(dir_, "exp", config_);
    j.recordRequest(request(0, 0, 3));
    const RewardJournal::Slot a = j.openQuery(0, 2);
    j.recordRating(a, rating(a.query_id, 70.0));
    const RewardJournal::Slot b = j.openQuery(0, 0);
    dds::ExpertRating cant = rating(b.query_id, std::nan(""));
    cant.cant_judge(true);
    j.recordRating(b, cant);
    const RewardJournal::Slot c = j.openQuery(0, 1);  // asked, never answered (the crash)
    q1 = a.query_id;
    q2 = b.query_id;
    q3 = c.query_id;
    EXPECT_TRUE(q1 < q2 && q2 < q3);
  }
  RewardJournal j(dir_, "exp", config_);
  EXPECT_EQ(j.ratings(), 2u);
  const RewardJournal::Slot a = j.openQuery(0, 2);
  EXPECT_EQ(a.query_id, q1);
  ASSERT_TRUE(a.rating.has_value()) << "a stored rating was asked for again";
  EXPECT_EQ(*a.rating, 70.0);
  const RewardJournal::Slot b = j.openQuery(0, 0);
  EXPECT_EQ(b.query_id, q2);
  ASSERT_TRUE(b.rating.has_value()) << "a stored \"can't judge\" was asked for again";
  EXPECT_TRUE(std::isnan(*b.rating));
  const RewardJournal::Slot c = j.openQuery(0, 1);
  EXPECT_EQ(c.query_id, q3) << "the unanswered query must keep its id";
  EXPECT_FALSE(c.rating.has_value());
  // Past the stored questions: a new query, with an id above every stored one.
  const RewardJournal::Slot d = j.openQuery(0, 2);
  EXPECT_GT(d.query_id, q3);
  EXPECT_FALSE(d.rating.has_value());
  ASSERT_NE(j.ratingOf(q1), nullptr);
  EXPECT_EQ(j.ratingOf(q1)->expert_id, "anna");
  EXPECT_EQ(j.ratingOf(q1)->episode_id, 2u);
  EXPECT_EQ(j.ratingOf(q3), nullptr);
}

TEST_F(JournalTest, QueryIdsAreNeverReusedAcrossRestarts) {
  std::uint64_t last = 0;
  {
    RewardJournal j(dir_, "exp", config_);
    j.recordRequest(request(0, 0, 2));
    j.openQuery(0, 0);
    last = j.openQuery(0, 1).query_id;
  }
  {
    RewardJournal j(dir_, "exp", config_);
    // Iteration 1 was never asked about: its query is new, after the stored ones.
    const RewardJournal::Slot s = j.openQuery(1, 5);
    EXPECT_EQ(s.query_id, last + 1);
    last = s.query_id;
  }
  RewardJournal j(dir_, "exp", config_);
  const RewardJournal::Slot again = j.openQuery(1, 5);
  EXPECT_EQ(again.query_id, last) << "the query of the second run was not stored";
  EXPECT_EQ(j.openQuery(1, 6).query_id, last + 1);
}

TEST_F(JournalTest, AReplayThatDisagreesWithTheStoreIsRefused) {
  {
    RewardJournal j(dir_, "exp", config_);
    j.openQuery(0, 4);
  }
  RewardJournal j(dir_, "exp", config_);
  try {
    j.openQuery(0, 5);
    FAIL() << "the replay asked about episode 5 where the store asked about 4";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("disagree"), std::string::npos) << e.what();
  }
}

TEST_F(JournalTest, AnotherExperimentsOrConfigurationsStoreIsRefused) {
  { RewardJournal j(dir_, "exp", config_); }
  EXPECT_THROW(RewardJournal(dir_, "other-exp", config_), store::StoreError);
  pb::ExperimentConfig other = config_;
  other.set_seed(8);
  try {
    RewardJournal j(dir_, "exp", other);
    FAIL() << "a store written with seed 7 was resumed with seed 8";
  } catch (const store::StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("another configuration"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(RewardJournal(dir_, "exp", config_));
}

TEST_F(JournalTest, AmendmentsAreVersionsOfTheRatingAndSurviveReopening) {
  std::uint64_t q = 0;
  {
    RewardJournal j(dir_, "exp", config_);
    const RewardJournal::Slot s = j.openQuery(0, 3);
    q = s.query_id;
    j.recordRating(s, rating(q, 10.0));
    const store::StoredRating& a = j.recordAmendment(rating(q, 20.0), store::kAmendmentKind, 2);
    EXPECT_EQ(a.amends_rating_id, j.versionsOf(q).front().rating_id);
    EXPECT_EQ(j.versionOf(q), 2u);
    EXPECT_EQ(j.episodeOf(q), 3u);
  }
  RewardJournal j(dir_, "exp", config_);
  EXPECT_EQ(j.versionOf(q), 2u);
  ASSERT_EQ(j.storedAmendments().size(), 1u);
  EXPECT_EQ(j.storedAmendments()[0].rating, 20.0);
  EXPECT_EQ(j.storedAmendments()[0].applies_from_iteration, 2u);
  ASSERT_NE(j.ratingOf(q), nullptr);
  EXPECT_EQ(j.ratingOf(q)->rating, 10.0);  // the rating event; the amendment is its own event
}

}  // namespace
}  // namespace arl
