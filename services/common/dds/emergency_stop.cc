#include "services/common/dds/emergency_stop.h"

#include <thread>

#include "services/common/dds/topics.h"

namespace arl::dds {

bool publishEmergencyStop(Participant& participant, const std::string& experiment_id,
                          const std::string& source, const std::string& reason,
                          std::chrono::milliseconds timeout) {
  Writer<arl::dds::EmergencyStop> writer(participant, topics::kEmergencyStop, TopicClass::kState);
  const bool matched = writer.waitForReaders(1, timeout);
  arl::dds::EmergencyStop s;
  s.experiment_id(experiment_id);
  s.source(source);
  s.reason(reason);
  writer.write(s);
  // TRANSIENT_LOCAL keeps it for late joiners only while this writer lives; give the matched
  // readers time to receive it before the writer goes away.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  return matched;
}

}  // namespace arl::dds
