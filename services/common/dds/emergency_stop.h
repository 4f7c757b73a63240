// The emergency stop (idl/arl.idl EmergencyStop) as any ARL process presses it: the policy
// service when its experiment fails or is interrupted, an expert client (the page's button, the
// terminal's `!`) and `arl estop`. arl-hw-bridge subscribes and stops its robot at once.
#pragma once

#include <chrono>
#include <string>

#include "services/common/dds/participant.h"

namespace arl::dds {

// A button wired in advance: the writer exists from construction, so by the time it is pressed
// the bridges have been discovered and the stop is not lost to discovery.
class EmergencyStopButton {
 public:
  EmergencyStopButton(Participant& participant, std::string experiment_id, std::string source);
  // Publishes the stop and waits (up to `timeout`) until every matched bridge has acknowledged
  // it. Returns the number of bridges (readers, of any experiment on the domain: each filters by
  // experiment id) that were matched when it was pressed.
  int press(const std::string& reason, std::chrono::milliseconds timeout);
  int bridges() const { return writer_.matched(); }
  bool waitForBridges(int count, std::chrono::milliseconds timeout) {
    return writer_.waitForReaders(count, timeout);
  }

 private:
  Writer<arl::dds::EmergencyStop> writer_;
  std::string experiment_id_, source_;
};

// `arl estop`: a button made on the spot, which first waits (up to `timeout`) for a reader to
// match; returns whether one did.
bool publishEmergencyStop(Participant& participant, const std::string& experiment_id,
                          const std::string& source, const std::string& reason,
                          std::chrono::milliseconds timeout);

}  // namespace arl::dds
