// arl-policy: the policy-search service; runs one experiment to its end.
#include <chrono>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "services/common/backoff.h"
#include "services/common/dds/emergency_stop.h"
#include "services/common/dds/experiment_role.h"
#include "services/common/dds/participant.h"
#include "services/common/service_options.h"
#include "services/common/shutdown.h"
#include "services/policy_search/service/policy_service.h"
#include "services/wiring/config.h"

int main(int argc, char** argv) {
  CLI::App app{"arl-policy: REPS policy search of one ARL experiment, over DDS"};
  arl::ServiceOptions options;
  arl::addServiceOptions(app, options);
  arl::PolicyServiceOptions policy;
  double reward_timeout = 10.0, rollout_timeout = 30.0, startup_timeout = 60.0;
  app.add_option("--out", policy.out, "Experiment directory to write (summary.json, CSV, SVG)");
  app.add_option("--min-workers", policy.min_workers, "Workers to wait for before starting")
      ->capture_default_str();
  app.add_option("--reward-timeout", reward_timeout, "Seconds before a reward request is re-sent")
      ->capture_default_str();
  app.add_option("--rollout-timeout", rollout_timeout,
                 "Seconds before an unanswered rollout moves to another worker")
      ->capture_default_str();
  app.add_option("--startup-timeout", startup_timeout, "Seconds to wait for workers and arl-reward")
      ->capture_default_str();
  double replace_after = 10.0;
  arl::addReplaceAfterOption(app, replace_after,
                             "workers or arl-reward (within --startup-timeout)");
  app.add_flag("!--no-progress", policy.progress, "No progress line");
  app.add_option("--audit-fraction", policy.dispatch.audit_fraction,
                 "Share of a simulated worker's results re-executed here after its probation")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--probation", policy.dispatch.probation,
                 "First results of each simulated worker, all re-executed here")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--demonstrations-per-minute", policy.demonstrations.per_minute,
                 "Demonstrations (re-executions an expert asks to watch) per expert and minute; "
                 "0: none")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  bool no_store = false;
  app.add_option("--store", policy.store,
                 "Experiment store directory: a restart continues the experiment it holds "
                 "(default: OUT/store with --out, else none)");
  app.add_flag("--no-store", no_store, "Keep nothing durable (even with --out)");
  double holder_window = 1.0;
  arl::addHolderWindowOption(app, holder_window);
  CLI11_PARSE(app, argc, argv);
  try {
    arl::installShutdownHandlers();
    if (no_store) {
      policy.store.clear();
    } else if (policy.store.empty() && !policy.out.empty()) {
      policy.store = policy.out + "/store";
    }
    const arl::pb::ExperimentConfig config = arl::loadServiceConfig(options);
    auto ms = [](double s) { return std::chrono::milliseconds(static_cast<long>(s * 1000)); };
    policy.reward_timeout = ms(reward_timeout);
    policy.dispatch.rollout_timeout = ms(rollout_timeout);
    policy.startup_timeout = ms(startup_timeout);
    // A start that has not found its peers starts again with a new participant (Backoff: the
    // start-up stall), until the start-up time-out. Nothing has run yet: the store is only
    // reopened.
    struct Attempt {
      std::unique_ptr<arl::dds::Participant> participant;
      std::unique_ptr<arl::PolicyService> service;
      // A run that fails or is interrupted mid-rollout must not leave a robot moving.
      std::unique_ptr<arl::dds::EmergencyStopButton> estop;
      std::unique_ptr<arl::dds::ExperimentRole> holder;
    };
    const auto start = std::chrono::steady_clock::now();
    Attempt a;
    for (arl::Backoff backoff(ms(replace_after > 0 ? replace_after : startup_timeout));;
         backoff.lengthen()) {
      // The users of the participant's endpoints first, then the participant (a member-wise
      // assignment would delete the participant first, under the service's readers).
      a.estop.reset();
      a.service.reset();
      a.holder.reset();
      a.participant.reset();
      a.participant = std::make_unique<arl::dds::Participant>(
          options.domain, arl::dds::holderParticipantName("policy", options.experiment),
          options.security);
      // Before the store is opened: a live holder of this experiment may be writing it.
      a.holder =
          std::make_unique<arl::dds::ExperimentRole>(*a.participant, options.experiment, "policy");
      a.holder->claim(std::chrono::milliseconds(static_cast<long>(holder_window * 1000)));
      if (arl::shutdownRequested()) arl::dds::exitProcess(130);  // stopped before starting
      a.service =
          std::make_unique<arl::PolicyService>(*a.participant, options.experiment, config, policy);
      a.estop = std::make_unique<arl::dds::EmergencyStopButton>(*a.participant, options.experiment,
                                                                "arl-policy");
      const auto left = policy.startup_timeout - (std::chrono::steady_clock::now() - start);
      const auto this_time =
          std::min(backoff.wait(), std::chrono::duration_cast<std::chrono::milliseconds>(left));
      const std::string missing = a.service->awaitPeers(this_time);
      if (missing.empty() || arl::shutdownRequested() ||
          std::chrono::steady_clock::now() - start >= policy.startup_timeout) {
        break;  // run() reports what is still missing
      }
      std::cerr << "[arl-policy] " << missing << " within " << this_time.count() / 1000.0
                << " s: starting again with a new participant (--replace-after)\n";
    }
    arl::PolicyService& service = *a.service;
    const double startup =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const arl::SeedRun run = [&] {
      try {
        return service.run();
      } catch (const std::exception& e) {
        if (const int bridges = a.estop->press(e.what(), std::chrono::seconds(1)); bridges > 0) {
          std::cerr << "[arl-policy] emergency stop sent: heard by " << bridges
                    << " robot bridge(s) on the domain\n";
        }
        throw;
      }
    }();
    std::cout << "experiment " << options.experiment << ": final true reward "
              << run.result.final_true_reward << ", "
              << (run.result.iterations.empty() ? 0 : run.result.iterations.back().queries)
              << " queries, " << run.wall_seconds << " s (start-up " << startup << " s, rollouts "
              << service.time().rollouts << " s, rewards " << service.time().rewards << " s)\n";
    arl::dds::leaveIfDeletionHangs();  // the work is done: the participants go next
  } catch (const arl::dds::ExperimentTaken& e) {
    std::cerr << "arl-policy: refused: " << e.what() << "\n";
    arl::dds::exitProcess(arl::kExitExperimentTaken);
  } catch (const std::exception& e) {
    std::cerr << "arl-policy: error: " << e.what() << "\n";
    arl::dds::exitProcess(2);
  }
  arl::dds::exitProcess(0);
}
