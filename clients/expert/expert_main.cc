// arl-expert: rates ARL queries. `arl-expert programmed CONFIG` is the paper's noisy expert;
// the web and terminal modes for people come later.
#include <unistd.h>

#include <iostream>

#include <CLI/CLI.hpp>

#include "clients/expert/expert_client.h"
#include "services/common/dds/participant.h"
#include "services/common/service_options.h"
#include "services/common/shutdown.h"

int main(int argc, char** argv) {
  CLI::App app{"arl-expert: an expert that rates the queries of ARL experiments"};
  app.require_subcommand(1);
  CLI::App* programmed =
      app.add_subcommand("programmed", "True reward + N(0, sigma^2) (the paper's evaluation)");
  arl::ServiceOptions options;
  arl::addServiceOptions(*programmed, options);
  std::string expert_id;
  bool any_experiment = false;
  programmed->add_option("--expert-id", expert_id, "Name in ratings (default: programmed-<pid>)");
  programmed->add_flag("--any-experiment", any_experiment,
                       "Rate the queries of every experiment on the domain");
  CLI11_PARSE(app, argc, argv);
  try {
    arl::installShutdownHandlers();
    const arl::pb::ExperimentConfig config = arl::loadServiceConfig(options);
    if (expert_id.empty()) expert_id = "programmed-" + std::to_string(getpid());
    arl::dds::Participant participant(options.domain, "arl-expert/" + expert_id);
    arl::ExpertClient client(participant, expert_id, any_experiment ? "" : options.experiment);
    client.run(arl::programmedRatings(config.expert().noise_std(), config.seed()));
    client.reportAcknowledged();
  } catch (const std::exception& e) {
    std::cerr << "arl-expert: error: " << e.what() << "\n";
    arl::dds::exitProcess(2);
  }
  arl::dds::exitProcess(0);
}
