// The DDS plumbing under every service, with real participants: the worker content filter
// (each worker receives exactly the requests assigned to it, on every transport choice) and the
// transport selection of FASTDDS_BUILTIN_TRANSPORTS, and that ARL endpoints announce no type in
// discovery.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "services/common/dds/experiment_role.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"
#include "services/common/dds/worker_filter.h"

namespace arl::dds {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

eprosima::fastrtps::rtps::SerializedPayload_t serialize(const arl::dds::RolloutRequest& r) {
  arl::dds::RolloutRequestPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      type.getSerializedSizeProvider(const_cast<arl::dds::RolloutRequest*>(&r))());
  EXPECT_TRUE(type.serialize(const_cast<arl::dds::RolloutRequest*>(&r), &payload));
  return payload;
}

TEST(WorkerFilterTest, ReadsTheWorkerIdOfASerializedRequest) {
  arl::dds::RolloutRequest r;
  r.experiment_id("an-experiment");
  r.episode_id(123456789);
  r.worker_id("lab-pc-3.w2");
  r.task_config("five_link { }");
  r.omega(std::vector<double>(100, 0.5));
  EXPECT_EQ(rolloutRequestWorkerId(serialize(r)), "lab-pc-3.w2");
}

TEST(WorkerFilterTest, AMalformedPayloadMatchesNoWorker) {
  arl::dds::RolloutRequest r;
  r.experiment_id("an-experiment");
  r.worker_id("w1");
  eprosima::fastrtps::rtps::SerializedPayload_t payload = serialize(r);
  payload.length = 10;  // cut inside the experiment id
  EXPECT_EQ(rolloutRequestWorkerId(payload), "");
  eprosima::fastrtps::rtps::SerializedPayload_t empty;
  EXPECT_EQ(rolloutRequestWorkerId(empty), "");
}

TEST(TransportTest, NamesAsFastDds212AndAClearErrorOtherwise) {
  EXPECT_EQ(transportFromName(""), Transport::kUdp);
  EXPECT_EQ(transportFromName("UDPv4"), Transport::kUdp);
  EXPECT_EQ(transportFromName("DEFAULT"), Transport::kUdpAndShm);
  EXPECT_EQ(transportFromName("SHM"), Transport::kShm);
  try {
    transportFromName("udp");
    FAIL() << "accepted 'udp'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("FASTDDS_BUILTIN_TRANSPORTS='udp'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("UDPv4"), std::string::npos);
  }
}

