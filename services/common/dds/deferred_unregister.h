// Instances a long-lived writer is done with, unregistered once it is safe to. A process that
// outlives experiments (a worker pool, the policy's request writer, the programmed expert) writes
// one DDS instance per result, request or rating, and Fast DDS 2.9.1 keeps a writer's instance
// until it is unregistered: the soak measured 1.7 kB a rollout, and find_or_add_key refuses the
// instance after max_instances (100 000), so the 100001st sample would not be sent at all.
// Unregistering right after the write is no cure: when an unregistration is acknowledged, Fast
// DDS 2.9.1 removes the instance's earlier changes with it, inside the reverse walk that notifies
// acknowledged changes (StatefulWriter::check_acked_status); the walk then skips changes, which
// stay in the history for ever, or removes a newer one not yet acknowledged. Once everything
// written has been acknowledged, the data is gone and each unregistration is its instance's
// only change: so the keys wait here until then.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "services/common/dds/participant.h"

namespace arl::dds {

template <class T>
class DeferredUnregister {
 public:
  // `key`: a sample whose key fields name the instance (the others are not sent).
  void add(T key) { keys_.push_back(std::move(key)); }
  // Unregisters the instances added so far from `writer` if every matched reader has
  // acknowledged every sample it wrote, or at once with `force` (the writer is going: what it
  // still holds goes with it). Returns how many were unregistered. Never waits.
  std::size_t release(Writer<T>& writer, bool force = false) {
    if (keys_.empty() || (!force && !writer.acknowledged())) return 0;
    for (const T& key : keys_) writer.unregister(key);
    const std::size_t n = keys_.size();
    keys_.clear();
    return n;
  }
  // The writer was replaced (a new participant): its instances went with it.
  void forget() { keys_.clear(); }
  bool empty() const { return keys_.empty(); }

 private:
  std::vector<T> keys_;
};

}  // namespace arl::dds
