#include "services/reward_model/service/sender_budget.h"

#include <algorithm>

namespace arl {

bool SenderBudget::allow(const std::string& sender, Clock::time_point now) {
  auto [it, fresh] = buckets_.try_emplace(sender, Bucket{burst_, now});
  Bucket& b = it->second;
  if (!fresh) {
    b.tokens =
        std::min(burst_, b.tokens + rate_ * std::chrono::duration<double>(now - b.last).count());
    b.last = now;
  }
  if (b.tokens >= 1.0) {
    b.tokens -= 1.0;
    return true;
  }
  ++dropped_;
  return false;
}

std::uint64_t SenderBudget::takeDropped() {
  const std::uint64_t n = dropped_;
  dropped_ = 0;
  return n;
}

}  // namespace arl
