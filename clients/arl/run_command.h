// `arl run [CONFIG] [--workers N] [--out DIR] [--set FRAGMENT]...`: the embedded default. Starts
// arl-reward, N arl-sim-workers, an expert (programmed; or a person's web page or terminal; or
// none, for an expert elsewhere) and arl-policy as separate processes talking over DDS on this
// machine, waits for the experiment to finish, and stops them all.
// A service that crashes is restarted on the experiment store (at most `restarts` times); the
// expert leaving does not end the run: it waits for an expert and says so.
// `arl run --resume DIR` continues the experiment in DIR's store with its own id and config.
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
  std::string store;      // experiment store directory (default: OUT/store)
  std::string resume;     // an output directory of a stopped or crashed run: continue it
  int restarts = 5;       // restarts of a crashed service before the run gives up
  bool no_store = false;  // nothing durable (to measure what durability costs)
  // Who rates: "programmed" (the paper's noisy expert), "web" (the rating page, served at
  // `listen`), "tty" (this terminal) or "none" (an expert who joins from elsewhere).
  std::string expert = "programmed";
  std::string listen = "127.0.0.1:8080";
  std::string expert_id;  // web / tty: the person's name in the record (default: $USER)
  // DDS Security: every child joins with its own identity (docs/DEPLOY.md "DDS Security").
  // `security` is a make-pki.sh output directory holding reward/, policy/, worker-N/ and
  // expert-ID/; empty with `secure`: a PKI for this run is made in OUT/pki.
  bool secure = false;
  std::string security;
};

int runRunCommand(const RunCommand& command);
int runStatusCommand(int domain, double wait_seconds, const std::string& security = "");
// `arl status --holder E --role R`: prints the live service holding role R of experiment E
// (services/common/dds/experiment_role.h) and returns 0, or says there is none and returns 1.
int runHolderCommand(int domain, double wait_seconds, const std::string& security,
                     const std::string& experiment, const std::string& role);
// The experiments in the stores found under `dirs` (finished or stopped).
int runStoresStatus(const std::vector<std::string>& dirs);

}  // namespace arl
