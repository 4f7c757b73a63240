// The dispatcher's acceptance rules (issue 11, point 0), over real DDS participants in this
// process: a result is accepted only from the participant that announced the worker id, for
// an episode assigned to that worker, once; an announcement of a held id from another
// participant is refused; audited results that differ from their re-execution are refused and
// quarantine the worker; a worker that only times out is quarantined. Each refusal is counted.
// Demonstrations go to the worker that ran the episode, with its seed and omega, and their
// results never become learning results.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"
#include "services/policy_search/service/dispatcher.h"

namespace arl {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
const std::string kExperiment = "dispatch-test";

int testDomain() {
  static const int d = 120 + static_cast<int>(getpid() % 80);
  return d;
}

// A participant playing a worker (or an intruder): announces ids, reads every request, writes
// results under any id.
struct Peer {
  explicit Peer(const std::string& name)
      : p(testDomain(), name),
        status(p, topics::kWorkerStatus, dds::TopicClass::kWorker),
        requests(p, topics::kRolloutRequest, dds::TopicClass::kWork),
        results(p, topics::kRolloutResult, dds::TopicClass::kWork) {}
  void announce(const std::string& id) {
    arl::dds::WorkerStatus s;
    s.worker_id(id);
    s.experiment_id(kExperiment);
    s.kind(arl::dds::WORKER_SIM);
    status.write(s);
  }
  void answer(std::uint64_t episode, const std::string& as, std::vector<double> outcome,
              bool demonstration = false) {
    arl::dds::RolloutResult r;
    r.experiment_id(kExperiment);
    r.episode_id(episode);
    r.worker_id(as);
    r.outcome(std::move(outcome));
    r.demonstration(demonstration);
    results.write(r);
  }
  dds::Participant p;
  dds::Writer<arl::dds::WorkerStatus> status;
  dds::Reader<arl::dds::RolloutRequest> requests;
  dds::Writer<arl::dds::RolloutResult> results;
};

// The true outcome of an episode, as the audit's re-execution computes it.
std::vector<double> truth(const Episode& e) { return {static_cast<double>(e.seed), 1.0}; }

class DispatcherTest : public ::testing::Test {
 protected:
  void SetUp() override {
    options_.worker_lease = 10s;
    options_.rollout_timeout = 30s;
    options_.join_grace = 60s;  // never reached: work goes only to workers whose endpoints match
    options_.outcome_dim = 2;
    options_.reexecute = truth;
    options_.probation = 100;  // every result audited, unless a test says otherwise
  }
  void start() {
    policy_ = std::make_unique<dds::Participant>(testDomain(), "dispatch-test-policy");
    d_ = std::make_unique<Dispatcher>(*policy_, kExperiment, "task {}", options_);
  }
  // Pumps the dispatcher until `done` holds (true) or `timeout` passes (false).
  bool pumpUntil(const std::function<bool()>& done, std::chrono::milliseconds timeout = 5s) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      d_->finished(~std::uint64_t{0} >> 1);  // one round of dispatch (the id is never pending)
      if (done()) return true;
      std::this_thread::sleep_for(5ms);
    }
    return false;
  }
  bool finished(std::uint64_t id, std::chrono::milliseconds timeout = 5s) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      if (d_->finished(id)) return true;
      std::this_thread::sleep_for(5ms);
    }
    return false;
  }
  // The next request `peer` sees addressed to `to` (empty: anyone), pumping the dispatcher.
  std::optional<arl::dds::RolloutRequest> nextRequest(Peer& peer, const std::string& to = "") {
    std::optional<arl::dds::RolloutRequest> got;
    pumpUntil([&] {
      for (auto& r : peer.requests.take()) {
        if (r.valid() && !got && (to.empty() || r.data.worker_id() == to)) got = r.data;
      }
      return got.has_value();
    });
    return got;
  }
  std::uint64_t rejected(const char* reason) const {
    const auto it = d_->rejections().find(reason);
    return it == d_->rejections().end() ? 0 : it->second;
  }
  static Episode episode(std::uint64_t id) {
    Episode e;
    e.id = id;
    e.seed = 100 + id;
    e.context = Eigen::VectorXd(0);
    e.omega = Eigen::VectorXd::Zero(1);
    return e;
  }
  // Waits until `peer` hears the dispatcher and is heard (a sample written before its reader
  // or writer matched would be lost: VOLATILE).
  void matched(Peer& peer) {
    ASSERT_TRUE(
        pumpUntil([&] { return peer.requests.matched() > 0 && peer.results.matched() > 0; }));
  }
  // Announces `id` from `peer` until the dispatcher knows it.
  void join(Peer& peer, const std::string& id) {
    matched(peer);
    ASSERT_TRUE(pumpUntil([&] {
      peer.announce(id);
      const auto live = d_->liveWorkers();
      return std::find(live.begin(), live.end(), id) != live.end();
    })) << id
        << " never joined";
  }

  DispatchOptions options_;
  std::unique_ptr<dds::Participant> policy_;
  std::unique_ptr<Dispatcher> d_;
};

