// arl-reward: the reward-model service of one experiment (see reward_service.h).
#include <chrono>
#include <iostream>

#include <CLI/CLI.hpp>

#include "services/common/backoff.h"
#include "services/common/dds/experiment_role.h"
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
  double replace_after = 10.0;
  arl::addReplaceAfterOption(app, replace_after, "a policy service");
  double holder_window = 1.0;
  arl::addHolderWindowOption(app, holder_window);
  CLI11_PARSE(app, argc, argv);
  try {
    arl::installShutdownHandlers();
    const arl::pb::ExperimentConfig config = arl::loadServiceConfig(options);
    // A service no policy service has found starts again with a new participant (Backoff: the
    // start-up stall), on the same store.
    for (arl::Backoff backoff(std::chrono::milliseconds(static_cast<long>(replace_after * 1000)));;
         backoff.lengthen()) {
      arl::dds::Participant participant(
          options.domain, arl::dds::holderParticipantName("reward", options.experiment),
          options.security);
      // Before the store is opened: a live holder of this experiment may be writing it.
      arl::dds::ExperimentRole holder(participant, options.experiment, "reward");
      holder.claim(std::chrono::milliseconds(static_cast<long>(holder_window * 1000)));
      if (arl::shutdownRequested()) arl::dds::exitProcess(130);  // stopped before starting
      arl::RewardService service(participant, options.experiment, config, store, store_options);
      if (service.run(backoff.wait())) {
        arl::dds::leaveIfDeletionHangs();  // the work is done: the participant goes next
        break;
      }
      std::cerr << "[arl-reward] no policy service matched within "
                << backoff.wait().count() / 1000.0
                << " s: starting again with a new participant (--replace-after)\n";
    }
  } catch (const arl::dds::ExperimentTaken& e) {
    std::cerr << "arl-reward: refused: " << e.what() << "\n";
    arl::dds::exitProcess(arl::kExitExperimentTaken);
  } catch (const std::exception& e) {
    std::cerr << "arl-reward: error: " << e.what() << "\n";
    arl::dds::exitProcess(2);
  }
  arl::dds::exitProcess(0);
}
