// Conversions between the DDS wire types (idl/arl.idl) and the stored records (idl/arl.proto)
// that the experiment store keeps, in one place.
#pragma once

#include "arl.h"
#include "arl.pb.h"

namespace arl {

pb::DisplayTrajectoryRecord toRecord(const dds::DisplayTrajectory& t);
dds::DisplayTrajectory fromRecord(const pb::DisplayTrajectoryRecord& r);

// The reply without its correlation ids (experiment_id, request_id).
pb::RewardReplyRecord toRecord(const dds::RewardReply& r);
dds::RewardReply fromRecord(const pb::RewardReplyRecord& r, const std::string& experiment_id);

pb::RolloutResultRecord toRecord(const dds::RolloutResult& r);
dds::RolloutResult fromRecord(const pb::RolloutResultRecord& r, const std::string& experiment_id);

// The effective configuration in text format, as the store keeps it.
std::string configText(const pb::ExperimentConfig& config);

}  // namespace arl
