// The checks every service runs on an incoming DDS message (services/common/message_checks.h)
// and arl-reward's verdict on a rating (rating_verdict.h), one rule per test.
#include "services/common/message_checks.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "tests/unit/rating_samples.h"

#include "services/reward_model/service/rating_verdict.h"

namespace arl {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

arl::dds::RewardRequest request(std::size_t n, std::uint32_t d, std::uint32_t w) {
  arl::dds::RewardRequest r;
  r.iteration(4);
  r.outcome_dim(d);
  r.omega_dim(w);
  for (std::size_t i = 0; i < n; ++i) {
    r.episode_ids().push_back(10 + i);
    r.seeds().push_back(i);
    r.trajectories().emplace_back();
    for (std::uint32_t k = 0; k < d; ++k) r.outcomes().push_back(1.0);
    for (std::uint32_t k = 0; k < w; ++k) r.omegas().push_back(0.0);
  }
  return r;
}

std::string thrown(const arl::dds::RewardRequest& r, int dim) {
  try {
    checkRewardRequest(r, dim);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MessageChecksTest, RewardRequest) {
  EXPECT_EQ(thrown(request(3, 2, 5), 2), "");
  EXPECT_NE(thrown(request(3, 2, 5), 1).find("sizes disagree: outcome_dim is 2, the task's 1"),
            std::string::npos);
  auto r = request(3, 2, 5);
  r.seeds().pop_back();
  EXPECT_NE(thrown(r, 2).find("disagree"), std::string::npos);
  r = request(3, 2, 5);
  r.omegas().push_back(0.0);
  EXPECT_NE(thrown(r, 2).find("disagree"), std::string::npos);
  r = request(3, 2, 5);
  r.outcomes()[5] = kNaN;
  EXPECT_NE(thrown(r, 2).find("episode 12 has a non-finite outcome"), std::string::npos);
  r = request(0, 1, 0);
  r.episode_ids().resize(kMaxEpisodesPerRequest + 1);
  EXPECT_NE(thrown(r, 1).find("at most 100000"), std::string::npos);
}

TEST(MessageChecksTest, RolloutResult) {
  arl::dds::RolloutResult r;
  r.worker_id("w1");
  r.episode_id(7);
  r.outcome({1.0, 2.0});
  EXPECT_EQ(rolloutResultProblem(r, 2), "");
  EXPECT_EQ(rolloutResultProblem(r, 3),
            "worker w1 returned for episode 7 2 outcome values (the task has 3)");
  r.outcome({1.0, INFINITY});
  EXPECT_EQ(rolloutResultProblem(r, 2), "worker w1 returned for episode 7 a non-finite outcome");
  r.error("the robot refused");  // an error report carries no outcome
  EXPECT_EQ(rolloutResultProblem(r, 2), "");
}

TEST(MessageChecksTest, WorkerStatus) {
  arl::dds::WorkerStatus s;
  EXPECT_EQ(workerStatusProblem(s), "worker_id is empty");
  s.worker_id(std::string(300, 'w'));
  EXPECT_EQ(workerStatusProblem(s), "worker_id has 300 characters (at most 256)");
  s.worker_id(std::string("w1\0", 3));
  EXPECT_EQ(workerStatusProblem(s), "worker_id contains a NUL character");
  s.worker_id("w1");
  EXPECT_EQ(workerStatusProblem(s), "");
  s.tasks().resize(1001);
  EXPECT_NE(workerStatusProblem(s).find("1001 tasks"), std::string::npos);
}

TEST(MessageChecksTest, DemonstrationRequest) {
  arl::dds::DemonstrationRequest r;
  EXPECT_EQ(demonstrationRequestProblem(r), "expert_id is empty");
  r.expert_id(std::string(257, 'e'));
  EXPECT_EQ(demonstrationRequestProblem(r), "expert_id has 257 characters (at most 256)");
  r.expert_id("dana");
  EXPECT_EQ(demonstrationRequestProblem(r), "");
  // The answer would be addressed to "dana" (found by fuzz/dds_messages_fuzz.cc).
  r.expert_id(std::string("dana\0x", 6));
  EXPECT_EQ(demonstrationRequestProblem(r), "expert_id contains a NUL character");
}

TEST(MessageChecksTest, RewardReply) {
  arl::dds::RewardReply r;
  r.mean({1.0, 2.0});
  r.stddev({0.5, 0.0});
  EXPECT_EQ(rewardReplyProblem(r, 2), "");
  EXPECT_EQ(rewardReplyProblem(r, 3), "reward model replied with 2 rewards for 3 episodes");
  r.stddev({});  // vanilla RL may send none
  EXPECT_EQ(rewardReplyProblem(r, 2), "");
  r.stddev({0.5});
  EXPECT_NE(rewardReplyProblem(r, 2).find("1 standard deviations"), std::string::npos);
  r.stddev({0.5, -1.0});
  EXPECT_NE(rewardReplyProblem(r, 2).find("negative"), std::string::npos);
  r.stddev({});
  r.mean({1.0, kNaN});
  EXPECT_EQ(rewardReplyProblem(r, 2), "reward model replied with a non-finite reward");
  r.error("no expert");
  EXPECT_EQ(rewardReplyProblem(r, 2), "reward model: no expert");
}

TEST(MessageChecksTest, RewardQuery) {
  arl::dds::RewardQuery q;
  q.query_id(3);
  q.scale_min(0.0);
  q.scale_max(1000.0);
  q.outcome({0.1});
  EXPECT_EQ(rewardQueryProblem(q), "");
  q.scale_max(0.0);
  EXPECT_NE(rewardQueryProblem(q).find("query 3: the rating scale"), std::string::npos);
  q.scale_min(-1e308);
  q.scale_max(1e308);  // both finite, the width is not: the bar could not be drawn
  EXPECT_NE(rewardQueryProblem(q).find("rating scale"), std::string::npos);
  q.scale_min(0.0);
  q.scale_max(1.0);
  q.outcome({kNaN});
  EXPECT_NE(rewardQueryProblem(q).find("outcome"), std::string::npos);
  q.outcome({});
  EXPECT_NE(rewardQueryProblem(q).find("outcome"), std::string::npos);
}

// --- arl-reward's verdict on a rating ----------------------------------------------------------

using test::rating;

RatingContext pendingOn(std::uint64_t query) {
  RatingContext c;
  c.scale_min = 0.0;
  c.scale_max = 1000.0;
  c.pending = query;
  return c;
}

TEST(RatingVerdictTest, StoresOnlyAFiniteRatingOnTheScaleOfThePendingQuery) {
  const RatingJudgement ok = judgeRating(rating(5, 700.0), pendingOn(5));
  EXPECT_EQ(ok.verdict, arl::dds::RATING_ACCEPTED);
  EXPECT_EQ(ok.action, RatingAction::kStore);
  EXPECT_EQ(judgeRating(rating(5, 700.0), pendingOn(6)).verdict, arl::dds::RATING_UNKNOWN_QUERY);
  EXPECT_EQ(judgeRating(rating(5, 700.0), RatingContext{}).verdict, arl::dds::RATING_UNKNOWN_QUERY);
  EXPECT_EQ(judgeRating(rating(5, kNaN), pendingOn(5)).verdict, arl::dds::RATING_NOT_FINITE);
  const RatingJudgement off = judgeRating(rating(5, 1000.5), pendingOn(5));
  EXPECT_EQ(off.verdict, arl::dds::RATING_OUT_OF_RANGE);
  EXPECT_EQ(off.reason, "rating 1000.5 outside [0, 1000]");
  EXPECT_EQ(off.action, RatingAction::kRefuse);
  EXPECT_EQ(judgeRating(rating(5, 0.0), pendingOn(5)).action, RatingAction::kStore);  // bounds
  EXPECT_EQ(judgeRating(rating(5, 1000.0), pendingOn(5)).action, RatingAction::kStore);
}

TEST(RatingVerdictTest, CantJudgeIsStoredExceptUnderVanillaRl) {
  auto r = rating(5, kNaN);
  r.cant_judge(true);
  EXPECT_EQ(judgeRating(r, pendingOn(5)).action, RatingAction::kStore);
  RatingContext vanilla = pendingOn(5);
  vanilla.vanilla = true;
  EXPECT_EQ(judgeRating(r, vanilla).verdict, arl::dds::RATING_NOT_ALLOWED);
}

TEST(RatingVerdictTest, TheSameRatingAgainIsAcknowledgedNotStoredTwice) {
  RatingContext c = pendingOn(9);
  c.already_rated = true;
  c.kept = RatingContext::Kept{"anna", 700.0};
  c.rated_by = "anna";
  const RatingJudgement again = judgeRating(rating(5, 700.0), c);
  EXPECT_EQ(again.verdict, arl::dds::RATING_ACCEPTED);
  EXPECT_EQ(again.action, RatingAction::kAlreadyStored);
  // Another value, or another expert: already rated.
  EXPECT_EQ(judgeRating(rating(5, 650.0), c).verdict, arl::dds::RATING_ALREADY_RATED);
  const RatingJudgement other = judgeRating(rating(5, 700.0, "ben"), c);
  EXPECT_EQ(other.verdict, arl::dds::RATING_ALREADY_RATED);
  EXPECT_EQ(other.reason, "query 5 was already rated by anna");
}

TEST(RatingVerdictTest, AnOversizedExpertIdIsAProblemOfForm) {
  EXPECT_EQ(ratingFormProblem(rating(1, 1.0)), "");
  EXPECT_EQ(ratingFormProblem(rating(1, 1.0, std::string(200000, 'x'))),
            "expert_id has 200000 characters (at most 256)");
  EXPECT_EQ(ratingFormProblem(rating(1, 1.0, std::string("anna\0x", 6))),
            "expert_id contains a NUL character");
}

}  // namespace
}  // namespace arl
