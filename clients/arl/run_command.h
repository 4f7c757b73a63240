// `arl run [CONFIG] [--workers N] [--out DIR] [--set FRAGMENT]...`: the embedded default. Starts
// arl-reward, N arl-sim-workers, an expert (programmed; or a person's web page or terminal; or
// none, for an expert elsewhere) and arl-policy as separate processes talking over DDS on this
// machine, waits for the experiment to finish, and stops them all.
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
  // Who rates: "programmed" (the paper's noisy expert), "web" (the rating page, served at
  // `listen`), "tty" (this terminal) or "none" (an expert who joins from elsewhere).
  std::string expert = "programmed";
  std::string listen = "127.0.0.1:8080";
  std::string expert_id;  // web / tty: the person's name in the record (default: $USER)
};

int runRunCommand(const RunCommand& command);
int runStatusCommand(int domain, double wait_seconds);

}  // namespace arl
