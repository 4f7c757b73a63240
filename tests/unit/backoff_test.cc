// Backoff (services/common/backoff.h): the waits between participant replacements double from
// the --replace-after value up to 16 times it, and start again from it once the peer is found.
#include "services/common/backoff.h"

#include <vector>

#include <gtest/gtest.h>

namespace arl {
namespace {

using namespace std::chrono_literals;

TEST(BackoffTest, DoublesUpToSixteenTimesTheFirstWaitAndResets) {
  Backoff b(10000ms);
  std::vector<long> waits;
  for (int k = 0; k < 7; ++k) {
    waits.push_back(static_cast<long>(b.wait().count()));
    b.lengthen();
  }
  EXPECT_EQ(waits, (std::vector<long>{10000, 20000, 40000, 80000, 160000, 160000, 160000}));
  b.reset();
  EXPECT_EQ(b.wait(), 10000ms);
}

TEST(BackoffTest, AnotherLimit) {
  Backoff b(500ms, 4);
  b.lengthen();
  b.lengthen();
  b.lengthen();
  EXPECT_EQ(b.wait(), 2000ms);
}

}  // namespace
}  // namespace arl
