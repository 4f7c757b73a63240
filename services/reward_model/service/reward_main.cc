// arl-reward: the reward-model service of one experiment (see reward_service.h).
#include <iostream>

#include <CLI/CLI.hpp>

#include "services/common/dds/participant.h"
#include "services/common/service_options.h"
#include "services/common/shutdown.h"
#include "services/reward_model/service/reward_service.h"
#include "services/wiring/config.h"

int main(int argc, char** argv) {
  CLI::App app{"arl-reward: GP reward model and acquisition algorithm of one ARL experiment"};
  arl::ServiceOptions options;
  arl::addServiceOptions(app, options);
  std::string store;
  app.add_option("--store", store,
                 "Experiment store directory: ratings are acknowledged once committed there, and "
                 "a restart continues the experiment it holds (default: none, nothing durable)");
  arl::store::StoreOptions store_options;
  app.add_option("--store-busy-ms", store_options.busy_ms,
                 "How long a write waits for another process's lock on the store")
      ->capture_default_str();
  app.add_option("--store-max-bytes", store_options.max_bytes,
                 "Size limit of the store file (0: none); beyond it ratings are refused")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    arl::installShutdownHandlers();
    const arl::pb::ExperimentConfig config = arl::loadServiceConfig(options);
    arl::dds::Participant participant(options.domain, "arl-reward/" + options.experiment,
                                      options.security);
    arl::RewardService service(participant, options.experiment, config, store, store_options);
    service.run();
  } catch (const std::exception& e) {
    std::cerr << "arl-reward: error: " << e.what() << "\n";
    arl::dds::exitProcess(2);
  }
  arl::dds::exitProcess(0);
}
