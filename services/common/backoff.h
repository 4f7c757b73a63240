// How long to wait before a participant is replaced again (--replace-after): Fast DDS 2.9.1 at
// times never completes the discovery of a pair of participants (DEPLOY "DDS Security": the
// start-up stall), and a new participant is discovered afresh. The first wait is the option's;
// each replacement doubles it, up to `max_factor` times the first, so that a peer that is simply
// not running yet costs a few lines an hour, not one every ten seconds.
#pragma once

#include <algorithm>
#include <chrono>

namespace arl {

class Backoff {
 public:
  using Duration = std::chrono::milliseconds;
  explicit Backoff(Duration first, int max_factor = 16)
      : first_(first), limit_(first * max_factor), wait_(first) {}

  Duration wait() const { return wait_; }
  // Another replacement: the next wait is twice as long (at most the limit).
  void lengthen() { wait_ = std::min(wait_ * 2, limit_); }
  // The peer was found: the next absence is waited for from the first wait again.
  void reset() { wait_ = first_; }

 private:
  Duration first_;
  Duration limit_;
  Duration wait_;
};

}  // namespace arl
