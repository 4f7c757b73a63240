#include "services/common/dds/experiment_role.h"

#include <unistd.h>

#include <ctime>
#include <thread>

#include "services/common/dds/sender.h"
#include "services/common/shutdown.h"

namespace arl::dds {

namespace {

using namespace std::chrono_literals;

std::string hostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

std::string utcTime(long long unix_ns) {
  const std::time_t t = static_cast<std::time_t>(unix_ns / 1000000000LL);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

// A name from the wire, shown in a sentence: bounded, printable.
std::string shown(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 80)) out += (c >= 32 && c < 127) ? c : '?';
  return out;
}

}  // namespace

ExperimentRole::ExperimentRole(Participant& participant, std::string experiment_id,
                               std::string role)
    : participant_(participant),
      experiment_id_(std::move(experiment_id)),
      role_(std::move(role)),
      created_(std::chrono::steady_clock::now()),
      reader_(participant, topics::kExperimentHolder, TopicClass::kState) {}

std::optional<arl::dds::ExperimentHolder> ExperimentRole::otherHolder() {
  ParticipantId self{};
  const auto& prefix = participant_.get()->guid().guidPrefix.value;
  for (std::size_t i = 0; i < self.size(); ++i) self[i] = prefix[i];
  for (const auto& r : reader_.take()) {
    if (!r.valid()) {
      // Its writer is gone (the holder exited, or its lease ran out).
      if (auto s = seen_.find(r.info.instance_handle); s != seen_.end()) s->second.alive = false;
      heard_.erase(r.info.instance_handle);
      continue;
    }
    heard_.insert(r.info.instance_handle);  // any holder's, this participant's own included
    if (participantOf(r.info) == self || r.data.experiment_id() != experiment_id_ ||
        r.data.role() != role_) {
      continue;
    }
    seen_[r.info.instance_handle] = Seen{r.data, true};
  }
  for (const auto& [k, s] : seen_) {
    if (s.alive) return s.holder;
  }
  return std::nullopt;
}

std::string holderParticipantName(const std::string& role, const std::string& experiment_id) {
  return "arl-" + role + "/" + experiment_id;
}

int ExperimentRole::namedHolders() const {
  const std::string name = holderParticipantName(role_, experiment_id_);
  int n = 0;
  // Fast DDS lists this participant too.
  for (const std::string& p : participant_.get()->get_participant_names()) n += p == name;
  return participant_.name() == name ? n - 1 : n;
}

std::string describeHolder(const arl::dds::ExperimentHolder& h) {
  return shown(h.participant()) + " (pid " + std::to_string(h.pid()) + " on " + shown(h.host()) +
         "), since " + utcTime(h.since_unix_ns());
}

void ExperimentRole::refuseIfHeld(std::chrono::milliseconds window,
                                  std::chrono::milliseconds lease) {
  while (std::chrono::steady_clock::now() - created_ < window) {
    if (shutdownRequested()) return;  // stopped while looking
    std::this_thread::sleep_for(20ms);
  }
  std::optional<arl::dds::ExperimentHolder> other = otherHolder();
  // Holders whose announcement has not arrived yet (a loaded machine): the endpoint matched but
  // no sample, or only the participant discovered, under a holder's name. Wait for them.
  const auto unheard = [this] {
    fd::SubscriptionMatchedStatus s;
    reader_.raw()->get_subscription_matched_status(s);
    return s.current_count > static_cast<int>(heard_.size()) || namedHolders() > 0;
  };
  const auto patience = std::chrono::steady_clock::now() + lease;
  while (!other && unheard() && std::chrono::steady_clock::now() < patience &&
         !shutdownRequested()) {
    std::this_thread::sleep_for(20ms);
    other = otherHolder();
  }
  // A holder that died just now is still announced until its lease ends: wait for that.
  const auto until = std::chrono::steady_clock::now() + lease;
  while (other && std::chrono::steady_clock::now() < until && !shutdownRequested()) {
    std::this_thread::sleep_for(50ms);
    other = otherHolder();
  }
  if (other) {
    throw ExperimentTaken("experiment '" + experiment_id_ +
                          "' is already running on this DDS domain: its " +
                          (role_ == "reward" ? "reward-model" : "policy") + " service is " +
                          describeHolder(*other) + "; stop it first, or give another --experiment");
  }
}

void ExperimentRole::claim(std::chrono::milliseconds window, std::chrono::milliseconds lease) {
  refuseIfHeld(window, lease);
  if (shutdownRequested()) return;  // nothing to announce
  writer_.emplace(participant_, topics::kExperimentHolder, TopicClass::kState);
  arl::dds::ExperimentHolder me;
  me.experiment_id(experiment_id_);
  me.role(role_);
  me.participant(participant_.name());
  me.host(hostName());
  me.pid(static_cast<long long>(getpid()));
  me.since_unix_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count());
  writer_->write(me);
}

}  // namespace arl::dds
