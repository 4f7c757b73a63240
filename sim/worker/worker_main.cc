// arl-sim-worker: executes rollouts in ODE for any ARL experiment on the domain.
#include <unistd.h>

#include <iostream>

#include <CLI/CLI.hpp>

#include "services/common/dds/participant.h"
#include "services/common/service_options.h"
#include "services/common/shutdown.h"
#include "sim/worker/rollout_worker.h"

int main(int argc, char** argv) {
  CLI::App app{"arl-sim-worker: ODE rollout worker for ARL experiments"};
  int domain = 0;
  std::string worker_id, experiment, security;
  app.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  app.add_option("--worker-id", worker_id, "Unique worker name (default: sim-<host>-<pid>)");
  app.add_option("--experiment", experiment, "Serve only this experiment (default: any)");
  arl::addSecurityOption(app, security);
  app.footer("Honours FASTRTPS_DEFAULT_PROFILES_FILE and ROS_DISCOVERY_SERVER.");
  CLI11_PARSE(app, argc, argv);
  try {
    arl::installShutdownHandlers();
    if (worker_id.empty()) {
      char host[64] = {0};
      gethostname(host, sizeof(host) - 1);
      worker_id = std::string("sim-") + host + "-" + std::to_string(getpid());
    }
    arl::validateExperimentId(worker_id);
    if (!experiment.empty()) arl::validateExperimentId(experiment);
    // A short lease: a killed worker is noticed in about 2 s.
    arl::dds::Participant participant(domain, "arl-sim-worker/" + worker_id, security, 2.0);
    arl::RolloutWorker worker(participant, worker_id, experiment);
    worker.run();
    arl::dds::leaveIfDeletionHangs();  // the work is done: the participant goes next
    std::cout << worker_id << ": executed " << worker.executed() << " rollouts, busy "
              << worker.busySeconds() << " s\n";
  } catch (const std::exception& e) {
    std::cerr << "arl-sim-worker: error: " << e.what() << "\n";
    arl::dds::exitProcess(2);
  }
  arl::dds::exitProcess(0);
}
