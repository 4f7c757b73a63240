// Bounds what one sender of ratings can cost arl-reward. A flood of bad ratings (20 000 repeats
// of one query id) would otherwise cost an acknowledgement each, written RELIABLE/KEEP_ALL, and
// slow the iteration it arrives in. Each sender (a DDS writer) has a token bucket for the
// ratings that are rejected: within it they are acknowledged with their reason, beyond it they
// are dropped unacknowledged and counted. Accepted ratings (at most one per query) never wait.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>

namespace arl {

class SenderBudget {
 public:
  using Clock = std::chrono::steady_clock;
  SenderBudget(double per_second, double burst) : rate_(per_second), burst_(burst) {}

  // Takes one token from `sender`'s bucket; false (and counted) when it is empty.
  bool allow(const std::string& sender, Clock::time_point now);
  // Ratings dropped since the last call, over all senders.
  std::uint64_t takeDropped();

 private:
  struct Bucket {
    double tokens = 0.0;
    Clock::time_point last;
  };
  double rate_;
  double burst_;
  std::map<std::string, Bucket> buckets_;
  std::uint64_t dropped_ = 0;
};

}  // namespace arl
