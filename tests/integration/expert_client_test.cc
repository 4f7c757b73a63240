// The expert client over real DDS, against this test as the reward service: a rating written
// before the service's reader matched is lost, and the re-announced query brings the same rating
// again without asking the expert twice; once acknowledged, a re-announcement sends nothing.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "clients/expert/expert_client.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/sender.h"
#include "services/common/dds/topics.h"
#include "services/common/shutdown.h"
#include "tests/integration/reward_side.h"

namespace arl {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace fd = eprosima::fastdds::dds;

using test::pendingQuery;
using test::ratingsWithin;

// The client's loop on a thread of its own, stopped however the test ends (a failed ASSERT
// returns early); `asked` counts the expert's ratings, each taking `think`.
struct RunningExpert {
  RunningExpert(ExpertClient& client, std::chrono::milliseconds think = 0ms)
      : thread([this, &client, think] {
          client.run([this, think](const arl::dds::RewardQuery&) -> std::optional<double> {
            ++asked;
            std::this_thread::sleep_for(think);
            return 42.0;
          });
        }) {}
  ~RunningExpert() {
    requestShutdown();
    thread.join();
  }
  std::atomic<int> asked{0};
  std::thread thread;
};

TEST(ExpertClientTest, ResendsAnUnacknowledgedRatingOnReannouncementAndStopsOnceAcknowledged) {
  const int domain = 205 + static_cast<int>(getpid() % 25);
  dds::Participant service(domain, "fake-reward-service");
  dds::Writer<arl::dds::RewardQuery> queries(service, topics::kRewardQuery,
                                             dds::TopicClass::kQuery);

  ExpertClient expert(
      [domain] { return std::make_unique<dds::Participant>(domain, "expert-under-test"); },
      "expert-1", "ec-test");
  RunningExpert running(expert);
  const std::atomic<int>& asked = running.asked;
  const arl::dds::RewardQuery q = pendingQuery("ec-test", 7);
  ASSERT_TRUE(queries.waitForReaders(1, 10s));
  ASSERT_TRUE(queries.write(q));
  // The expert answers into the void: nobody reads ratings yet.
  const auto deadline = Clock::now() + 10s;
  while (asked.load() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(5ms);
  ASSERT_EQ(asked.load(), 1);

  dds::Reader<arl::dds::ExpertRating> ratings(service, topics::kExpertRating,
                                              dds::TopicClass::kWork);
  ASSERT_TRUE(ratings.waitForWriters(1, 10s));
  std::this_thread::sleep_for(200ms);  // let the expert's writer see the match as well
  ASSERT_TRUE(queries.write(q));       // the service re-announces the pending query
  const auto again = ratingsWithin(ratings, 5s);
  ASSERT_EQ(again.size(), 1u) << "the lost rating was not sent again";
  EXPECT_EQ(again[0].query_id(), 7u);
  EXPECT_EQ(again[0].rating(), 42.0);
  EXPECT_EQ(asked.load(), 1) << "the expert was asked twice";

  dds::Writer<arl::dds::RatingAck> acks(service, topics::kRatingAck, dds::TopicClass::kWork);
  ASSERT_TRUE(acks.waitForReaders(1, 10s));
  arl::dds::RatingAck ack;
  ack.experiment_id("ec-test");
  ack.query_id(7);
  ack.expert_id("expert-1");
  ack.verdict(arl::dds::RATING_ACCEPTED);
  ASSERT_TRUE(acks.write(ack));
  std::this_thread::sleep_for(300ms);
  ASSERT_TRUE(queries.write(q));  // a late re-announcement of an answered query
  EXPECT_TRUE(ratingsWithin(ratings, 700ms).empty()) << "an acknowledged rating was sent again";
  EXPECT_EQ(asked.load(), 1);
}

// A client stopped for longer than its lease (here its loop held up in the rating for 1 s with a
// 0.6 s lease) rejoins with a new participant; the service's re-announcement of the pending,
// unacknowledged query then brings the rating again from that participant, without asking twice.
TEST(ExpertClientTest, AfterASuspensionRejoinsWithANewParticipantAndSendsTheRatingAgain) {
  clearShutdownRequest();
  const int domain = 205 + static_cast<int>((getpid() + 11) % 25);
  dds::Participant service(domain, "fake-reward-service");
  dds::Writer<arl::dds::RewardQuery> queries(service, topics::kRewardQuery,
                                             dds::TopicClass::kQuery);
  dds::Reader<arl::dds::ExpertRating> ratings(service, topics::kExpertRating,
                                              dds::TopicClass::kWork);
  ExpertClient expert(
      [domain] { return std::make_unique<dds::Participant>(domain, "expert-suspended", 0.6); },
      "expert-2", "ec-suspend", 600ms);
  RunningExpert running(expert, 1000ms);  // the loop stands still, as in a suspended process
  const std::atomic<int>& asked = running.asked;
  const arl::dds::RewardQuery q = pendingQuery("ec-suspend", 9);
  ASSERT_TRUE(queries.waitForReaders(1, 10s));
  ASSERT_TRUE(queries.write(q));
  const auto deadline = Clock::now() + 10s;
  while (expert.rejoins() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(5ms);
  ASSERT_EQ(expert.rejoins(), 1) << "the client did not notice it stood still";
  std::vector<dds::ParticipantId> senders;
  auto collect = [&](std::chrono::milliseconds within) {
    const auto until = Clock::now() + within;
    while (Clock::now() < until) {
      ratings.wait(20ms);
      for (const auto& r : ratings.take()) {
        if (r.valid() && r.data.query_id() == 9) senders.push_back(dds::participantOf(r.info));
      }
    }
  };
  collect(300ms);  // the copy sent before the rejoin, on the old participant
  ASSERT_TRUE(queries.waitForReaders(1, 10s));
  std::this_thread::sleep_for(300ms);  // both sides of the new match
  ASSERT_TRUE(queries.write(q));       // the service re-announces the pending query
  const std::size_t before = senders.size();
  collect(2s);
  ASSERT_GT(senders.size(), before) << "the rating was not sent again after the rejoin";
  if (before > 0) {
    EXPECT_NE(senders.front(), senders.back()) << "sent again from the old participant";
  }
  EXPECT_EQ(asked.load(), 1) << "the expert was asked twice";
}

// A client that no reward service reads rejoins with a new participant, twice as late each time
// (the recovery from a pair whose discovery Fast DDS 2.9.1 never completed); once a service
// reads its ratings it stays, and its rating reaches that service from the new participant.
TEST(ExpertClientTest, RejoinsWhileNoRewardServiceReadsItsRatingsAndStaysOnceOneDoes) {
  clearShutdownRequest();
  const int domain = 205 + static_cast<int>((getpid() + 17) % 25);
  ExpertClient expert(
      [domain] { return std::make_unique<dds::Participant>(domain, "expert-alone"); }, "expert-3",
      "ec-alone", 3000ms, 400ms);
  RunningExpert running(expert);
  // Rejoins at about 0.4 s and 0.4 + 0.8 s: two within 1.6 s, not four (no back-off) nor zero.
  std::this_thread::sleep_for(1600ms);
  const int alone = expert.rejoins();
  EXPECT_GE(alone, 1) << "a client nobody reads never rejoined";
  EXPECT_LE(alone, 2) << "the rejoins did not back off";

  dds::Participant service(domain, "fake-reward-service");
  dds::Writer<arl::dds::RewardQuery> queries(service, topics::kRewardQuery,
                                             dds::TopicClass::kQuery);
  dds::Reader<arl::dds::ExpertRating> ratings(service, topics::kExpertRating,
                                              dds::TopicClass::kWork);
  ASSERT_TRUE(ratings.waitForWriters(1, 10s));
  std::this_thread::sleep_for(300ms);  // the client's side of the match as well
  const int matched = expert.rejoins();
  std::this_thread::sleep_for(2000ms);  // more than the longest back-off so far (1.6 s)
  EXPECT_EQ(expert.rejoins(), matched) << "the client rejoined while a service read it";
  ASSERT_TRUE(queries.waitForReaders(1, 10s));
  std::this_thread::sleep_for(200ms);
  ASSERT_TRUE(queries.write(pendingQuery("ec-alone", 4)));
  const auto got = ratingsWithin(ratings, 5s);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].query_id(), 4u);
  EXPECT_EQ(running.asked.load(), 1);
}

// An expert that rates experiment after experiment keeps nothing of a query once it is both
// acknowledged and closed (in either order): its rating's instance is unregistered, so that the
// reward service sees the instance end, and the client holds no answer and no rating. A query
// only acknowledged is still kept (the first test: a re-announcement must not ask again).
TEST(ExpertClientTest, KeepsNothingOfAQueryOnceAcknowledgedAndClosed) {
  clearShutdownRequest();
  const int domain = 205 + static_cast<int>((getpid() + 5) % 25);
  dds::Participant service(domain, "fake-reward-service");
  dds::Writer<arl::dds::RewardQuery> queries(service, topics::kRewardQuery,
                                             dds::TopicClass::kQuery);
  dds::Reader<arl::dds::ExpertRating> ratings(service, topics::kExpertRating,
                                              dds::TopicClass::kWork);
  dds::Writer<arl::dds::RatingAck> acks(service, topics::kRatingAck, dds::TopicClass::kWork);
  ExpertClient expert(
      [domain] { return std::make_unique<dds::Participant>(domain, "expert-forgets"); }, "expert-4",
      "");
  auto running = std::make_unique<RunningExpert>(expert);
  ASSERT_TRUE(queries.waitForReaders(1, 10s));
  ASSERT_TRUE(ratings.waitForWriters(1, 10s));
  ASSERT_TRUE(acks.waitForReaders(1, 10s));
  std::this_thread::sleep_for(300ms);  // the client's side of the matches as well
  std::map<fd::InstanceHandle_t, std::uint64_t> query_of;  // the ratings' instances
  std::set<std::uint64_t> rated, ended;
  const auto collect = [&](std::chrono::milliseconds within) {
    for (const auto until = Clock::now() + within; Clock::now() < until;) {
      ratings.wait(20ms);
      for (const auto& r : ratings.take()) {
        if (r.valid()) {
          query_of[r.info.instance_handle] = r.data.query_id();
          rated.insert(r.data.query_id());
        } else if (r.info.instance_state != fd::ALIVE_INSTANCE_STATE) {  // unregistered
          auto it = query_of.find(r.info.instance_handle);
          ASSERT_NE(it, query_of.end()) << "an instance ended that was never rated";
          ended.insert(it->second);
        }
      }
    }
  };
  const auto ack = [&](std::uint64_t id) {
    arl::dds::RatingAck a;
    a.experiment_id("ec-forget");
    a.query_id(id);
    a.expert_id("expert-4");
    a.verdict(arl::dds::RATING_ACCEPTED);
    ASSERT_TRUE(acks.write(a));
  };
  const auto close = [&](std::uint64_t id) {  // as arl-reward ends a query
    arl::dds::RewardQuery q = pendingQuery("ec-forget", id);
    q.closed(true);
    ASSERT_TRUE(queries.write(q));
    queries.dispose(q);
    queries.unregister(q);
  };
  for (const std::uint64_t id : {7u, 8u}) ASSERT_TRUE(queries.write(pendingQuery("ec-forget", id)));
  collect(1s);
  ASSERT_EQ(rated, (std::set<std::uint64_t>{7, 8}));
  EXPECT_TRUE(ended.empty()) << "a rating was unregistered before its query was done";
  ack(7);
  close(7);  // acknowledged, then closed
  close(8);
  collect(500ms);
  EXPECT_EQ(ended, (std::set<std::uint64_t>{7})) << "8 is closed but not yet acknowledged";
  ack(8);  // closed, then acknowledged
  collect(2s);
  EXPECT_EQ(ended, (std::set<std::uint64_t>{7, 8}));
  EXPECT_EQ(running->asked.load(), 2);
  running.reset();  // the client stops
  clearShutdownRequest();
  EXPECT_EQ(expert.held(), 0u) << "answers kept of queries acknowledged and closed";
  EXPECT_EQ(expert.clearHeldRatings(), 0u) << "ratings or unregistrations kept in the history";
  EXPECT_EQ(expert.rated(), 2);
  EXPECT_EQ(expert.acknowledged(), 2);
}

}  // namespace
}  // namespace arl
