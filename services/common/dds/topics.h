// DDS topic names of ARL (DESIGN §2). Every sample also carries experiment_id, so experiments
// sharing a domain are told apart by content, not by topic.
#pragma once

namespace arl::topics {

inline constexpr const char* kWorkerStatus = "arl/worker_status";
inline constexpr const char* kRolloutRequest = "arl/rollout_request";
inline constexpr const char* kRolloutResult = "arl/rollout_result";
inline constexpr const char* kRewardRequest = "arl/reward_request";
inline constexpr const char* kRewardReply = "arl/reward_reply";
inline constexpr const char* kRewardQuery = "arl/reward_query";
inline constexpr const char* kExpertRating = "arl/expert_rating";
inline constexpr const char* kRatingAck = "arl/rating_ack";
inline constexpr const char* kExperimentStatus = "arl/experiment_status";
inline constexpr const char* kModelStatus = "arl/model_status";
inline constexpr const char* kEmergencyStop = "arl/emergency_stop";
inline constexpr const char* kQueryClaim = "arl/query_claim";
// Demonstration on request: experts -> arl-policy, and its answers back (idl/arl.idl).
inline constexpr const char* kDemonstrationRequest = "arl/demonstration_request";
inline constexpr const char* kDemonstration = "arl/demonstration";
// Who holds each experiment's policy and reward roles (experiment_role.h).
inline constexpr const char* kExperimentHolder = "arl/experiment_holder";

}  // namespace arl::topics
