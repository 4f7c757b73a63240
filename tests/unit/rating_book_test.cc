// Tests the reward service's rating book: verdicts (the first accepted rating wins, a late one is
// told who rated it), "can't judge", and the provenance kept with each accepted rating.
#include "services/reward_model/service/rating_book.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace arl {
namespace {

RatingSubmission rating(std::uint64_t query, const std::string& expert, double value) {
  RatingSubmission s;
  s.query_id = query;
  s.expert_id = expert;
  s.rating = value;
  s.client_kind = "web";
  s.expert_seconds = 4.5;
  return s;
}

TEST(RatingBookTest, FirstAcceptedRatingWinsAndALateOneIsToldWho) {
  RatingBook book(0, 100);
  book.open(7, 42);
  EXPECT_EQ(book.submit(rating(7, "alice", 60)).outcome, RatingOutcome::kAccepted);
  const RatingDecision late = book.submit(rating(7, "bob", 10));
  EXPECT_EQ(late.outcome, RatingOutcome::kAlreadyRated);
  EXPECT_EQ(late.rated_by, "alice");
  EXPECT_NE(late.reason.find("'alice'"), std::string::npos) << late.reason;
  ASSERT_NE(book.ofEpisode(42), nullptr);
  EXPECT_EQ(book.ofEpisode(42)->rating, 60);  // bob's did not replace it
  EXPECT_EQ(book.ofEpisode(42)->expert_id, "alice");
  EXPECT_EQ(book.ofEpisode(42)->client_kind, "web");
  EXPECT_EQ(book.ofEpisode(42)->expert_seconds, 4.5);
  EXPECT_FALSE(book.isOpen(7));
}

TEST(RatingBookTest, RefusesWhatIsNotARatingOfAnOpenQuery) {
  RatingBook book(0, 100);
  EXPECT_EQ(book.submit(rating(1, "a", 5)).outcome, RatingOutcome::kUnknownQuery);
  book.open(1, 9);
  EXPECT_EQ(book.submit(rating(1, "a", std::nan(""))).outcome, RatingOutcome::kNotFinite);
  EXPECT_EQ(book.submit(rating(1, "a", std::numeric_limits<double>::infinity())).outcome,
            RatingOutcome::kNotFinite);
  const RatingDecision out = book.submit(rating(1, "a", 100.5));
  EXPECT_EQ(out.outcome, RatingOutcome::kOutOfRange);
  EXPECT_NE(out.reason.find("outside [0, 100]"), std::string::npos) << out.reason;
  EXPECT_TRUE(book.isOpen(1));  // still waiting for a good one
  EXPECT_EQ(book.size(), 0u);
  EXPECT_EQ(book.submit(rating(1, "a", 100)).outcome, RatingOutcome::kAccepted);  // bounds kept
}

TEST(RatingBookTest, CantJudgeIsAnAnswerWithoutARating) {
  RatingBook book(0, 100);
  book.open(3, 30);
  RatingSubmission s = rating(3, "alice", 1e9);  // the value is ignored
  s.cant_judge = true;
  const RatingDecision d = book.submit(s);
  EXPECT_EQ(d.outcome, RatingOutcome::kAccepted);
  EXPECT_NE(d.reason.find("will not be asked again"), std::string::npos) << d.reason;
  ASSERT_NE(book.ofQuery(3), nullptr);
  EXPECT_TRUE(book.ofQuery(3)->cant_judge);
  EXPECT_TRUE(std::isnan(book.ofQuery(3)->rating));
}

TEST(RatingBookTest, CantJudgeIsRefusedWhereEveryRolloutNeedsARating) {
  RatingBook vanilla(0, 100, /*allow_cant_judge=*/false);
  vanilla.open(3, 30);
  RatingSubmission s = rating(3, "alice", 50);
  s.cant_judge = true;
  EXPECT_EQ(vanilla.submit(s).outcome, RatingOutcome::kNotAllowed);
  EXPECT_TRUE(vanilla.isOpen(3));
}

TEST(RatingBookTest, AClockGoneWrongIsNotRecorded) {
  RatingBook book(0, 100);
  book.open(1, 1);
  RatingSubmission s = rating(1, "a", 5);
  s.expert_seconds = -3;
  book.submit(s);
  EXPECT_EQ(book.ofQuery(1)->expert_seconds, 0.0);
}

TEST(RatingBookTest, RejectsAnEmptyScale) {
  EXPECT_THROW(RatingBook(5, 5), std::invalid_argument);
}

}  // namespace
}  // namespace arl
