// Guards arl-reward's per-sender budget for refused ratings (sender_budget.h): a token bucket per
// sender that starts full (`burst` refusals at once), refills at `per_second` up to `burst`, never
// lends one sender's tokens to another, and counts what it drops until takeDropped() reads it.
#include "services/reward_model/service/sender_budget.h"

#include <chrono>
#include <string>

#include <gtest/gtest.h>

namespace arl {
namespace {

using namespace std::chrono_literals;
using Clock = SenderBudget::Clock;

// How many of `n` calls at `now` pass.
int allowed(SenderBudget& b, const std::string& sender, Clock::time_point now, int n) {
  int ok = 0;
  for (int i = 0; i < n; ++i) ok += b.allow(sender, now) ? 1 : 0;
  return ok;
}

TEST(SenderBudgetTest, ANewSenderHasExactlyItsBurst) {
  SenderBudget b(/*per_second=*/1.0, /*burst=*/3.0);
  const auto t0 = Clock::time_point{} + 1000s;
  EXPECT_EQ(allowed(b, "w", t0, 10), 3);
  EXPECT_EQ(b.takeDropped(), 7u);
}

TEST(SenderBudgetTest, RefillsAtTheRateInWholeTokens) {
  SenderBudget b(/*per_second=*/2.0, /*burst=*/1.0);
  const auto t0 = Clock::time_point{} + 1000s;
  EXPECT_TRUE(b.allow("w", t0));
  EXPECT_FALSE(b.allow("w", t0));
  EXPECT_FALSE(b.allow("w", t0 + 250ms)) << "half a token is no token";
  EXPECT_TRUE(b.allow("w", t0 + 500ms)) << "2 per second: one after 0.5 s";
  EXPECT_FALSE(b.allow("w", t0 + 500ms));
  // The refill counts from the last call: 0.25 s after it is half a token again.
  EXPECT_FALSE(b.allow("w", t0 + 750ms));
  EXPECT_TRUE(b.allow("w", t0 + 1000ms));
}

TEST(SenderBudgetTest, TheRefillStopsAtTheBurst) {
  SenderBudget b(/*per_second=*/10.0, /*burst=*/2.0);
  const auto t0 = Clock::time_point{} + 1000s;
  EXPECT_EQ(allowed(b, "w", t0, 2), 2);
  // An hour of silence earns the burst back, not 36 000 tokens.
  EXPECT_EQ(allowed(b, "w", t0 + 3600s, 10), 2);
}

TEST(SenderBudgetTest, EachSenderHasItsOwnBucket) {
  SenderBudget b(/*per_second=*/0.0, /*burst=*/2.0);
  const auto t0 = Clock::time_point{} + 1000s;
  EXPECT_EQ(allowed(b, "flood", t0, 50), 2);
  EXPECT_EQ(allowed(b, "anna", t0, 1), 1) << "a flood from one writer silenced another";
  EXPECT_EQ(allowed(b, "ben", t0, 3), 2);
  EXPECT_EQ(b.takeDropped(), 48u + 1u);
}

TEST(SenderBudgetTest, TakeDroppedCountsSinceTheLastCall) {
  SenderBudget b(/*per_second=*/0.0, /*burst=*/1.0);
  const auto t0 = Clock::time_point{} + 1000s;
  EXPECT_EQ(b.takeDropped(), 0u);
  allowed(b, "w", t0, 4);
  EXPECT_EQ(b.takeDropped(), 3u);
  EXPECT_EQ(b.takeDropped(), 0u);
  allowed(b, "w", t0, 2);
  EXPECT_EQ(b.takeDropped(), 2u);
}

}  // namespace
}  // namespace arl
