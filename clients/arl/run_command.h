// `arl run [CONFIG] [--workers N] [--out DIR] [--set FRAGMENT]...`: the embedded default. Starts
// arl-reward, N arl-sim-workers, the programmed arl-expert and arl-policy as separate processes
// talking over DDS on this machine, waits for the experiment to finish, and stops them all.
// `arl status`: the live state of every experiment on a domain.
#pragma once

#include <string>
#include <vector>

namespace arl {

struct RunCommand {
  std::string config;
  std::vector<std::string> sets;
  int workers = 1;
  int domain = 0;
  std::string experiment;  // default: <config name>-<pid>
  std::string out = "results/run";
  bool progress = true;
};

int runRunCommand(const RunCommand& command);
int runStatusCommand(int domain, double wait_seconds);

}  // namespace arl