TEST(TransportTest, TheEnvironmentChoosesTheParticipantsTransports) {
  ::setenv("FASTDDS_BUILTIN_TRANSPORTS", "SHM", 1);
  const auto shm = participantQos("t", 3.0).transport();
  ::setenv("FASTDDS_BUILTIN_TRANSPORTS", "DEFAULT", 1);
  const auto both = participantQos("t", 3.0).transport();
  ::setenv("ARL_DDS_INTERFACES", "all", 1);
  const auto both_everywhere = participantQos("t", 3.0).transport();
  ::unsetenv("ARL_DDS_INTERFACES");
  ::unsetenv("FASTDDS_BUILTIN_TRANSPORTS");
  const auto udp = participantQos("t", 3.0).transport();
  EXPECT_FALSE(udp.use_builtin_transports);
  ASSERT_EQ(udp.user_transports.size(), 1u);
  const auto* udp4 = dynamic_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(
      udp.user_transports[0].get());
  ASSERT_NE(udp4, nullptr);
  // Local stays local: without ARL_DDS_INTERFACES, UDP binds to loopback only.
  EXPECT_EQ(udp4->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
  EXPECT_FALSE(shm.use_builtin_transports);
  ASSERT_EQ(shm.user_transports.size(), 1u);
  EXPECT_EQ(dynamic_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(
                shm.user_transports[0].get()),
            nullptr);
  // UDP on loopback plus shared memory; Fast DDS's own built-ins only on every interface.
  EXPECT_FALSE(both.use_builtin_transports);
  EXPECT_EQ(both.user_transports.size(), 2u);
  EXPECT_TRUE(both_everywhere.use_builtin_transports);
  EXPECT_TRUE(both_everywhere.user_transports.empty());
}

// Two workers' filtered readers and one writer: each worker gets exactly its own episodes.
void expectEachWorkerGetsItsOwn(const char* transport) {
  SCOPED_TRACE(transport);
  // The services are separate processes: take the transport, not the in-process shortcut.
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  ::setenv("FASTDDS_BUILTIN_TRANSPORTS", transport, 1);
  const int domain = 160 + static_cast<int>(getpid() % 40);
  Participant policy(domain, "filter-test-policy");
  Participant worker(domain, "filter-test-workers");
  ::unsetenv("FASTDDS_BUILTIN_TRANSPORTS");
  Writer<arl::dds::RolloutRequest> requests(policy, topics::kRolloutRequest, TopicClass::kWork);
  std::vector<std::unique_ptr<Reader<arl::dds::RolloutRequest>>> readers;
  for (const std::string id : {"w-a", "w-b"}) {
    readers.push_back(std::make_unique<Reader<arl::dds::RolloutRequest>>(
        worker, topics::kRolloutRequest, TopicClass::kWork, "arl/rollout_request/" + id,
        kWorkerFilterExpression, std::vector<std::string>{"'" + id + "'"}, kWorkerFilterClass));
  }
  ASSERT_TRUE(requests.waitForReaders(2, 10s));
  for (std::uint64_t e = 0; e < 30; ++e) {
    arl::dds::RolloutRequest r;
    r.experiment_id("filter-test");
    r.episode_id(e);
    r.worker_id(e % 3 == 0 ? "w-a" : "w-b");
    r.omega(std::vector<double>(100, static_cast<double>(e)));
    ASSERT_TRUE(requests.write(r));
  }
  std::vector<std::set<std::uint64_t>> got(2);
  const auto deadline = Clock::now() + 10s;
  while (got[0].size() + got[1].size() < 30 && Clock::now() < deadline) {
    for (std::size_t w = 0; w < 2; ++w) {
      readers[w]->wait(20ms);
      for (const auto& s : readers[w]->take()) {
        if (!s.valid()) continue;
        EXPECT_EQ(s.data.worker_id(), w == 0 ? "w-a" : "w-b") << "episode " << s.data.episode_id();
        EXPECT_TRUE(got[w].insert(s.data.episode_id()).second) << "twice: " << s.data.episode_id();
        EXPECT_EQ(s.data.omega().at(99), static_cast<double>(s.data.episode_id()));
      }
    }
  }
  EXPECT_EQ(got[0].size(), 10u);
  EXPECT_EQ(got[1].size(), 20u);
}

TEST(WorkerFilterTest, EachWorkerReceivesExactlyItsEpisodesOverUdp) {
  expectEachWorkerGetsItsOwn("UDPv4");
}
TEST(WorkerFilterTest, EachWorkerReceivesExactlyItsEpisodesOverUdpAndShm) {
  expectEachWorkerGetsItsOwn("DEFAULT");
}
TEST(WorkerFilterTest, EachWorkerReceivesExactlyItsEpisodesOverShm) {
  expectEachWorkerGetsItsOwn("SHM");
}

// Records, per topic, whether the writers it discovers announce their type (TypeObject,
// TypeIdentifier or TypeInformation).
class TypeAnnouncementObserver : public fd::DomainParticipantListener {
 public:
  void on_publisher_discovery(fd::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    const auto& w = info.info;
    const bool typed = w.has_type() || w.has_type_id() ||
                       (w.has_type_information() && w.type_information().assigned());
    std::lock_guard<std::mutex> lock(mutex_);
    typed_[w.topicName().to_string()] = typed;
  }
  // 0 not seen yet, 1 seen without type announcement, 2 seen with one.
  int seen(const std::string& topic) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = typed_.find(topic);
    return it == typed_.end() ? 0 : (it->second ? 2 : 1);
  }

 private:
  std::mutex mutex_;
  std::map<std::string, bool> typed_;
};

