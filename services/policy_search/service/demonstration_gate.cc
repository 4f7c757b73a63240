#include "services/policy_search/service/demonstration_gate.h"

namespace arl {

std::string DemonstrationGate::admit(const std::string& expert, Clock::time_point now) {
  if (limits_.per_minute <= 0) return "demonstrations are turned off for this experiment";
  Expert& e = experts_[expert];
  while (!e.admitted.empty() && now - e.admitted.front() >= std::chrono::minutes(1)) {
    e.admitted.pop_front();
  }
  std::string why;
  if (e.outstanding >= limits_.outstanding_per_expert) {
    why = "your previous demonstration is still running; wait for it";
  } else if (static_cast<int>(e.admitted.size()) >= limits_.per_minute) {
    const auto wait = std::chrono::duration_cast<std::chrono::seconds>(
                          e.admitted.front() + std::chrono::minutes(1) - now)
                          .count();
    why = "at most " + std::to_string(limits_.per_minute) +
          " demonstrations per minute per expert; the next in " + std::to_string(wait + 1) + " s";
  } else if (total_ >= limits_.outstanding_total) {
    why = "the workers are busy with " + std::to_string(total_) +
          " demonstrations for other experts; ask again shortly";
  }
  if (!why.empty()) {
    // An expert id seen only in refusals is not kept (ids from the wire are not a memory leak).
    if (e.admitted.empty() && e.outstanding == 0) experts_.erase(expert);
    return why;
  }
  e.admitted.push_back(now);
  ++e.outstanding;
  ++total_;
  return "";
}

void DemonstrationGate::finished(const std::string& expert) {
  const auto it = experts_.find(expert);
  if (it == experts_.end() || it->second.outstanding == 0) return;
  --it->second.outstanding;
  --total_;
}

}  // namespace arl