TEST_F(DispatcherTest, AcceptsOnlyTheAssignedWorkersParticipantOnce) {
  start();
  Peer w1("dispatch-test-w1"), intruder("dispatch-test-intruder");
  join(w1, "w1");
  matched(intruder);
  d_->submit({episode(1)});
  const auto request = nextRequest(w1);
  ASSERT_TRUE(request);
  EXPECT_EQ(request->worker_id(), "w1");

  // The intruder claims w1's id: refused, the episode still waits.
  intruder.answer(1, "w1", {0.5, 0.5});
  ASSERT_TRUE(pumpUntil([&] { return rejected(rejection::kWrongParticipant) == 1; }));
  EXPECT_FALSE(d_->finished(1));
  // A worker id nobody announced: refused.
  intruder.answer(1, "nobody", {0.5, 0.5});
  ASSERT_TRUE(pumpUntil([&] { return rejected(rejection::kUnknownWorker) == 1; }));
  EXPECT_FALSE(d_->finished(1));

  // The real worker's result is the one kept.
  w1.answer(1, "w1", truth(episode(1)));
  ASSERT_TRUE(finished(1));
  const auto results = d_->collect({1});
  EXPECT_EQ(results.at(1).outcome(), truth(episode(1)));
  // Only once: the same worker again is a duplicate.
  w1.answer(1, "w1", truth(episode(1)));
  ASSERT_TRUE(pumpUntil([&] { return rejected(rejection::kDuplicate) == 1; }));
  EXPECT_EQ(d_->audits(), 1);
}

TEST_F(DispatcherTest, ADemonstrationGoesToTheWorkerThatRanItAndNeverIntoLearning) {
  start();
  Peer w1("dispatch-test-w1"), w2("dispatch-test-w2");
  join(w1, "w1");
  join(w2, "w2");
  Episode e = episode(7);
  e.omega = Eigen::VectorXd::Constant(3, 0.25);
  d_->submit({e});
  // Whoever gets episode 7 answers it; the demonstration is asked of the other one (as if it
  // had run it), so that the preference, not the load, decides.
  std::optional<arl::dds::RolloutRequest> first;
  ASSERT_TRUE(pumpUntil([&] {
    for (Peer* p : {&w1, &w2}) {
      for (auto& r : p->requests.take()) {
        if (r.valid() && !first) first = r.data;
      }
    }
    return first.has_value();
  }));
  Peer& ran = first->worker_id() == "w1" ? w1 : w2;
  ran.answer(7, first->worker_id(), truth(e));
  ASSERT_TRUE(finished(7));
  d_->collect({7});
  const std::string preferred = first->worker_id() == "w1" ? "w2" : "w1";
  Peer& demo_peer = preferred == "w1" ? w1 : w2;
  Peer& other = preferred == "w1" ? w2 : w1;
  const int audits = d_->audits();
  EXPECT_EQ(d_->demonstrate(e, preferred), preferred);
  EXPECT_EQ(d_->demonstrate(e, preferred), preferred);  // asked twice: one re-execution
  const auto request = nextRequest(demo_peer, preferred);
  ASSERT_TRUE(request);
  EXPECT_TRUE(request->demonstration());
  EXPECT_EQ(request->seed(), e.seed);
  EXPECT_EQ(request->omega(), std::vector<double>(3, 0.25));
  // The other worker was not asked: its answer is refused.
  other.answer(7, first->worker_id(), truth(e), true);
  ASSERT_TRUE(pumpUntil([&] { return rejected(rejection::kNotAssigned) == 1; }));
  demo_peer.answer(7, preferred, truth(e), true);
  std::vector<Dispatcher::DemonstrationResult> done;
  ASSERT_TRUE(pumpUntil([&] {
    for (auto& r : d_->takeDemonstrations()) done.push_back(std::move(r));
    return !done.empty();
  }));
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].worker_id, preferred);
  EXPECT_EQ(done[0].error, "");
  EXPECT_EQ(done[0].result.outcome(), truth(e));
  // Not a learning result: nothing new to collect, no duplicate, no audit.
  EXPECT_EQ(rejected(rejection::kDuplicate), 0u);
  EXPECT_EQ(d_->audits(), audits);
  EXPECT_EQ(d_->demonstrationsInFlight(), 0);
  // A learning result that says it is a demonstration is not one that was asked for.
  d_->submit({episode(8)});
  ASSERT_TRUE(pumpUntil([&] {
    demo_peer.answer(8, preferred, truth(episode(8)), true);
    other.answer(8, preferred == "w1" ? "w2" : "w1", truth(episode(8)), true);
    return rejected(rejection::kNotAssigned) >= 3;
  }));
  EXPECT_FALSE(d_->finished(8));
}

