// Publishing an emergency stop (idl/arl.idl EmergencyStop) from any ARL process: the policy
// service, an expert client or `arl estop`. arl-hw-bridge subscribes and stops its robot.
#pragma once

#include <chrono>
#include <string>

#include "services/common/dds/participant.h"

namespace arl::dds {

// Writes the stop and waits (up to `timeout`) for at least one reader to have matched, so the
// sample is not lost to discovery; returns whether a reader (a bridge) was matched.
bool publishEmergencyStop(Participant& participant, const std::string& experiment_id,
                          const std::string& source, const std::string& reason,
                          std::chrono::milliseconds timeout);

}  // namespace arl::dds
