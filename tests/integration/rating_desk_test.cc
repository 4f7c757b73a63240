// The DDS side of a person's rating client (clients/expert/rating_desk.h) against this test as
// the reward service, over real participants: a query becomes pending, a rating goes once and
// its acknowledgement closes the query; another expert's claim orders the queue for its lease;
// a desk that stood still for longer than its lease rejoins with a new participant and sends
// its unacknowledged rating again on the query's next announcement.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "clients/expert/rating_desk.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"
#include "tests/integration/reward_side.h"

namespace arl {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

using test::pendingQuery;

// The reward service's side of the conversation.
struct FakeRewardService {
  explicit FakeRewardService(int domain)
      : participant(domain, "fake-reward-service"),
        queries(participant, topics::kRewardQuery, dds::TopicClass::kQuery),
        ratings(participant, topics::kExpertRating, dds::TopicClass::kWork),
        acks(participant, topics::kRatingAck, dds::TopicClass::kWork),
        claims(participant, topics::kQueryClaim, dds::TopicClass::kState) {}
  std::vector<arl::dds::ExpertRating> ratingsWithin(std::chrono::milliseconds within) {
    return test::ratingsWithin(ratings, within);
  }
  dds::Participant participant;
  dds::Writer<arl::dds::RewardQuery> queries;
  dds::Reader<arl::dds::ExpertRating> ratings;
  dds::Writer<arl::dds::RatingAck> acks;
  dds::Writer<arl::dds::QueryClaim> claims;
};

// The desk's poll loop on a thread of its own; `paused` holds it (a process stopped).
struct Polling {
  explicit Polling(RatingDesk& desk)
      : thread([this, &desk] {
          while (!done) {
            if (paused) {
              std::this_thread::sleep_for(5ms);
              continue;
            }
            desk.poll(20ms);
          }
        }) {}
  ~Polling() {
    done = true;
    thread.join();
  }
  std::atomic<bool> done{false}, paused{false};
  std::thread thread;
};

template <class F>
bool within(std::chrono::milliseconds limit, F condition) {
  const auto deadline = Clock::now() + limit;
  while (Clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return condition();
}

RatingDesk::Connect connect(int domain) {
  return [domain] { return std::make_unique<dds::Participant>(domain, "desk-under-test"); };
}

TEST(RatingDeskTest, AQueryIsPendingItsRatingGoesOnceAndTheAckClosesIt) {
  const int domain = 130 + static_cast<int>(getpid() % 25);
  FakeRewardService service(domain);
  RatingDesk desk(connect(domain), "carol", "desk-test", "tty");
  Polling polling(desk);
  ASSERT_TRUE(service.queries.waitForReaders(1, 10s));
  service.queries.write(pendingQuery("desk-test", 1));
  service.queries.write(pendingQuery("other-experiment", 2));  // not this desk's
  ASSERT_TRUE(within(10s, [&] { return desk.pending().size() == 1; }));
  EXPECT_EQ(desk.pending()[0].query.query_id(), 1u);
  EXPECT_TRUE(desk.submit(PersonRating{"desk-test", 2, 500.0, 1.0, false}).has_value())
      << "a query not pending was rated";
  ASSERT_FALSE(desk.submit(PersonRating{"desk-test", 1, 600.0, 3.5, true}).has_value());
  const auto again = desk.submit(PersonRating{"desk-test", 1, 650.0, 1.0, false});
  ASSERT_TRUE(again.has_value()) << "a second rating went while the first was unanswered";
  EXPECT_NE(again->find("on its way"), std::string::npos) << *again;
  const auto got = service.ratingsWithin(10s);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].query_id(), 1u);
  EXPECT_EQ(got[0].rating(), 600.0);
  EXPECT_EQ(got[0].expert_id(), "carol");
  EXPECT_EQ(got[0].client_kind(), "tty");
  EXPECT_EQ(got[0].expert_seconds(), 3.5);
  EXPECT_TRUE(got[0].prediction_visible());
  arl::dds::RatingAck ack;
  ack.experiment_id("desk-test");
  ack.query_id(1);
  ack.expert_id("carol");
  ack.verdict(arl::dds::RATING_ACCEPTED);
  ack.version(1);
  service.acks.write(ack);
  ASSERT_TRUE(within(10s, [&] { return desk.pending().empty(); }));
  const auto acks = desk.acksAfter(0);
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_TRUE(storedVerdict(acks[0].verdict));
  ASSERT_TRUE(desk.own("desk-test", 1).has_value());
  EXPECT_EQ(desk.own("desk-test", 1)->versions.size(), 1u);
  // A late re-announcement of the answered query does not bring it back.
  service.queries.write(pendingQuery("desk-test", 1));
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(desk.pending().empty());
  EXPECT_TRUE(service.ratingsWithin(300ms).empty()) << "an acknowledged rating went again";
}

TEST(RatingDeskTest, AnotherExpertsClaimCountsForItsLease) {
  const int domain = 155 + static_cast<int>(getpid() % 25);
  FakeRewardService service(domain);
  RatingDesk desk(connect(domain), "carol", "desk-test", "web");
  Polling polling(desk);
  ASSERT_TRUE(service.claims.waitForReaders(1, 10s));
  service.queries.write(pendingQuery("desk-test", 1));
  arl::dds::QueryClaim claim;
  claim.experiment_id("desk-test");
  claim.query_id(1);
  claim.expert_id("dana");
  claim.lease_seconds(0.8);
  service.claims.write(claim);
  ASSERT_TRUE(within(5s, [&] { return desk.claimedByOther("desk-test", 1).has_value(); }));
  EXPECT_EQ(*desk.claimedByOther("desk-test", 1), "dana");
  EXPECT_FALSE(desk.claimedByOther("desk-test", 2).has_value());
  // Not renewed: the lease runs out and the query is free.
  EXPECT_TRUE(within(3s, [&] { return !desk.claimedByOther("desk-test", 1).has_value(); }));
}

TEST(RatingDeskTest, AfterStandingStillPastItsLeaseRejoinsAndSendsTheRatingAgain) {
  const int domain = 180 + static_cast<int>(getpid() % 25);
  FakeRewardService service(domain);
  RatingDesk desk(connect(domain), "carol", "desk-test", "tty", 600ms, 0ms);
  Polling polling(desk);
  ASSERT_TRUE(service.queries.waitForReaders(1, 10s));
  service.queries.write(pendingQuery("desk-test", 1));
  ASSERT_TRUE(within(10s, [&] { return desk.pending().size() == 1; }));
  ASSERT_FALSE(desk.submit(PersonRating{"desk-test", 1, 600.0, 1.0, false}).has_value());
  ASSERT_EQ(service.ratingsWithin(10s).size(), 1u);
  EXPECT_EQ(desk.rejoins(), 0);
  polling.paused = true;  // a gap of 1 s against a lease of 0.6 s
  std::this_thread::sleep_for(1s);
  polling.paused = false;
  ASSERT_TRUE(within(5s, [&] { return desk.rejoins() == 1; })) << "the desk did not rejoin";
  // Unacknowledged: the query's next announcement brings the same rating again, not a new ask.
  std::vector<arl::dds::ExpertRating> again;
  ASSERT_TRUE(within(10s, [&] {
    service.queries.write(pendingQuery("desk-test", 1));
    again = service.ratingsWithin(200ms);
    return !again.empty();
  }));
  EXPECT_EQ(again[0].rating(), 600.0);
  EXPECT_EQ(desk.rejoins(), 1);
}

}  // namespace
}  // namespace arl