// Workers outlive experiments, and a reader keeps every alive instance (one per episode): the
// dispatcher unregisters a request once it is answered, and the worker's reader forgets it.
TEST_F(DispatcherTest, AnAnsweredRequestIsUnregisteredAndTheWorkerForgetsIt) {
  start();
  Peer w1("dispatch-test-w1");
  join(w1, "w1");
  d_->submit({episode(3), episode(4)});
  std::vector<arl::dds::RolloutRequest> got;
  ASSERT_TRUE(pumpUntil([&] {
    for (auto& r : w1.requests.take()) {
      if (r.valid()) got.push_back(r.data);
    }
    return got.size() == 2;
  }));
  const auto known = [&](const arl::dds::RolloutRequest& r) {
    return w1.requests.raw()->lookup_instance(const_cast<arl::dds::RolloutRequest*>(&r)) !=
           eprosima::fastdds::dds::HANDLE_NIL;
  };
  const auto& third = got[0].episode_id() == 3 ? got[0] : got[1];
  const auto& fourth = got[0].episode_id() == 3 ? got[1] : got[0];
  EXPECT_TRUE(known(third));
  w1.answer(3, "w1", truth(episode(3)));
  ASSERT_TRUE(finished(3));
  int unregistered = 0;
  ASSERT_TRUE(pumpUntil([&] {
    for (auto& r : w1.requests.take()) unregistered += !r.valid();
    return unregistered == 1;
  })) << "episode 3's request was not unregistered";
  EXPECT_FALSE(known(third));
  EXPECT_TRUE(known(fourth)) << "an unanswered request was unregistered";
  // The last answer of a run, and the dispatcher goes at once: its request is unregistered all
  // the same (by the pump that took the answer, or on the way out), and the endpoints, which
  // live on with the participant, no longer call the gone dispatcher's listeners (they did: a
  // double free when the worker's participant then left).
  w1.answer(4, "w1", truth(episode(4)));
  ASSERT_TRUE(finished(4));
  d_.reset();
  const auto deadline = Clock::now() + 5s;
  while (unregistered < 2 && Clock::now() < deadline) {
    w1.requests.wait(20ms);
    for (auto& r : w1.requests.take()) unregistered += !r.valid();
  }
  EXPECT_EQ(unregistered, 2) << "the last answered request was not unregistered";
  EXPECT_FALSE(known(fourth));
}

