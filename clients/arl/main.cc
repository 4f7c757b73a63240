// `arl`: the ARL front end. `arl experiment` runs Table I in-process over seeds; `arl plot`
// draws several experiments' curves in one figure.
#include <exception>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "clients/arl/diagnostics_plot.h"
#include "clients/arl/experiment_command.h"
#include "clients/arl/run_command.h"
#include "clients/arl/scene_command.h"
#include "clients/arl/store_commands.h"
#include "services/common/dds/emergency_stop.h"
#include "services/common/dds/experiment_role.h"
#include "services/common/dds/participant.h"
#include "services/common/service_options.h"
#include "services/wiring/config.h"

int main(int argc, char** argv) {
  CLI::App app{"ARL: active reward learning (Daniel et al., RSS 2014)"};
  app.require_subcommand(1);

  arl::ExperimentCommand experiment;
  CLI::App* exp = app.add_subcommand("experiment", "Run an experiment in-process over seeds");
  exp->add_option("config", experiment.config,
                  "ExperimentConfig in protobuf text format (default: built-in defaults)");
  exp->add_option("--seeds", experiment.seeds, "Run the config's seed and the N-1 after it (>= 1)");
  exp->add_option("--out", experiment.out, "Output directory")->capture_default_str();
  exp->add_option("--set", experiment.sets,
                  "Text-format fragment merged over the config, e.g. 'acquisition: EI'");
  exp->add_option("--jobs", experiment.jobs, "Seeds run at once (0, the default: one per core)");
  exp->add_flag("!--no-progress", experiment.progress, "No progress line");

  arl::RunCommand run;
  CLI::App* runc = app.add_subcommand(
      "run",
      "Run one experiment as DDS services on this machine (reward, policy, workers, expert)");
  runc->add_option("config", run.config, "ExperimentConfig (default: built-in defaults)");
  runc->add_option("--workers", run.workers,
                   "Rollout workers to start (0: use the workers already on the domain, e.g. a "
                   "pool serving several experiments)")
      ->capture_default_str();
  runc->add_option("--out", run.out, "Output directory")->capture_default_str();
  runc->add_option("--set", run.sets, "Text-format fragment merged over the config");
  runc->add_option("--domain", run.domain, "DDS domain id")->capture_default_str();
  runc->add_option("--experiment", run.experiment, "Experiment id (default: <name>-<pid>)");
  runc->add_flag("!--no-progress", run.progress, "No progress line");
  runc->add_option("--store", run.store, "Experiment store directory (default: OUT/store)");
  runc->add_option("--resume", run.resume,
                   "Continue the stopped or crashed run in this output directory");
  runc->add_flag("--no-store", run.no_store, "Keep nothing durable (no store, no restarts)");
  runc->add_option("--restarts", run.restarts, "Restarts of crashed services before giving up")
      ->capture_default_str();
  runc->add_option("--expert", run.expert, "Who rates: programmed, web, tty or none")
      ->capture_default_str();
  runc->add_option("--listen", run.listen, "--expert web: HOST:PORT of the rating page")
      ->capture_default_str();
  runc->add_flag("--secure", run.secure,
                 "DDS Security: every service joins with its own identity (a PKI made in "
                 "OUT/pki unless --security gives one)");
  runc->add_option("--security", run.security,
                   "--secure with this make-pki.sh directory (reward/, policy/, worker-N/, "
                   "expert-ID/)");
  runc->add_option("--expert-id", run.expert_id, "--expert web/tty: your name (default: $USER)");

  int status_domain = 0;
  double status_wait = 1.5;
  CLI::App* statusc = app.add_subcommand("status", "Live state of every experiment on a domain");
  statusc->add_option("--domain", status_domain, "DDS domain id")->capture_default_str();
  statusc->add_option("--wait", status_wait, "Seconds to listen")->capture_default_str();
  std::string status_security;
  arl::addSecurityOption(*statusc, status_security);
  std::vector<std::string> status_stores;
  statusc->add_option("--stores", status_stores,
                      "Also list the experiments stored under these directories (finished or "
                      "stopped runs)");
  std::string holder_experiment, holder_role;
  statusc->add_option("--holder", holder_experiment,
                      "Only say which live service holds a role of this experiment (exit 1 when "
                      "none does): a container's health check");
  statusc->add_option("--role", holder_role, "With --holder: policy or reward")
      ->check(CLI::IsMember({"policy", "reward"}))
      ->default_val("policy");

  std::vector<std::string> dirs;
  std::string plot_out = "curves.svg", title = "ARL";
  CLI::App* plot = app.add_subcommand("plot", "Plot several experiment directories together");
  std::string scene_config;
  std::vector<std::string> scene_sets;
  plot->add_option("dirs", dirs, "DIR or DIR=LABEL, one per line of the plot");
  plot->add_option("--scene", scene_config,
                   "Instead: run the task of this config once at omega = 0 and draw its scene");
  plot->add_option("--set", scene_sets, "With --scene: a text-format fragment merged over it");
  plot->add_option("--out", plot_out, "SVG file to write")->capture_default_str();
  plot->add_option("--title", title, "Figure title");
  std::string diagnostics_dir;
  int diagnostics_seed = 0;
  plot->add_option("--diagnostics", diagnostics_dir,
                   "Draw DIR's per-iteration diagnostics (DIR/diagnostics.svg by default)");
  plot->add_option("--seed", diagnostics_seed, "With --diagnostics: the seed (default: lowest)");

  std::string export_dir, export_ratings;
  CLI::App* exportc = app.add_subcommand("export", "Write an experiment store's ratings as JSONL");
  exportc->add_option("dir", export_dir, "Output directory of a run (or its store)")->required();
  exportc->add_option("--ratings", export_ratings, "JSONL file to write, one rating per line")
      ->required();
  std::string replay_dir;
  CLI::App* replayc = app.add_subcommand(
      "replay", "Recompute a finished experiment in-process from its store and check the record");
  replayc->add_option("dir", replay_dir, "Output directory of a run (or its store)")->required();
  int estop_domain = 0;
  std::string estop_experiment, estop_reason = "operator";
  CLI::App* estop = app.add_subcommand(
      "estop", "Emergency stop: every arl-hw-bridge of the experiment stops its robot");
  estop->add_option("--domain", estop_domain, "DDS domain id")->capture_default_str();
  std::string estop_security;
  arl::addSecurityOption(*estop, estop_security);
  estop->add_option("--experiment", estop_experiment, "Experiment id (default: every robot)");
  estop->add_option("--reason", estop_reason, "Why")->capture_default_str();

  CLI11_PARSE(app, argc, argv);
  try {
    if (*estop) {
      arl::dds::Participant participant(estop_domain, "arl-estop", estop_security);
      const arl::dds::EmergencyStopReport report = arl::dds::publishEmergencyStop(
          participant, estop_experiment, "arl estop", estop_reason, std::chrono::seconds(3));
      const std::string of =
          estop_experiment.empty() ? "" : " of experiment '" + estop_experiment + "'";
      const auto join = [](const std::vector<std::string>& v) {
        std::string out;
        for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
        return out;
      };
      std::cout << "emergency stop sent";
      if (!report.heard.empty()) std::cout << "; heard by " << join(report.heard);
      std::cout << "\n";
      if (!report.unheard.empty()) {
        std::cerr << "arl estop: NOT acknowledged by bridge(s)" << of << ": "
                  << join(report.unheard)
                  << " (announced on the domain but not reached within 3 s: stop them by hand)\n";
        arl::dds::exitProcess(1);
      }
      if (report.heard.empty()) {
        std::cout << "no arl-hw-bridge" << of << " has announced itself on domain " << estop_domain
                  << " (" << report.readers
                  << " stop reader(s) matched); the stop stays published only while this "
                     "command runs\n";
      }
      arl::dds::exitProcess(0);
    }
    if (*exp) return arl::runExperimentCommand(experiment);
    if (*plot && !scene_config.empty()) {
      return arl::runSceneCommand(scene_config, scene_sets,
                                  plot->count("--out") ? plot_out : "scene.svg");
    }
    if (*plot && !diagnostics_dir.empty()) {
      // The threshold the run's loops used, for its line: from its config.txt (else the
      // default): lambda, or the rule's own.
      arl::pb::ExperimentConfig config;
      if (std::filesystem::exists(diagnostics_dir + "/config.txt")) {
        config = arl::loadConfig(diagnostics_dir + "/config.txt", {});
      }
      arl::LoopThreshold threshold{config.query().lambda(), false};
      if (config.acquisition() == arl::pb::WEIGHT_UNCERTAINTY) {
        threshold = {config.query().weight_threshold(), true};
      } else if (config.acquisition() == arl::pb::EPD) {
        threshold = {config.query().epd_threshold(), true};
      }
      std::cout << arl::writeDiagnosticsSvg(diagnostics_dir, diagnostics_seed,
                                            plot->count("--out") ? plot_out : "", threshold)
                << "\n";
      return 0;
    }
    if (*plot && dirs.empty()) throw std::invalid_argument("arl plot needs DIRs or --scene CONFIG");
    if (*plot) return arl::runPlotCommand(dirs, plot_out, title);
    if (*runc) return arl::runRunCommand(run);
    if (*exportc) return arl::runExportCommand(export_dir, export_ratings);
    if (*replayc) return arl::runReplayCommand(replay_dir);
    if (*statusc && !holder_experiment.empty()) {
      arl::dds::exitProcess(arl::runHolderCommand(status_domain, status_wait, status_security,
                                                  holder_experiment, holder_role));
    }
    if (*statusc) {
      int code = arl::runStatusCommand(status_domain, status_wait, status_security);
      if (!status_stores.empty()) code = arl::runStoresStatus(status_stores);
      arl::dds::exitProcess(code);
    }
  } catch (const arl::dds::ExperimentTaken& e) {
    std::cerr << "arl: refused: " << e.what() << "\n";
    arl::dds::exitProcess(arl::kExitExperimentTaken);
  } catch (const std::exception& e) {
    std::cerr << "arl: error: " << e.what() << "\n";
    return 2;
  }
  return 1;
}
