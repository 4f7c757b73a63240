#include "services/common/dds/emergency_stop.h"

#include <thread>

#include "services/common/dds/topics.h"

namespace arl::dds {

EmergencyStopButton::EmergencyStopButton(Participant& participant, std::string experiment_id,
                                         std::string source)
    : writer_(participant, topics::kEmergencyStop, TopicClass::kState),
      experiment_id_(std::move(experiment_id)),
      source_(std::move(source)) {}

int EmergencyStopButton::press(const std::string& reason, std::chrono::milliseconds timeout) {
  const int matched = writer_.matched();
  arl::dds::EmergencyStop s;
  s.experiment_id(experiment_id_);
  s.source(source_);
  s.reason(reason);
  writer_.write(s);
  // TRANSIENT_LOCAL keeps the stop for late joiners only while this writer lives: make sure the
  // matched bridges have it before the caller (often a process about to exit) goes on.
  const auto secs = std::chrono::duration_cast<std::chrono::seconds>(timeout);
  const auto nanos = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout - secs);
  writer_.raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
      static_cast<int32_t>(secs.count()), static_cast<uint32_t>(nanos.count())));
  return matched;
}

bool publishEmergencyStop(Participant& participant, const std::string& experiment_id,
                          const std::string& source, const std::string& reason,
                          std::chrono::milliseconds timeout) {
  EmergencyStopButton button(participant, experiment_id, source);
  const bool matched = button.waitForBridges(1, timeout);
  button.press(reason, timeout);
  return matched;
}

}  // namespace arl::dds
