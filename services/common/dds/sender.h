// Who sent a DDS sample (issue 11): the writer's GUID, from the sample's publication handle,
// and the participant the writer belongs to (the GUID's 12-byte prefix). Services record these
// at discovery and accept a message only from the participant that holds the role it claims.
// Without DDS Security a participant's GUID is not authenticated, but it is not chosen per
// message either: an impostor on another participant cannot write as this one's writers.
#pragma once

#include <array>
#include <mutex>
#include <optional>
#include <set>

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace arl::dds {

using ParticipantId = std::array<unsigned char, 12>;
using WriterId = std::array<unsigned char, 16>;

// Fast DDS's publication handle is the writer's GUID: the participant prefix, then the entity id.
inline WriterId writerOf(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  WriterId w{};
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = handle.value[i];
  return w;
}
inline ParticipantId participantOf(const WriterId& w) {
  ParticipantId p{};
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = w[i];
  return p;
}
inline ParticipantId participantOf(const eprosima::fastdds::dds::SampleInfo& info) {
  return participantOf(writerOf(info.publication_handle));
}

// The writers a reader has matched, recorded at discovery (Fast DDS 2.9's
// DataReader::get_matched_publications is a stub returning RETCODE_UNSUPPORTED). A writer
// matched before the listener was attached (the reader's first moments) is learned from its
// first sample: known() says whether every current match has been seen.
class MatchedWriters : public eprosima::fastdds::dds::DataReaderListener {
 public:
  // Given to the reader at its creation (Reader's `listener`), then bound to it: no match is
  // missed. (Attached later, a writer matched during the reader's creation is never recorded,
  // and participantMatched() is false for it: a SenderPin then dropped a live holder and the
  // policy service waited for rewards forever.)
  MatchedWriters() = default;
  void bind(eprosima::fastdds::dds::DataReader* reader) { reader_ = reader; }
  // Attached to an existing reader: a match before this is learned from its first sample.
  explicit MatchedWriters(eprosima::fastdds::dds::DataReader* reader) : reader_(reader) {
    reader_->set_listener(this, eprosima::fastdds::dds::StatusMask::subscription_matched());
  }
  ~MatchedWriters() override {
    if (reader_) reader_->set_listener(nullptr);
  }
  MatchedWriters(const MatchedWriters&) = delete;
  MatchedWriters& operator=(const MatchedWriters&) = delete;

  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const WriterId w = writerOf(s.last_publication_handle);
    if (s.current_count_change > 0) writers_.insert(w);
    if (s.current_count_change < 0) writers_.erase(w);
  }
  // Whether `w` is matched now. A writer not recorded counts as matched only while fewer writers
  // are recorded than the reader has matched (one the listener missed); it is recorded then.
  bool matched(const WriterId& w) {
    eprosima::fastdds::dds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    std::lock_guard<std::mutex> lock(mutex_);
    if (writers_.count(w)) return true;
    if (static_cast<int>(writers_.size()) >= s.current_count) return false;
    writers_.insert(w);
    return true;
  }
  // Whether a writer of participant `p` is matched now.
  bool participantMatched(const ParticipantId& p) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const WriterId& w : writers_) {
      if (participantOf(w) == p) return true;
    }
    return false;
  }

 private:
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  std::set<WriterId> writers_;
};

// The one participant allowed to send a kind of message for an experiment (the policy service's
// RewardRequests to the reward service; the reward service, known by its ModelStatus, whose
// RewardReplies the policy takes): the first that sends one, for as long as one of its writers
// on the reader stays matched. When it
// has left (exited, or its lease ran out), the next sender takes its place: a restarted service
// resumes. Without DDS Security this does not stop an impostor that speaks first, but it stops
// one racing a live service, and its refusals are counted.
class SenderPin {
 public:
  explicit SenderPin(MatchedWriters& writers) : writers_(writers) {}
  // Whether `from` may send: it holds the pin, or takes it (nobody holds it). Another sender
  // while the holder lives is remembered as the next holder: a service restarted before the
  // lease of its dead predecessor ran out takes over as soon as it does, without sending again.
  bool admits(const ParticipantId& from) {
    settle();
    if (!held_) held_ = from;
    if (*held_ != from) next_ = from;
    return *held_ == from;
  }
  // Whether `from` holds it now (never takes it); whether anyone does.
  bool holds(const ParticipantId& from) {
    settle();
    return held_ && *held_ == from;
  }
  bool known() {
    settle();
    return held_.has_value();
  }

 private:
  // The holder left (none of its writers matched): the last other sender takes its place.
  void settle() {
    if (held_ && !writers_.participantMatched(*held_)) {
      held_ = next_;
      next_.reset();
    }
  }
  MatchedWriters& writers_;
  std::optional<ParticipantId> held_, next_;
};

// The participants whose readers a writer has matched: the listener given to the writer at its
// creation (Writer's `listener`), so that no match is missed.
class MatchedReaders : public eprosima::fastdds::dds::DataWriterListener {
 public:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const WriterId r = writerOf(s.last_subscription_handle);  // a reader's GUID, same layout
    if (s.current_count_change > 0) readers_.insert(r);
    if (s.current_count_change < 0) readers_.erase(r);
  }
  // Whether a reader of participant `p` is matched now.
  bool participantMatched(const ParticipantId& p) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const WriterId& r : readers_) {
      if (participantOf(r) == p) return true;
    }
    return false;
  }

 private:
  std::mutex mutex_;
  std::set<WriterId> readers_;
};

}  // namespace arl::dds
