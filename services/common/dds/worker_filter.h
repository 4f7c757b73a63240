// The content filter that routes a RolloutRequest to the one worker it is assigned to (DESIGN §2:
// a content-filtered topic per worker). Fast DDS 2.9's built-in DDSSQL filter evaluates a sample by
// deserialising all of it into DynamicData, which throws and catches an exception per numeric
// member and per sequence element: about 1 ms of the policy service's CPU per request with a
// 100-parameter ω. This filter reads the leading key members and worker_id with Fast CDR instead.
// It is registered on every Participant, so the writer filters (one copy per request on the wire)
// and a reader whose writer lacks it filters on arrival.
#pragma once

#include <fastdds/dds/topic/IContentFilterFactory.hpp>

namespace arl::dds {

// The filter class name, and the expression it accepts: the worker id as the only parameter.
inline constexpr const char* kWorkerFilterClass = "ARL_WORKER_ID";
inline constexpr const char* kWorkerFilterExpression = "worker_id = %0";

// The worker_id member of a serialized RolloutRequest; empty if the payload is malformed.
std::string rolloutRequestWorkerId(const eprosima::fastrtps::rtps::SerializedPayload_t& payload);

class WorkerFilterFactory final : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const eprosima::fastdds::dds::TopicDataType* data_type,
                                     const char* filter_expression,
                                     const ParameterSeq& filter_parameters,
                                     eprosima::fastdds::dds::IContentFilter*& filter) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     eprosima::fastdds::dds::IContentFilter* filter) override;
};

}  // namespace arl::dds
