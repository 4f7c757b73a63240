// A rollout worker outlives the experiments it serves (a pool on a lab's domain, bench/soak.sh):
// once an experiment's results are delivered, the worker's result writer must hold nothing of
// them. Each result is an instance of its own, and Fast DDS 2.9.1 keeps a writer's instance until
// it is unregistered; the soak measured 1.7 kB a rollout, and the 100001st result would not have
// been sent. Real participants in this process, the real RolloutWorker loop.
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>

#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"
#include "services/common/shutdown.h"
#include "sim/worker/rollout_worker.h"

namespace arl {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

TEST(RolloutWorkerTest, AWorkerHoldsNothingOfTheResultsItDelivered) {
  clearShutdownRequest();
  // The worker and the policy are separate processes: take the transport, not the in-process
  // shortcut.
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  const int domain = 180 + static_cast<int>(getpid() % 20);
  dds::Participant worker_side(domain, "rw-worker");
  RolloutWorker worker(worker_side, "rw-1", "", arl::dds::WORKER_SIM, {"via_point"},
                       [](const Task&, const arl::dds::RolloutRequest& r) {
                         Rollout out;
                         out.outcome = Eigen::VectorXd::Constant(2, static_cast<double>(r.seed()));
                         return out;
                       });
  std::thread loop([&] { worker.run(); });
  // One experiment's policy service: sends `n` requests and takes every result. It waits for the
  // worker's unregistrations too, or (as an arl-policy that has all it needs) leaves at once.
  const auto experiment = [&](const std::string& id, int n, bool wait_for_unregistrations) {
    dds::Participant policy(domain, "rw-policy-" + id);
    dds::Writer<arl::dds::RolloutRequest> requests(policy, topics::kRolloutRequest,
                                                   dds::TopicClass::kWork);
    dds::Reader<arl::dds::RolloutResult> results(policy, topics::kRolloutResult,
                                                 dds::TopicClass::kWork);
    ASSERT_TRUE(requests.waitForReaders(1, 10s));
    ASSERT_TRUE(results.waitForWriters(1, 10s));
    for (int e = 0; e < n; ++e) {
      arl::dds::RolloutRequest r;
      r.experiment_id(id);
      r.episode_id(static_cast<std::uint64_t>(e));
      r.worker_id("rw-1");
      r.task_config("via_point { }");
      r.seed(1000 + static_cast<std::uint64_t>(e));
      ASSERT_TRUE(requests.write(r));
    }
    std::set<std::uint64_t> delivered;
    int unregistered = 0;
    const auto done = [&] {
      return static_cast<int>(delivered.size()) == n &&
             (!wait_for_unregistrations || unregistered == n);
    };
    for (const auto deadline = Clock::now() + 20s; !done() && Clock::now() < deadline;) {
      results.wait(20ms);
      for (const auto& s : results.take()) {
        if (!s.valid()) {
          ++unregistered;
          continue;
        }
        EXPECT_EQ(s.data.outcome(), std::vector<double>(2, 1000.0 + s.data.episode_id()));
        EXPECT_TRUE(delivered.insert(s.data.episode_id()).second) << s.data.episode_id();
      }
    }
    EXPECT_EQ(static_cast<int>(delivered.size()), n) << id;
    if (wait_for_unregistrations) {
      EXPECT_EQ(unregistered, n) << id << ": the worker did not unregister every delivered result";
    }
  };
  experiment("rw-exp", 60, true);
  experiment("rw-exp2", 60, false);
  // The unregistrations' acknowledgements reach the worker within a heartbeat or two.
  std::this_thread::sleep_for(1s);
  requestShutdown();
  loop.join();
  clearShutdownRequest();
  // Neither experiment's results nor their unregistrations are kept. (Whether an instance is
  // still registered cannot be asked: DataWriter::lookup_instance is not implemented in Fast DDS
  // 2.9.1; an unregistration that was delivered and acknowledged has released it.)
  EXPECT_EQ(worker.clearHeldResults(), 0u)
      << "results or unregistrations kept in the writer's history";
}

}  // namespace
}  // namespace arl
