// What a service checks of an incoming DDS message before it uses any of it (issue 9, point 6):
// one function per message type, pure (no DDS entities, no state), so that the services and the
// libFuzzer target (fuzz/dds_messages_fuzz.cc) run the very same code. A problem comes back as
// a message naming the field and the values, ready for the sender's reply or the log.
#pragma once

#include <cstddef>
#include <string>

#include "arl.h"

namespace arl {

inline constexpr std::size_t kMaxIdLength = 256;               // worker, expert, experiment ids
inline constexpr std::size_t kMaxEpisodesPerRequest = 100000;  // one RewardRequest

// An id (`what` names it in the message) of at most kMaxIdLength characters and no NUL; empty
// if so. Emptiness is the caller's rule.
std::string idFormProblem(const char* what, const std::string& id);

// arl-reward, a RewardRequest for a task whose outcomes have `outcome_dim` values: the
// sequences agree in length, the count is bounded, every outcome is finite. Throws
// std::invalid_argument naming what is wrong (the service sends it back as the reply's error).
void checkRewardRequest(const arl::dds::RewardRequest& request, int outcome_dim);

// The policy service's dispatcher, a RolloutResult that is not an error report: its outcome
// has `outcome_dim` finite values. Empty if so (or if outcome_dim <= 0: not known).
std::string rolloutResultProblem(const arl::dds::RolloutResult& result, int outcome_dim);

// The dispatcher, a WorkerStatus: a worker id of 1..kMaxIdLength characters (no NUL), a bounded
// task list. Empty if usable.
std::string workerStatusProblem(const arl::dds::WorkerStatus& status);

// The policy service, the RewardReply to a request of `episodes` episodes: no error, one finite
// mean (and, if given, one finite non-negative stddev) per episode. Empty if usable.
std::string rewardReplyProblem(const arl::dds::RewardReply& reply, std::size_t episodes);

// The expert clients, a RewardQuery: a finite scale with scale_min < scale_max, a finite
// outcome, bounded ids. Empty if it can be shown and rated.
std::string rewardQueryProblem(const arl::dds::RewardQuery& query);

// The policy service, a DemonstrationRequest: an expert id of 1..kMaxIdLength characters and
// no NUL (the answer is addressed to it). Empty if it can be answered.
std::string demonstrationRequestProblem(const arl::dds::DemonstrationRequest& request);

}  // namespace arl
