// RepeatedLine (services/common/repeated_line.h): a repeated log line is printed once, then once
// per interval with the count and the span of the repeats it stood for.
#include "services/common/repeated_line.h"

#include <gtest/gtest.h>

namespace arl {
namespace {

using namespace std::chrono_literals;

TEST(RepeatedLineTest, PrintsTheFirstThenOncePerIntervalWithTheCount) {
  RepeatedLine line(60s);
  const auto t0 = RepeatedLine::Clock::time_point() + 1000s;
  ASSERT_EQ(line.occur(t0), std::optional<std::string>(""));
  // Every 15 s for six minutes: counted, printed once a minute.
  int printed = 0;
  std::optional<std::string> last;
  for (int k = 1; k <= 24; ++k) {
    if (auto s = line.occur(t0 + k * 15s)) {
      ++printed;
      last = s;
    }
  }
  EXPECT_EQ(printed, 6);
  EXPECT_EQ(last, std::optional<std::string>(" (4 times in 60 s)"));
}

TEST(RepeatedLineTest, SaysTheSpanInMinutesAndHours) {
  RepeatedLine line(6min);
  const auto t0 = RepeatedLine::Clock::time_point() + 1000s;
  line.occur(t0);
  for (int k = 1; k < 24; ++k) EXPECT_FALSE(line.occur(t0 + k * 15s));
  EXPECT_EQ(line.occur(t0 + 6min), std::optional<std::string>(" (24 times in 6 min)"));
  EXPECT_EQ(line.occur(t0 + 6min + 3h), std::optional<std::string>(" (1 time in 3 h)"));
}

TEST(RepeatedLineTest, ResetPrintsTheNextAtOnce) {
  RepeatedLine line(60s);
  const auto t0 = RepeatedLine::Clock::time_point() + 1000s;
  line.occur(t0);
  EXPECT_FALSE(line.occur(t0 + 1s));
  line.reset();
  EXPECT_EQ(line.occur(t0 + 2s), std::optional<std::string>(""));
}

}  // namespace
}  // namespace arl
