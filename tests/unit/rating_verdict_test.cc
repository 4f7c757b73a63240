// Guards arl-reward's verdict on a rating (rating_verdict.h), the cases message_checks_test.cc
// leaves open: each end of the scale on its own (a bound dropped or made strict), infinities, a
// duplicate "can't judge", a late rating of a query answered by someone else (named), a rating of
// a query that is not the pending one, and the order of the rules (a late rating is "already
// rated", not "unknown", even when nothing is pending).
#include "services/reward_model/service/rating_verdict.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "tests/unit/rating_samples.h"

namespace arl {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

using test::rating;

// Query `query` pending on the scale [-5, 10] (a scale whose ends are not symmetric).
RatingContext pendingOn(std::uint64_t query) {
  RatingContext c;
  c.scale_min = -5.0;
  c.scale_max = 10.0;
  c.pending = query;
  return c;
}

TEST(RatingVerdictScaleTest, EachEndOfTheScaleIsABoundOfItsOwn) {
  EXPECT_EQ(judgeRating(rating(1, -5.0), pendingOn(1)).action, RatingAction::kStore);
  EXPECT_EQ(judgeRating(rating(1, 10.0), pendingOn(1)).action, RatingAction::kStore);
  EXPECT_EQ(judgeRating(rating(1, -2.0), pendingOn(1)).action, RatingAction::kStore);
  const RatingJudgement low = judgeRating(rating(1, -5.5), pendingOn(1));
  EXPECT_EQ(low.verdict, arl::dds::RATING_OUT_OF_RANGE);
  EXPECT_EQ(low.action, RatingAction::kRefuse);
  EXPECT_EQ(low.reason, "rating -5.5 outside [-5, 10]");
  const RatingJudgement high = judgeRating(rating(1, 10.5), pendingOn(1));
  EXPECT_EQ(high.verdict, arl::dds::RATING_OUT_OF_RANGE);
  EXPECT_EQ(high.action, RatingAction::kRefuse);
}

TEST(RatingVerdictScaleTest, InfinitiesAreNotFiniteNotOutOfRange) {
  for (const double v : {kInf, -kInf, kNaN}) {
    const RatingJudgement j = judgeRating(rating(1, v), pendingOn(1));
    EXPECT_EQ(j.verdict, arl::dds::RATING_NOT_FINITE) << v;
    EXPECT_EQ(j.action, RatingAction::kRefuse) << v;
    EXPECT_EQ(j.reason, "the rating is not a finite number") << v;
  }
}

TEST(RatingVerdictDuplicateTest, TheSameCantJudgeAgainIsAlreadyStored) {
  RatingContext c;  // answered: nothing pending any more
  c.scale_min = -5.0;
  c.scale_max = 10.0;
  c.already_rated = true;
  c.kept = RatingContext::Kept{"anna", kNaN};
  c.rated_by = "anna";
  auto again = rating(4, kNaN);
  again.cant_judge(true);
  const RatingJudgement j = judgeRating(again, c);
  EXPECT_EQ(j.verdict, arl::dds::RATING_ACCEPTED);
  EXPECT_EQ(j.action, RatingAction::kAlreadyStored);
  EXPECT_EQ(j.reason, "query 4: this rating is already stored");
  // A value where "can't judge" is kept is another answer: already rated.
  EXPECT_EQ(judgeRating(rating(4, 3.0), c).verdict, arl::dds::RATING_ALREADY_RATED);
  // Someone else's "can't judge" of the same query is not hers.
  auto bens = again;
  bens.expert_id("ben");
  EXPECT_EQ(judgeRating(bens, c).verdict, arl::dds::RATING_ALREADY_RATED);
}

TEST(RatingVerdictLateTest, ALateRatingIsAlreadyRatedEvenWithNothingPending) {
  RatingContext c;
  c.scale_min = -5.0;
  c.scale_max = 10.0;
  c.already_rated = true;
  c.rated_by = "ben";
  c.kept = RatingContext::Kept{"ben", 7.0};
  const RatingJudgement late = judgeRating(rating(3, 7.0, "anna"), c);
  EXPECT_EQ(late.verdict, arl::dds::RATING_ALREADY_RATED);
  EXPECT_EQ(late.action, RatingAction::kRefuse);
  EXPECT_EQ(late.reason, "query 3 was already rated by ben");
  c.rated_by.clear();  // who rated it is not known (a rating from a previous run)
  EXPECT_EQ(judgeRating(rating(3, 1.0), c).reason, "query 3 was already rated");
}

TEST(RatingVerdictUnknownTest, OnlyThePendingQueryIsRated) {
  const RatingJudgement other = judgeRating(rating(8, 1.0), pendingOn(9));
  EXPECT_EQ(other.verdict, arl::dds::RATING_UNKNOWN_QUERY);
  EXPECT_EQ(other.action, RatingAction::kRefuse);
  EXPECT_EQ(other.reason, "query 8 is not pending");
  // An unknown query is refused as unknown, whatever the value (the scale is not consulted).
  EXPECT_EQ(judgeRating(rating(8, 99.0), pendingOn(9)).verdict, arl::dds::RATING_UNKNOWN_QUERY);
  // A query id of 0 when nothing is pending (a default-constructed rating) is unknown too.
  EXPECT_EQ(judgeRating(rating(0, 1.0), RatingContext{}).verdict, arl::dds::RATING_UNKNOWN_QUERY);
}

TEST(RatingVerdictCantJudgeTest, CantJudgeIgnoresTheValueUnlessVanilla) {
  auto r = rating(2, 1e9);  // out of scale, but "can't judge" carries no value
  r.cant_judge(true);
  EXPECT_EQ(judgeRating(r, pendingOn(2)).action, RatingAction::kStore);
  RatingContext vanilla = pendingOn(2);
  vanilla.vanilla = true;
  const RatingJudgement refused = judgeRating(r, vanilla);
  EXPECT_EQ(refused.verdict, arl::dds::RATING_NOT_ALLOWED);
  EXPECT_EQ(refused.action, RatingAction::kRefuse);
  // Vanilla RL takes an ordinary rating as usual.
  EXPECT_EQ(judgeRating(rating(2, 1.0), vanilla).action, RatingAction::kStore);
}

}  // namespace
}  // namespace arl
