// The command line every ARL service shares: --domain, --experiment, a config and --set
// fragments (the same ExperimentConfig the in-process runner reads).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "arl.pb.h"

namespace arl {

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
// Throws std::invalid_argument unless 1-64 characters of [A-Za-z0-9._-].
void validateExperimentId(const std::string& id);

}  // namespace arl
