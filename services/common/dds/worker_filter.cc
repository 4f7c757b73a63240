#include "services/common/dds/worker_filter.h"

#include <cstdint>
#include <cstring>
#include <string>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/topic/IContentFilter.hpp>

namespace arl::dds {
namespace fd = eprosima::fastdds::dds;

std::string rolloutRequestWorkerId(const eprosima::fastrtps::rtps::SerializedPayload_t& payload) {
  if (payload.data == nullptr || payload.length == 0) return {};
  // Fast CDR only reads through this buffer; it wants a mutable pointer.
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.length);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    // The members before worker_id, in arl.idl's order (a unit test pins it).
    std::string experiment_id;
    std::uint64_t episode_id = 0;
    std::string worker_id;
    cdr.read_encapsulation();
    cdr >> experiment_id >> episode_id >> worker_id;
    return worker_id;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return {};
  }
}

namespace {

class WorkerFilter final : public fd::IContentFilter {
 public:
  explicit WorkerFilter(std::string worker_id) : worker_id_(std::move(worker_id)) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& /*info*/,
                const GUID_t& /*reader*/) const override {
    // An unregistration or disposal carries no data, only the key hash: every worker reads it,
    // so that the worker holding the instance can forget it (a long-lived worker otherwise keeps
    // one instance per episode it ever ran).
    if (payload.length == 0) return true;
    return rolloutRequestWorkerId(payload) == worker_id_;
  }
  void setWorkerId(std::string id) { worker_id_ = std::move(id); }

 private:
  std::string worker_id_;
};

// DDSSQL quotes string parameters; accept the id with or without them.
std::string unquote(const char* p) {
  std::string s(p);
  if (s.size() >= 2 && s.front() == '\'' && s.back() == '\'') s = s.substr(1, s.size() - 2);
  return s;
}

}  // namespace

WorkerFilterFactory::ReturnCode_t WorkerFilterFactory::create_content_filter(
    const char* /*filter_class_name*/, const char* type_name, const fd::TopicDataType* /*type*/,
    const char* filter_expression, const ParameterSeq& filter_parameters,
    fd::IContentFilter*& filter) {
  if (std::strcmp(type_name, "arl::dds::RolloutRequest") != 0 || filter_parameters.length() != 1) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  // A null expression means "new parameters for the existing filter".
  if (filter_expression != nullptr &&
      std::strcmp(filter_expression, kWorkerFilterExpression) != 0) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  const std::string id = unquote(filter_parameters[0]);
  if (filter == nullptr) {
    filter = new WorkerFilter(id);  // ownership passes to Fast DDS (returned to delete below)
  } else {
    static_cast<WorkerFilter*>(filter)->setWorkerId(id);
  }
  return ReturnCode_t::RETCODE_OK;
}

WorkerFilterFactory::ReturnCode_t WorkerFilterFactory::delete_content_filter(
    const char* /*filter_class_name*/, fd::IContentFilter* filter) {
  delete static_cast<WorkerFilter*>(filter);
  return ReturnCode_t::RETCODE_OK;
}

}  // namespace arl::dds