// Fast DDS 2.9 builds announced types on its discovery thread without synchronising with a
// thread registering types; a starting process crashed there. ARL writers announce no type.
TEST(DiscoveryTest, ArlEndpointsAnnounceNoTypeWhileAPlainOneDoes) {
  const int domain = 200 + static_cast<int>(getpid() % 30);
  TypeAnnouncementObserver observer;
  auto* factory = fd::DomainParticipantFactory::get_instance();
  fd::DomainParticipant* watcher =
      factory->create_participant(domain, participantQos("type-watcher", 3.0), &observer);
  ASSERT_NE(watcher, nullptr);
  {
    Participant arl(domain, "type-sender");
    Writer<arl::dds::RolloutRequest> ours(arl, topics::kRolloutRequest, TopicClass::kWork);
    // The control: the same type registered the default way, on a topic of its own.
    fd::TypeSupport plain(new arl::dds::ExperimentStatusPubSubType());
    ASSERT_EQ(plain.register_type(arl.get()), ReturnCode_t::RETCODE_OK);
    fd::Topic* topic =
        arl.get()->create_topic("plain/status", plain.get_type_name(), fd::TOPIC_QOS_DEFAULT);
    ASSERT_NE(topic, nullptr);
    fd::Publisher* pub = arl.get()->create_publisher(fd::PUBLISHER_QOS_DEFAULT);
    fd::DataWriter* control = pub->create_datawriter(topic, fd::DATAWRITER_QOS_DEFAULT);
    ASSERT_NE(control, nullptr);
    const auto deadline = Clock::now() + 10s;
    while ((observer.seen(topics::kRolloutRequest) == 0 || observer.seen("plain/status") == 0) &&
           Clock::now() < deadline) {
      std::this_thread::sleep_for(10ms);
    }
    EXPECT_EQ(observer.seen("plain/status"), 2) << "the control writer announced no type";
    EXPECT_EQ(observer.seen(topics::kRolloutRequest), 1) << "an ARL writer announced its type";
    pub->delete_datawriter(control);
    arl.get()->delete_publisher(pub);
    arl.get()->delete_topic(topic);
  }
  watcher->delete_contained_entities();
  factory->delete_participant(watcher);
}

// One holder of each role of an experiment (experiment_role.h): a second claimant of the same role
// is refused with a sentence naming the first; another role or another experiment is not; once the
// holder has left, the role is free again.
TEST(ExperimentRoleTest, ASecondHolderOfARoleIsRefusedNamingTheFirstUntilItLeaves) {
  const int domain = 120 + static_cast<int>(getpid() % 30);
  auto first = std::make_unique<Participant>(domain, "arl-reward/e1");
  auto role = std::make_unique<ExperimentRole>(*first, "e1", "reward");
  role->claim(1000ms);
  Participant second(domain, "arl-reward/e1-again");
  {
    ExperimentRole again(second, "e1", "reward");
    try {
      again.claim(1000ms, 500ms);
      FAIL() << "a second reward service of e1 was let in";
    } catch (const ExperimentTaken& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("experiment 'e1' is already running on this DDS domain: its reward-model "
                          "service is arl-reward/e1 (pid " +
                          std::to_string(getpid())),
                std::string::npos)
          << what;
      EXPECT_NE(what.find(" UTC; stop it first, or give another --experiment"), std::string::npos)
          << what;
    }
  }
  {
    ExperimentRole policy(second, "e1", "policy");
    EXPECT_NO_THROW(policy.claim(1000ms, 500ms));
    ExperimentRole other(second, "e2", "reward");
    EXPECT_NO_THROW(other.claim(1000ms, 500ms));
  }
  // The holder leaves: its announcement goes with its writer.
  role.reset();
  first.reset();
  Participant third(domain, "arl-reward/e1-later");
  ExperimentRole later(third, "e1", "reward");
  const auto t0 = Clock::now();
  EXPECT_NO_THROW(later.claim(1000ms));
  EXPECT_LT(Clock::now() - t0, 4s);
}