TEST_F(DispatcherTest, RefusesAResultFromAWorkerNotSentTheEpisode) {
  options_.in_flight = 1;
  start();
  Peer w1("dispatch-test-w1"), w2("dispatch-test-w2");
  join(w1, "w1");
  join(w2, "w2");
  d_->submit({episode(1)});
  const auto request = nextRequest(w1);
  ASSERT_TRUE(request);
  Peer& assignee = request->worker_id() == "w1" ? w1 : w2;
  Peer& other = request->worker_id() == "w1" ? w2 : w1;
  const std::string other_id = request->worker_id() == "w1" ? "w2" : "w1";
  // The other worker, a live worker in its own right, answers for an episode it was not sent.
  other.answer(1, other_id, truth(episode(1)));
  ASSERT_TRUE(pumpUntil([&] { return rejected(rejection::kNotAssigned) == 1; }));
  EXPECT_FALSE(d_->finished(1));
  assignee.answer(1, request->worker_id(), truth(episode(1)));
  EXPECT_TRUE(finished(1));
}

TEST_F(DispatcherTest, RefusesAnotherParticipantAnnouncingAHeldWorkerId) {
  start();
  Peer w1("dispatch-test-w1"), impostor("dispatch-test-impostor");
  join(w1, "w1");
  ASSERT_TRUE(pumpUntil([&] {
    impostor.announce("w1");
    return rejected(rejection::kWorkerIdTaken) > 0;
  }));
  EXPECT_EQ(d_->liveWorkers(), std::vector<std::string>{"w1"});
  // The id still belongs to w1: its request goes to w1's participant, whose result counts.
  d_->submit({episode(1)});
  ASSERT_TRUE(nextRequest(w1));
  impostor.answer(1, "w1", truth(episode(1)));
  ASSERT_TRUE(pumpUntil([&] { return rejected(rejection::kWrongParticipant) == 1; }));
  w1.answer(1, "w1", truth(episode(1)));
  EXPECT_TRUE(finished(1));
}

TEST_F(DispatcherTest, AuditMismatchRefusesTheResultAndQuarantinesTheWorker) {
  start();
  Peer phantom("dispatch-test-phantom"), w1("dispatch-test-w1");
  join(phantom, "phantom");
  d_->submit({episode(1)});
  ASSERT_TRUE(nextRequest(phantom));
  phantom.answer(1, "phantom", {0.5, 0.5});  // the right size, finite, and wrong
  ASSERT_TRUE(pumpUntil([&] { return rejected(rejection::kAuditMismatch) == 1; }));
  EXPECT_EQ(d_->quarantinedWorkers(), std::vector<std::string>{"phantom"});
  EXPECT_FALSE(d_->finished(1));
  // The episode runs again on a real worker.
  join(w1, "w1");
  const auto again = nextRequest(w1, "w1");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->worker_id(), "w1");
  w1.answer(1, "w1", truth(episode(1)));
  ASSERT_TRUE(finished(1));
  EXPECT_EQ(d_->collect({1}).at(1).outcome(), truth(episode(1)));
}

TEST_F(DispatcherTest, AfterProbationOnlyARandomFractionIsAudited) {
  options_.probation = 2;
  options_.audit_fraction = 0.0;
  start();
  Peer w1("dispatch-test-w1");
  join(w1, "w1");
  for (std::uint64_t id = 1; id <= 4; ++id) {
    d_->submit({episode(id)});
    ASSERT_TRUE(nextRequest(w1));
    w1.answer(id, "w1", truth(episode(id)));
    ASSERT_TRUE(finished(id));
  }
  EXPECT_EQ(d_->audits(), 2);  // the probation; then none, at a fraction of 0
}

TEST_F(DispatcherTest, AWorkerThatOnlyTimesOutIsQuarantined) {
  options_.rollout_timeout = 200ms;
  options_.in_flight = 1;
  start();
  Peer silent("dispatch-test-silent");
  join(silent, "silent");
  d_->submit({episode(1)});
  ASSERT_TRUE(pumpUntil([&] {
    silent.announce("silent");  // alive, never answering
    return !d_->quarantinedWorkers().empty();
  }));
  EXPECT_EQ(d_->quarantinedWorkers(), std::vector<std::string>{"silent"});
  EXPECT_EQ(rejected(rejection::kTimeout), 2u);
}

