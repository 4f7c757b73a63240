// The reward-model service over real DDS: a real arl-reward process, and this test as the
// policy service and the expert. Checks request/reply correlation and idempotence, the
// RewardQuery lifecycle, and every RatingAck verdict.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"

extern char** environ;

namespace arl {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

class RewardServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = 100 + static_cast<int>(getpid() % 100);
    const std::string bin = ARL_BIN_DIR "/arl-reward";
    // Two warm-start ratings, so that the first request is certain to query the expert.
    std::vector<std::string> args = {bin,
                                     "--domain",
                                     std::to_string(domain_),
                                     "--experiment",
                                     "ack-test",
                                     "--set",
                                     "task { via_point {} } query { initial_ratings: 2 "
                                     "scale_min: -1000 scale_max: 2000 }"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ASSERT_EQ(posix_spawn(&pid_, bin.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  }
  void TearDown() override {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int status = 0;
      waitpid(pid_, &status, 0);
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
          << "arl-reward did not exit cleanly";
    }
  }

  int domain_ = 0;
  pid_t pid_ = -1;
};

template <class T>
std::vector<T> takeValid(dds::Reader<T>& r, std::chrono::milliseconds timeout,
                         std::size_t at_least = 1) {
  std::vector<T> out;
  const auto deadline = Clock::now() + timeout;
  while (out.size() < at_least && Clock::now() < deadline) {
    r.wait(50ms);
    for (auto& s : r.take()) {
      if (s.valid()) out.push_back(s.data);
    }
  }
  return out;
}

// The open queries among the next samples (a closed one is an answered query's last sample).
std::vector<arl::dds::RewardQuery> takeOpen(dds::Reader<arl::dds::RewardQuery>& r,
                                            std::chrono::milliseconds timeout) {
  std::vector<arl::dds::RewardQuery> open;
  for (auto& q : takeValid(r, timeout)) {
    if (!q.closed()) open.push_back(q);
  }
  return open;
}

arl::dds::RewardRequest request(std::uint32_t iteration, std::uint64_t request_id,
                                const std::vector<double>& distances) {
  arl::dds::RewardRequest r;
  r.experiment_id("ack-test");
  r.iteration(iteration);
  r.request_id(request_id);
  r.outcome_dim(1);
  r.omega_dim(20);
  r.task_config("via_point {}");
  for (std::size_t i = 0; i < distances.size(); ++i) {
    r.episode_ids().push_back(100 * iteration + i);
    r.outcomes().push_back(distances[i]);
    r.seeds().push_back(7 + i);
    r.omegas().insert(r.omegas().end(), 20, 0.0);
    arl::dds::DisplayTrajectory t;
    r.trajectories().push_back(t);
  }
  return r;
}

TEST_F(RewardServiceTest, AcknowledgesEveryVerdictAndRepliesIdempotently) {
  dds::Participant p(domain_, "reward-service-test");
  dds::Writer<arl::dds::RewardRequest> requests(p, topics::kRewardRequest, dds::TopicClass::kWork);
  dds::Reader<arl::dds::RewardReply> replies(p, topics::kRewardReply, dds::TopicClass::kWork);
  dds::Reader<arl::dds::RewardQuery> queries(p, topics::kRewardQuery, dds::TopicClass::kQuery);
  dds::Writer<arl::dds::ExpertRating> ratings(p, topics::kExpertRating, dds::TopicClass::kWork);
  dds::Reader<arl::dds::RatingAck> acks(p, topics::kRatingAck, dds::TopicClass::kWork);
  ASSERT_TRUE(requests.waitForReaders(1, 20s));
  ASSERT_TRUE(ratings.waitForReaders(1, 20s));
  ASSERT_TRUE(replies.waitForWriters(1, 20s));
  ASSERT_TRUE(acks.waitForWriters(1, 20s));

  ASSERT_TRUE(requests.write(request(0, 1, {0.5, 0.4, 0.3})));
  auto rate = [&](std::uint64_t query_id, double value) {
    arl::dds::ExpertRating r;
    r.experiment_id("ack-test");
    r.query_id(query_id);
    r.expert_id("test");
    r.rating(value);
    EXPECT_TRUE(ratings.write(r));
    const auto a = takeValid(acks, 10s);
    EXPECT_EQ(a.size(), 1u);
    return a.empty() ? arl::dds::RatingAck() : a.front();
  };

  const auto first = takeOpen(queries, 20s);
  ASSERT_EQ(first.size(), 1u);
  const std::uint64_t q1 = first.front().query_id();
  EXPECT_EQ(first.front().outcome().size(), 1u);
  EXPECT_EQ(first.front().omega().size(), 20u);

  EXPECT_EQ(rate(q1, std::numeric_limits<double>::quiet_NaN()).verdict(),
            arl::dds::RATING_NOT_FINITE);
  const arl::dds::RatingAck high = rate(q1, 5000.0);
  EXPECT_EQ(high.verdict(), arl::dds::RATING_OUT_OF_RANGE);
  EXPECT_NE(high.reason().find("outside"), std::string::npos) << high.reason();
  EXPECT_EQ(rate(q1 + 1000, 950.0).verdict(), arl::dds::RATING_UNKNOWN_QUERY);
  EXPECT_EQ(rate(q1, 950.0).verdict(), arl::dds::RATING_ACCEPTED);
  EXPECT_EQ(rate(q1, 960.0).verdict(), arl::dds::RATING_ALREADY_RATED);

  // The second warm-start query, then the reply (only after the query loop). (The answered q1's
  // closing sample is usually replaced by its dispose in this reader's KEEP_LAST 1 history: the
  // Cyclone DDS client test is the one that depends on it.)
  std::vector<arl::dds::RewardQuery> second;
  const auto deadline = Clock::now() + 20s;
  while (second.empty() && Clock::now() < deadline) {
    for (const auto& q : takeOpen(queries, 200ms)) {
      if (q.query_id() != q1) second.push_back(q);
    }
  }
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(rate(second.front().query_id(), 970.0).verdict(), arl::dds::RATING_ACCEPTED);
  // Answer any further query the loop makes.
  std::vector<arl::dds::RewardReply> reply;
  while (reply.empty() && Clock::now() < deadline + 20s) {
    for (const auto& q : takeOpen(queries, 100ms)) {
      if (q.query_id() != q1 && q.query_id() != second.front().query_id())
        rate(q.query_id(), 940.0);
    }
    reply = takeValid(replies, 100ms);
  }
  ASSERT_EQ(reply.size(), 1u);
  EXPECT_EQ(reply.front().iteration(), 0u);
  EXPECT_EQ(reply.front().request_id(), 1u);
  ASSERT_EQ(reply.front().mean().size(), 3u);
  const std::uint32_t ratings_after = reply.front().ratings();
  EXPECT_GE(ratings_after, 2u);

  // A retry of the same iteration: the same rewards, no new query.
  ASSERT_TRUE(requests.write(request(0, 2, {0.5, 0.4, 0.3})));
  const auto again = takeValid(replies, 10s);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again.front().request_id(), 2u);
  EXPECT_EQ(again.front().mean(), reply.front().mean());
  EXPECT_EQ(again.front().ratings(), ratings_after);
  EXPECT_TRUE(takeOpen(queries, 500ms).empty());

  // The same iteration for other episodes is not a retry: an error, and the stored reply kept.
  arl::dds::RewardRequest clash = request(0, 4, {0.2, 0.1, 0.3});
  clash.episode_ids()[0] = 999;
  ASSERT_TRUE(requests.write(clash));
  const auto clashed = takeValid(replies, 10s);
  ASSERT_EQ(clashed.size(), 1u);
  EXPECT_NE(clashed.front().error().find("already answered"), std::string::npos)
      << clashed.front().error();
  EXPECT_TRUE(clashed.front().mean().empty());
  ASSERT_TRUE(requests.write(request(0, 5, {0.5, 0.4, 0.3})));
  const auto kept = takeValid(replies, 10s);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept.front().mean(), reply.front().mean());

  // A request that does not fit the task is answered with an error naming the problem.
  arl::dds::RewardRequest bad = request(1, 3, {0.5});
  bad.outcome_dim(3);
  ASSERT_TRUE(requests.write(bad));
  const auto error = takeValid(replies, 10s);
  ASSERT_EQ(error.size(), 1u);
  EXPECT_NE(error.front().error().find("sizes"), std::string::npos) << error.front().error();
}

}  // namespace
}  // namespace arl
