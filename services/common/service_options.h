// The command line every ARL service shares: --domain, --experiment, a config and --set
// fragments (the same ExperimentConfig the in-process runner reads).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "arl.pb.h"

namespace arl {

// The exit status of a service refused at start because its experiment is live on the domain
// (services/common/dds/experiment_role.h): `arl run` does not restart such a service.
inline constexpr int kExitExperimentTaken = 3;

struct ServiceOptions {
  int domain = 0;
  std::string experiment = "arl";
  std::string config;
  std::vector<std::string> sets;
  std::string security;  // --security DIR (services/common/dds/security.h); empty: none
};

void addServiceOptions(CLI::App& app, ServiceOptions& options);
// --security DIR, for executables without the full ServiceOptions.
void addSecurityOption(CLI::App& app, std::string& dir);
// --replace-after SECONDS (10 by default; 0: never): how long a service waits for the peer it
// needs (`missing`, e.g. "a policy service") before it starts again with a new DDS participant,
// then twice as long each time. A new participant is discovered afresh by everyone: the
// recovery from the start-up stall of Fast DDS 2.9.1 (docs/DEPLOY.md "DDS Security").
void addReplaceAfterOption(CLI::App& app, double& seconds, const std::string& missing);
// --holder-window SECONDS (1 by default): how long arl-policy and arl-reward look for a live
// service already holding their experiment before they start (services/common/dds/
// experiment_role.h); 0 when the caller has looked, as `arl run` does.
void addHolderWindowOption(CLI::App& app, double& seconds);
// Throws std::invalid_argument unless 1-64 characters of [A-Za-z0-9._-].
void validateExperimentId(const std::string& id);

}  // namespace arl
