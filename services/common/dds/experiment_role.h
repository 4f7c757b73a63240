// One policy service and one reward service per experiment on a domain. A second `arl-policy
// --experiment same` (or `arl-reward`, or `arl run`) used to run alongside the first, and the
// application checks refused its messages one by one, in dozens of lines. Each service now
// looks, at start, for a live participant holding its role of the experiment
// (idl/arl.idl ExperimentHolder), is refused in one sentence naming it when there is one, and
// otherwise announces itself for the next one to see.
#pragma once

#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"

namespace arl::dds {

// The role is held by another live participant: the service must not start.
class ExperimentTaken : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ExperimentRole {
 public:
  // Starts listening at once (discovery takes a moment, which the caller's own start-up covers).
  ExperimentRole(Participant& participant, std::string experiment_id, std::string role);

  // Waits until `window` has passed since construction, then throws ExperimentTaken naming the
  // other live participant holding the role and since when, if there is one. Discovery on a
  // loaded machine can outlast the window: a participant named as a holder
  // (holderParticipantName) whose announcement has not arrived is waited for, up to `lease`, and
  // so is a holder that has just died (its lease running out). Returns early when the process is
  // asked to stop.
  void refuseIfHeld(std::chrono::milliseconds window = std::chrono::milliseconds(1000),
                    std::chrono::milliseconds lease = std::chrono::milliseconds(3500));
  // refuseIfHeld, then announces this participant as the holder (for as long as it lives).
  void claim(std::chrono::milliseconds window = std::chrono::milliseconds(1000),
             std::chrono::milliseconds lease = std::chrono::milliseconds(3500));

  // The live holder of the role other than this participant, if any.
  std::optional<arl::dds::ExperimentHolder> otherHolder();

 private:
  // Discovered participants named as holders of the role, this one excepted.
  int namedHolders() const;

  Participant& participant_;
  std::string experiment_id_;
  std::string role_;
  std::chrono::steady_clock::time_point created_;
  Reader<arl::dds::ExperimentHolder> reader_;
  std::optional<Writer<arl::dds::ExperimentHolder>> writer_;  // once claimed
  struct Seen {
    arl::dds::ExperimentHolder holder;
    bool alive = true;
  };
  std::map<fd::InstanceHandle_t, Seen> seen_;  // one instance per holder
  std::set<fd::InstanceHandle_t> heard_;       // every live holder heard, of any experiment
};

// The DDS participant name of a service holding `role` ("policy", "reward") of an experiment:
// "arl-policy/e1". A look for holders waits on a participant of that name while its
// announcement is on its way.
std::string holderParticipantName(const std::string& role, const std::string& experiment_id);

// "arl-reward/e1 (pid 12 on host-a), since 2026-12-21 13:40:02 UTC": a holder, for a sentence.
std::string describeHolder(const arl::dds::ExperimentHolder& h);

}  // namespace arl::dds
