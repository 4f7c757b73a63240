// `arl estop` (publishEmergencyStop) with real participants: a bridge of another experiment
// matched first must not end the wait; the stop reaches the experiment's own bridge that joins
// the domain later, and the report names who heard it.
#include <unistd.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "services/common/dds/emergency_stop.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"

namespace arl::dds {
namespace {

using namespace std::chrono_literals;

// What arl-hw-bridge puts on the domain: a stop reader, then its WorkerStatus.
struct FakeBridge {
  FakeBridge(int domain, const std::string& worker_id, const std::string& experiment)
      : participant(domain, "estop-test/" + worker_id),
        stops(participant, topics::kEmergencyStop, TopicClass::kState),
        status(participant, topics::kWorkerStatus, TopicClass::kWorker) {
    arl::dds::WorkerStatus s;
    s.worker_id(worker_id);
    s.experiment_id(experiment);
    s.kind(WORKER_HARDWARE);
    status.write(s);
  }
  // The reasons of the stops received so far.
  std::string received() {
    for (const auto& s : stops.take()) {
      if (s.valid()) got += s.data.experiment_id() + ":" + s.data.reason() + ";";
    }
    return got;
  }
  Participant participant;
  Reader<arl::dds::EmergencyStop> stops;
  Writer<arl::dds::WorkerStatus> status;
  std::string got;
};

TEST(EmergencyStopTest, WaitsForTheExperimentsOwnBridgeThoughAnotherMatchedFirst) {
  const int domain = 120 + static_cast<int>(getpid() % 40);
  FakeBridge other(domain, "other-hw", "other-experiment");
  std::unique_ptr<FakeBridge> mine;
  std::thread late([&] {  // joins 300 ms after the command started
    std::this_thread::sleep_for(300ms);
    mine = std::make_unique<FakeBridge>(domain, "mine-hw", "mine");
  });
  Participant cmd(domain, "estop-test/arl-estop");
  const EmergencyStopReport report =
      publishEmergencyStop(cmd, "mine", "arl estop", "hand in the cell", 5s);
  late.join();
  ASSERT_EQ(report.heard.size(), 1u);
  EXPECT_EQ(report.heard[0], "mine-hw");
  EXPECT_TRUE(report.unheard.empty());
  EXPECT_GE(report.readers, 2);
  // Acknowledged means delivered: the sample is in the late bridge's reader now.
  EXPECT_EQ(mine->received(), "mine:hand in the cell;");
  // The other experiment's bridge received it too (each bridge filters by experiment id), but
  // it is not reported as one of this experiment's.
  EXPECT_EQ(other.received(), "mine:hand in the cell;");
}

TEST(EmergencyStopTest, ABridgeThatNeverMatchesIsReportedUnheard) {
  const int domain = 120 + static_cast<int>((getpid() + 20) % 40);
  // A WorkerStatus from a participant with no stop reader: announced, never reachable.
  Participant p(domain, "estop-test/no-reader");
  Writer<arl::dds::WorkerStatus> status(p, topics::kWorkerStatus, TopicClass::kWorker);
  arl::dds::WorkerStatus s;
  s.worker_id("deaf-hw");
  s.experiment_id("");  // serves any experiment: every stop concerns it
  s.kind(WORKER_HARDWARE);
  status.write(s);
  Participant cmd(domain, "estop-test/arl-estop");
  const auto t0 = std::chrono::steady_clock::now();
  const EmergencyStopReport report = publishEmergencyStop(cmd, "mine", "arl estop", "test", 2s);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 2s);  // waited to the time-out for it
  EXPECT_TRUE(report.heard.empty());
  ASSERT_EQ(report.unheard.size(), 1u);
  EXPECT_EQ(report.unheard[0], "deaf-hw");
}

}  // namespace
}  // namespace arl::dds