// A worker reads every episode as a new instance (key: experiment, episode). Fast DDS 2.9 keeps
// a reader's instance for as long as it is alive, even with no sample left in it: a worker that
// served hundreds of experiments grew by about 4.5 kB a rollout (docs/RESULTS.md, the soak). The
// policy unregisters each request once answered; the instance must then be gone from the
// worker's reader, through the worker filter, and the other worker must not keep it either.
TEST(WorkerFilterTest, AnUnregisteredRequestLeavesNoInstanceInTheWorkersReader) {
  const int domain = 100 + static_cast<int>(getpid() % 20);
  Participant policy(domain, "instances-policy");
  Participant worker(domain, "instances-worker");
  Writer<arl::dds::RolloutRequest> requests(policy, topics::kRolloutRequest, TopicClass::kWork);
  Reader<arl::dds::RolloutRequest> mine(worker, topics::kRolloutRequest, TopicClass::kWork,
                                        "arl/rollout_request/w-a", kWorkerFilterExpression,
                                        {"'w-a'"}, kWorkerFilterClass);
  Reader<arl::dds::RolloutRequest> theirs(worker, topics::kRolloutRequest, TopicClass::kWork,
                                          "arl/rollout_request/w-b", kWorkerFilterExpression,
                                          {"'w-b'"}, kWorkerFilterClass);
  // Both ends of both matches. A reader that matches while the writer is writing can miss the
  // unregistrations (Fast DDS 2.9.1, measured: 2 in 200 runs lost them for good); that is not
  // what this test is about.
  ASSERT_TRUE(requests.waitForReaders(2, 10s));
  ASSERT_TRUE(mine.waitForWriters(1, 10s));
  ASSERT_TRUE(theirs.waitForWriters(1, 10s));
  std::vector<arl::dds::RolloutRequest> sent;
  for (std::uint64_t e = 0; e < 4; ++e) {
    arl::dds::RolloutRequest r;
    r.experiment_id("instances");
    r.episode_id(e);
    r.worker_id("w-a");
    r.omega(std::vector<double>(10, 1.0));
    ASSERT_TRUE(requests.write(r));
    sent.push_back(r);
  }
  const auto known = [](const Reader<arl::dds::RolloutRequest>& reader,
                        const arl::dds::RolloutRequest& r) {
    return reader.raw()->lookup_instance(const_cast<arl::dds::RolloutRequest*>(&r)) !=
           fd::HANDLE_NIL;
  };
  int taken = 0;
  for (const auto deadline = Clock::now() + 10s; taken < 4 && Clock::now() < deadline;) {
    mine.wait(20ms);
    for (const auto& s : mine.take()) taken += s.valid();
  }
  ASSERT_EQ(taken, 4);
  for (const auto& r : sent) EXPECT_TRUE(known(mine, r)) << "episode " << r.episode_id();
  // Answered: episodes 0 and 2 are unregistered.
  ASSERT_TRUE(requests.unregister(sent[0]));
  ASSERT_TRUE(requests.unregister(sent[2]));
  int gone = 0;
  for (const auto deadline = Clock::now() + 10s; gone < 2 && Clock::now() < deadline;) {
    mine.wait(20ms);
    for (const auto& s : mine.take()) gone += !s.valid();
  }
  EXPECT_EQ(gone, 2) << "the unregistrations did not pass the worker filter";
  EXPECT_FALSE(known(mine, sent[0]));
  EXPECT_TRUE(known(mine, sent[1]));
  EXPECT_FALSE(known(mine, sent[2]));
  EXPECT_TRUE(known(mine, sent[3]));
  // The other worker got the two unregistrations and no request; it keeps nothing.
  int valid = 0, invalid = 0;
  for (const auto deadline = Clock::now() + 10s; invalid < 2 && Clock::now() < deadline;) {
    theirs.wait(20ms);
    for (const auto& s : theirs.take()) (s.valid() ? valid : invalid) += 1;
  }
  EXPECT_EQ(valid, 0);
  EXPECT_EQ(invalid, 2);
  for (const auto& r : sent) EXPECT_FALSE(known(theirs, r)) << "episode " << r.episode_id();
}

