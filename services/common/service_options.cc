#include "services/common/service_options.h"

#include <cctype>
#include <stdexcept>

#include "services/common/dds/security.h"

namespace arl {

void addServiceOptions(CLI::App& app, ServiceOptions& options) {
  app.add_option("--domain", options.domain, "DDS domain id")->capture_default_str();
  app.add_option("--experiment", options.experiment,
                 "Experiment id (a DDS key; 1-64 of [A-Za-z0-9._-])")
      ->capture_default_str();
  app.add_option("config", options.config, "ExperimentConfig, protobuf text format");
  app.add_option("--set", options.sets, "Text-format fragment merged over the config");
  addSecurityOption(app, options.security);
  app.footer(
      "Fast DDS settings: FASTRTPS_DEFAULT_PROFILES_FILE=deploy/fastdds-profiles.xml loads QoS "
      "profiles (arl_work, arl_query, arl_state, arl_worker); ROS_DISCOVERY_SERVER=host:port "
      "uses a Discovery Server instead of multicast discovery.");
}

void addSecurityOption(CLI::App& app, std::string& dir) {
  app.add_option("--security", dir, dds::kSecurityOptionHelp);
}

void addReplaceAfterOption(CLI::App& app, double& seconds, const std::string& missing) {
  app.add_option("--replace-after", seconds,
                 "Seconds without " + missing +
                     " before starting again with a new DDS participant (then twice as long "
                     "each time); 0: never")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

void addHolderWindowOption(CLI::App& app, double& seconds) {
  app.add_option("--holder-window", seconds,
                 "Seconds to look for a live service already holding this experiment before "
                 "starting (0: the caller has looked, as arl run does)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

void validateExperimentId(const std::string& id) {
  if (id.empty() || id.size() > 64) {
    throw std::invalid_argument("experiment id must have 1 to 64 characters, got " +
                                std::to_string(id.size()));
  }
  for (char c : id) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) {
      throw std::invalid_argument("experiment id '" + id + "' may only use [A-Za-z0-9._-]");
    }
  }
}

}  // namespace arl
