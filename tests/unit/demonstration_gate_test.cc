// DemonstrationGate: what one expert may cost in demonstrations (one outstanding, N a minute,
// a total cap), with made-up times.
#include "services/policy_search/service/demonstration_gate.h"

#include <gtest/gtest.h>

namespace arl {
namespace {

using namespace std::chrono_literals;
using Clock = DemonstrationGate::Clock;

TEST(DemonstrationGateTest, OneOutstandingPerExpert) {
  DemonstrationGate g({6, 1, 4});
  const auto t = Clock::time_point{} + 1h;
  EXPECT_EQ(g.admit("anna", t), "");
  EXPECT_NE(g.admit("anna", t + 1s).find("still running"), std::string::npos);
  EXPECT_EQ(g.admit("ben", t + 1s), "");  // another expert is not held up
  g.finished("anna");
  EXPECT_EQ(g.admit("anna", t + 2s), "");
  EXPECT_EQ(g.outstanding(), 2);
}

TEST(DemonstrationGateTest, AtMostNPerMinuteThenAgain) {
  DemonstrationGate g({2, 1, 4});
  const auto t = Clock::time_point{} + 1h;
  EXPECT_EQ(g.admit("anna", t), "");
  g.finished("anna");
  EXPECT_EQ(g.admit("anna", t + 10s), "");
  g.finished("anna");
  const std::string why = g.admit("anna", t + 20s);
  EXPECT_NE(why.find("at most 2 demonstrations per minute"), std::string::npos) << why;
  EXPECT_NE(why.find("the next in 41 s"), std::string::npos) << why;
  EXPECT_EQ(g.admit("anna", t + 60s), "");  // the first one left the window
}

TEST(DemonstrationGateTest, TotalCapOverExperts) {
  DemonstrationGate g({6, 1, 2});
  const auto t = Clock::time_point{} + 1h;
  EXPECT_EQ(g.admit("a", t), "");
  EXPECT_EQ(g.admit("b", t), "");
  EXPECT_NE(g.admit("c", t).find("busy"), std::string::npos);
  g.finished("a");
  EXPECT_EQ(g.admit("c", t), "");
}

TEST(DemonstrationGateTest, OffAndUnknownFinishes) {
  DemonstrationGate off({0, 1, 4});
  EXPECT_NE(off.admit("a", Clock::now()).find("turned off"), std::string::npos);
  DemonstrationGate g({6, 1, 4});
  g.finished("nobody");  // a stray answer changes nothing
  EXPECT_EQ(g.outstanding(), 0);
}

}  // namespace
}  // namespace arl
