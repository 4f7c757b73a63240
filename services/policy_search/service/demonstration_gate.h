// What one expert may cost in demonstrations (Table I's "demonstrate the corresponding
// trajectory", on request): at most one outstanding request per expert, at most so many per
// minute, and at most so many outstanding in all. A demonstration occupies a worker (on a robot
// bridge: the robot), so a client that asks in a loop must not take the workers from learning.
// Plain C++ (no DDS, no clock of its own), so that it is unit-tested with made-up times.
#pragma once

#include <chrono>
#include <deque>
#include <map>
#include <string>

namespace arl {

struct DemonstrationLimits {
  int per_minute = 6;  // per expert, over any 60 s; 0: demonstrations are off
  int outstanding_per_expert = 1;
  int outstanding_total = 4;  // over every expert
};

class DemonstrationGate {
 public:
  using Clock = std::chrono::steady_clock;
  explicit DemonstrationGate(DemonstrationLimits limits) : limits_(limits) {}
  // Why `expert`'s request at `now` is refused, in words; empty: admitted (and counted as
  // outstanding until finished()).
  std::string admit(const std::string& expert, Clock::time_point now);
  // The expert's outstanding demonstration was answered (done or failed).
  void finished(const std::string& expert);
  int outstanding() const { return total_; }

 private:
  struct Expert {
    std::deque<Clock::time_point> admitted;  // within the last minute
    int outstanding = 0;
  };
  DemonstrationLimits limits_;
  std::map<std::string, Expert> experts_;
  int total_ = 0;
};

}  // namespace arl