// Issue 9, point 5: a worker partitioned away (its announcements stop) has its episode
// re-dispatched; when it is back, its late result for that episode is refused, and the result
// kept is the one from the worker the episode was re-assigned to.
TEST_F(DispatcherTest, ALateResultFromAPartitionedWorkerIsIgnored) {
  options_.worker_lease = 400ms;
  options_.in_flight = 1;
  start();
  Peer w1("dispatch-test-w1"), w2("dispatch-test-w2");
  join(w1, "w1");
  join(w2, "w2");
  d_->submit({episode(1)});
  const auto first = nextRequest(w1);
  ASSERT_TRUE(first);
  const std::string cut_id = first->worker_id(), kept_id = cut_id == "w1" ? "w2" : "w1";
  Peer& cut = cut_id == "w1" ? w1 : w2;
  Peer& kept = cut_id == "w1" ? w2 : w1;
  // The partition: only `kept` is heard until the episode has been sent to it.
  std::optional<arl::dds::RolloutRequest> again;
  ASSERT_TRUE(pumpUntil(
      [&] {
        kept.announce(kept_id);
        for (auto& r : kept.requests.take()) {
          if (r.valid() && r.data.worker_id() == kept_id && r.data.episode_id() == 1)
            again = r.data;
        }
        return again.has_value();
      },
      10s))
      << "episode 1 was not re-assigned after " << cut_id << " fell silent";
  // The partition heals: the cut worker is heard again (both announce from now on, so that
  // the episode stays with `kept`) and delivers its late result.
  const auto both_alive = [&] {
    kept.announce(kept_id);
    cut.announce(cut_id);
    const auto live = d_->liveWorkers();
    return std::find(live.begin(), live.end(), cut_id) != live.end();
  };
  ASSERT_TRUE(pumpUntil(both_alive));
  const std::uint64_t refused_before = rejected(rejection::kNotAssigned);
  cut.answer(1, cut_id, {-1.0, -1.0});
  ASSERT_TRUE(pumpUntil([&] {
    both_alive();
    return rejected(rejection::kNotAssigned) == refused_before + 1;
  })) << "the late result was not refused";
  EXPECT_FALSE(d_->finished(1));
  EXPECT_EQ(rejected(rejection::kAuditMismatch), 0u);  // refused unread, not audited
  kept.answer(1, kept_id, truth(episode(1)));
  ASSERT_TRUE(finished(1));
  EXPECT_EQ(d_->collect({1}).at(1).outcome(), truth(episode(1)));
}

// The request topic is shared by every experiment on the domain: another experiment's worker
// matching the request writer must not pass for this experiment's worker, whose own reader has
// not matched yet (its first requests would be lost, and the worker quarantined for not answering
// them: integration.web_claims, in CI).
TEST_F(DispatcherTest, WaitsForTheAnnouncedWorkersOwnEndpoints) {
  start();
  Peer other("dispatch-test-other-experiment");
  matched(other);
  // A worker that announces itself before its request reader and result writer exist.
  dds::Participant late(testDomain(), "dispatch-test-late");
  dds::Writer<arl::dds::WorkerStatus> status(late, topics::kWorkerStatus, dds::TopicClass::kWorker);
  arl::dds::WorkerStatus s;
  s.worker_id("late");
  s.experiment_id(kExperiment);
  s.kind(arl::dds::WORKER_SIM);
  ASSERT_TRUE(pumpUntil([&] {
    status.write(s);
    return d_->liveWorkers() == std::vector<std::string>{"late"};
  }));
  EXPECT_FALSE(d_->waitForWorkers(1, 1500ms)) << "another experiment's reader passed for ours";
  d_->submit({episode(1)});
  ASSERT_FALSE(pumpUntil([&] { return !other.requests.take().empty(); }, 1s))
      << "a request was sent to a worker that cannot hear it";

  dds::Reader<arl::dds::RolloutRequest> requests(late, topics::kRolloutRequest,
                                                 dds::TopicClass::kWork);
  dds::Writer<arl::dds::RolloutResult> results(late, topics::kRolloutResult,
                                               dds::TopicClass::kWork);
  EXPECT_TRUE(d_->waitForWorkers(1, 10s));
  std::optional<arl::dds::RolloutRequest> got;
  ASSERT_TRUE(pumpUntil([&] {
    for (auto& r : requests.take()) {
      if (r.valid()) got = r.data;
    }
    return got.has_value();
  }));
  EXPECT_EQ(got->worker_id(), "late");
  EXPECT_EQ(got->episode_id(), 1u);
}

}  // namespace
}  // namespace arl
