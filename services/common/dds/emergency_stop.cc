#include "services/common/dds/emergency_stop.h"

#include <algorithm>
#include <map>
#include <thread>

#include "services/common/dds/topics.h"

namespace arl::dds {

EmergencyStopButton::EmergencyStopButton(Participant& participant, std::string experiment_id,
                                         std::string source)
    : writer_(participant, topics::kEmergencyStop, TopicClass::kState, &readers_),
      experiment_id_(std::move(experiment_id)),
      source_(std::move(source)) {}

EmergencyStopButton::~EmergencyStopButton() { writer_.raw()->set_listener(nullptr); }

void EmergencyStopButton::publish(const std::string& reason) {
  arl::dds::EmergencyStop s;
  s.experiment_id(experiment_id_);
  s.source(source_);
  s.reason(reason);
  writer_.write(s);
}

bool EmergencyStopButton::acknowledged(std::chrono::milliseconds timeout) {
  const auto secs = std::chrono::duration_cast<std::chrono::seconds>(timeout);
  const auto nanos = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout - secs);
  return writer_.raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
             static_cast<int32_t>(secs.count()), static_cast<uint32_t>(nanos.count()))) ==
         ReturnCode_t::RETCODE_OK;
}

int EmergencyStopButton::press(const std::string& reason, std::chrono::milliseconds timeout) {
  const int matched = writer_.matched();
  publish(reason);
  // TRANSIENT_LOCAL keeps the stop for late joiners only while this writer lives: make sure the
  // matched bridges have it before the caller (often a process about to exit) goes on.
  acknowledged(timeout);
  return matched;
}

EmergencyStopReport publishEmergencyStop(Participant& participant, const std::string& experiment_id,
                                         const std::string& source, const std::string& reason,
                                         std::chrono::milliseconds timeout,
                                         std::chrono::milliseconds discovery) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  EmergencyStopButton button(participant, experiment_id, source);
  Reader<arl::dds::WorkerStatus> status(participant, topics::kWorkerStatus, TopicClass::kWorker);
  button.publish(reason);  // first: every bridge already matched stops now

  struct Bridge {
    std::string worker_id;
    ParticipantId participant;
  };
  std::map<eprosima::fastrtps::rtps::InstanceHandle_t, Bridge> bridges;
  const auto all_reached = [&] {
    return std::all_of(bridges.begin(), bridges.end(),
                       [&](const auto& b) { return button.reaches(b.second.participant); });
  };
  for (;;) {
    for (const auto& s : status.take()) {
      if (!s.valid()) {  // the worker left (disposed, or its liveliness lost)
        bridges.erase(s.info.instance_handle);
        continue;
      }
      const std::string& serves = s.data.experiment_id();
      if (s.data.kind() != arl::dds::WORKER_HARDWARE) continue;
      if (!experiment_id.empty() && !serves.empty() && serves != experiment_id) continue;
      bridges[s.info.instance_handle] = Bridge{s.data.worker_id(), participantOf(s.info)};
    }
    const auto now = Clock::now();
    if (now - start >= timeout) break;
    if (now - start >= discovery && !bridges.empty() && all_reached()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
      timeout - (Clock::now() - start));
  const bool acked = button.acknowledged(std::max(left, std::chrono::milliseconds(500)));
  EmergencyStopReport report;
  report.readers = button.bridges();
  for (const auto& [handle, b] : bridges) {
    (acked && button.reaches(b.participant) ? report.heard : report.unheard).push_back(b.worker_id);
  }
  std::sort(report.heard.begin(), report.heard.end());
  std::sort(report.unheard.begin(), report.unheard.end());
  return report;
}

}  // namespace arl::dds
