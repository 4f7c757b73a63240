// Experiment configuration: protobuf text format (idl/arl.proto, ExperimentConfig) read from a
// file, with `--set` fragments merged over it, validated, and turned into the algorithm
// library's option structs and a task. Errors name the file or fragment, line, column and field.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "arl.pb.h"
#include "services/common/service_options.h"
#include "services/experiment/experiment.h"
#include "sim/task_kind.h"  // ConfigError

namespace arl {

// Parses text format; `source` names the text in error messages.
pb::ExperimentConfig parseConfig(const std::string& text, const std::string& source);
// Reads `path` (empty: the built-in defaults) and merges each fragment over it, in order.
pb::ExperimentConfig loadConfig(const std::string& path, const std::vector<std::string>& fragments);
// Throws ConfigError naming the first invalid field.
void validateConfig(const pb::ExperimentConfig& config);

std::unique_ptr<Task> makeTask(const pb::TaskConfig& config);
ExperimentOptions toExperimentOptions(const pb::ExperimentConfig& config);
std::string taskName(const pb::ExperimentConfig& config);
// The task in text format, as RolloutRequest.task_config carries it; parseTaskConfig reverses it.
std::string taskConfigText(const pb::TaskConfig& task);
pb::TaskConfig parseTaskConfig(const std::string& text);
std::string acquisitionName(const pb::ExperimentConfig& config);
// A service's config from its command line (services/common/service_options.h); also checks the
// experiment id (it is a DDS key).
pb::ExperimentConfig loadServiceConfig(const ServiceOptions& options);

}  // namespace arl
