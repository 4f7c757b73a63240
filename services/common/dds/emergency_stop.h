// The emergency stop (idl/arl.idl EmergencyStop) as any ARL process presses it: the policy
// service when its experiment fails or is interrupted, an expert client (the page's button, the
// terminal's `!`) and `arl estop`. arl-hw-bridge subscribes and stops its robot at once.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "services/common/dds/participant.h"
#include "services/common/dds/sender.h"

namespace arl::dds {

// A button wired in advance: the writer exists from construction, so by the time it is pressed
// the bridges have been discovered and the stop is not lost to discovery.
class EmergencyStopButton {
 public:
  EmergencyStopButton(Participant& participant, std::string experiment_id, std::string source);
  ~EmergencyStopButton();
  EmergencyStopButton(const EmergencyStopButton&) = delete;
  EmergencyStopButton& operator=(const EmergencyStopButton&) = delete;

  // Publishes the stop and waits (up to `timeout`) until every matched bridge has acknowledged
  // it. Returns the number of bridges (readers, of any experiment on the domain: each filters by
  // experiment id) that were matched when it was pressed.
  int press(const std::string& reason, std::chrono::milliseconds timeout);
  // Publishes the stop without waiting; a bridge matched later still gets it (TRANSIENT_LOCAL)
  // for as long as this button lives.
  void publish(const std::string& reason);
  // Whether every matched bridge has acknowledged what was published, within `timeout`.
  bool acknowledged(std::chrono::milliseconds timeout);
  int bridges() const { return writer_.matched(); }
  bool waitForBridges(int count, std::chrono::milliseconds timeout) {
    return writer_.waitForReaders(count, timeout);
  }
  // Whether a stop reader of participant `p` (a bridge's) is matched.
  bool reaches(const ParticipantId& p) { return readers_.participantMatched(p); }

 private:
  MatchedReaders readers_;  // before writer_: the writer reports its matches to it from birth
  Writer<arl::dds::EmergencyStop> writer_;
  std::string experiment_id_, source_;
};

// What `arl estop` achieved: the bridges serving the experiment (announced by their
// WorkerStatus on the domain) that acknowledged the stop, and those that had not by the time-out.
struct EmergencyStopReport {
  std::vector<std::string> heard, unheard;
  int readers = 0;  // stop readers matched in all, bridges of other experiments included
};

// `arl estop`: a button made on the spot. The stop is published at once; the call then stays
// (at least `discovery`, at most `timeout`) until every bridge of the experiment that has
// announced itself has matched and acknowledged it: a bridge discovered after a bridge of
// another experiment must not be left out (it once was, when the first match was taken as
// enough and the process exited with its TRANSIENT_LOCAL sample).
EmergencyStopReport publishEmergencyStop(Participant& participant, const std::string& experiment_id,
                                         const std::string& source, const std::string& reason,
                                         std::chrono::milliseconds timeout,
                                         std::chrono::milliseconds discovery =
                                             std::chrono::milliseconds(1000));

}  // namespace arl::dds
