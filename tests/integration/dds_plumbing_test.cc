// The DDS plumbing under every service, with real participants: the worker content filter
// (each worker receives exactly the requests assigned to it, on every transport choice) and the
// transport selection of FASTDDS_BUILTIN_TRANSPORTS, and that ARL endpoints announce no type in
// discovery.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <map>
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

}  // namespace
}  // namespace arl::dds