// On a loaded machine a holder's announcement can come later than the look's window. A
// participant discovered under a holder's name is waited for (up to the lease): a holder heard
// 2 s after a 0.5 s window is still refused; a participant of that name that never claims delays
// the look by the lease, not for ever.
TEST(ExperimentRoleTest, AHolderDiscoveredButNotYetHeardIsWaitedFor) {
  const int domain = 150 + static_cast<int>(getpid() % 10);
  Participant holder(domain, holderParticipantName("policy", "e3"));
  ExperimentRole held(holder, "e3", "policy");
  std::thread late([&] {
    std::this_thread::sleep_for(2s);
    held.claim(0ms);
  });
  Participant looking(domain, "arl-run/e3");
  ExperimentRole look(looking, "e3", "policy");
  bool refused = false;
  try {
    look.refuseIfHeld(500ms, 3500ms);
  } catch (const ExperimentTaken& e) {
    refused = true;
    EXPECT_NE(std::string(e.what()).find("service is arl-policy/e3 (pid"), std::string::npos)
        << e.what();
  }
  late.join();
  EXPECT_TRUE(refused) << "a holder heard after the window was let in";

  Participant silent(domain, holderParticipantName("reward", "e3"));
  Participant looking_again(domain, "arl-run/e3-again");
  ExperimentRole reward(looking_again, "e3", "reward");
  const auto t0 = Clock::now();
  EXPECT_NO_THROW(reward.refuseIfHeld(500ms, 1500ms));
  EXPECT_LT(Clock::now() - t0, 4s);
}

// leaveIfDeletionHangs: a participant whose deletion hangs (here: a listener that never returns
// holds the reader's lock, as the thread handling a crypto token did in Fast DDS 2.9.1's
// deadlock) ends the process after the limit, with exit code 0 and the reason on stderr; one
// that is deleted in time does not.
TEST(ParticipantDeletionTest, AHangingDeletionEndsTheProcessAfterTheLimitAndANormalOneDoesNot) {
  const int domain = 20 + static_cast<int>((getpid() + 53) % 200);
  leaveIfDeletionHangs(2s);
  { Participant quick(domain, "deleted-in-time"); }
  leaveIfDeletionHangs(0ms);
  SUCCEED() << "a deletion within the limit did not end the process";

  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        struct Stuck : fd::DataReaderListener {
          void on_data_available(fd::DataReader*) override {
            entered = true;
            for (;;) std::this_thread::sleep_for(1h);  // never returns
          }
          std::atomic<bool> entered{false};
        } stuck;
        auto writer_side = std::make_unique<Participant>(domain, "writes");
        auto reader_side = std::make_unique<Participant>(domain, "stuck-reader");
        Writer<arl::dds::WorkerStatus> status(*writer_side, topics::kWorkerStatus,
                                              TopicClass::kWorker);
        Reader<arl::dds::WorkerStatus> reader(*reader_side, topics::kWorkerStatus,
                                              TopicClass::kWorker);
        reader.raw()->set_listener(&stuck, fd::StatusMask::data_available());
        if (!status.waitForReaders(1, 10s)) std::_Exit(3);
        // The write may deliver in-process on this thread, into the listener that never returns.
        std::thread([&status] {
          arl::dds::WorkerStatus s;
          s.worker_id("w");
          status.write(s);
        }).detach();
        for (const auto deadline = Clock::now() + 10s; !stuck.entered;) {
          if (Clock::now() > deadline) std::_Exit(4);
          std::this_thread::sleep_for(5ms);
        }
        // Without the watch the deletion would hang for good: end it as a failure instead.
        std::thread([] {
          std::this_thread::sleep_for(20s);
          std::_Exit(6);
        }).detach();
        leaveIfDeletionHangs(500ms);
        reader_side.reset();  // hangs on the reader's lock
        std::_Exit(5);        // not reached
      },
      ::testing::ExitedWithCode(0),
      "\\[stuck-reader\\] Fast DDS did not delete this participant within 0.5 s");
}

}  // namespace
}  // namespace arl::dds
