// arl-expert: rates ARL queries. `arl-expert programmed CONFIG` is the paper's noisy expert;
// `arl-expert web` serves the rating page through which a person rates.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include <CLI/CLI.hpp>

#include "clients/expert/expert_client.h"
#include "clients/expert/rating_desk.h"
#include "clients/expert/tty/tty_expert.h"
#include "clients/expert/web/access_token.h"
#include "clients/expert/web/web_server.h"
#include "services/common/dds/participant.h"
#include "services/common/service_options.h"
#include "services/common/shutdown.h"
#include "services/wiring/config.h"

namespace {

using namespace std::chrono_literals;

struct PersonOptions {
  int domain = 0;
  std::string experiment;
  std::string expert_id;
  std::string listen = "127.0.0.1:8080";
  std::string token_file;
  std::string security;
  double replace_after = 10.0;
};

void addPersonOptions(CLI::App& app, PersonOptions& o) {
  app.add_option("--domain", o.domain, "DDS domain id")->capture_default_str();
  app.add_option("--experiment", o.experiment,
                 "Experiment whose queries to show (default: every experiment on the domain)");
  app.add_option("--expert-id", o.expert_id, "Your name in the record (default: $USER)");
  arl::addSecurityOption(app, o.security);
  arl::addReplaceAfterOption(app, o.replace_after,
                             "a reward service reading ratings while queries are pending");
}

std::string defaultExpertId() {
  const char* user = std::getenv("USER");
  return user && *user ? user : "expert-" + std::to_string(getpid());
}

arl::RatingDesk::Connect connectAs(const PersonOptions& o, const std::string& expert_id) {
  return [o, expert_id] {
    return std::make_unique<arl::dds::Participant>(o.domain, "arl-expert/" + expert_id, o.security);
  };
}

int runWeb(const PersonOptions& o) {
  arl::WebOptions web = arl::parseListen(o.listen);
  if (!o.token_file.empty()) web.token = arl::readTokenFile(o.token_file);
  if (web.token.empty() && !arl::isLoopback(web.host)) {
    throw std::invalid_argument("--listen " + o.listen +
                                " is reachable from other machines: give --token-file");
  }
  if (!o.experiment.empty()) arl::validateExperimentId(o.experiment);
  const std::string expert_id = o.expert_id.empty() ? defaultExpertId() : o.expert_id;
  arl::RatingDesk desk(connectAs(o, expert_id), expert_id, o.experiment, "web",
                       std::chrono::milliseconds(3000),
                       std::chrono::milliseconds(static_cast<long>(o.replace_after * 1000)));
  arl::WebServer server(desk, web);
  const std::string url =
      server.start() + (web.token.empty() ? "" : "?token=<the token in " + o.token_file + ">");
  std::cout << "arl-expert: rating page for " << expert_id << " at " << url << std::endl;
  while (!arl::shutdownRequested()) desk.poll(20ms);
  server.stop();
  arl::dds::leaveIfDeletionHangs();  // the work is done: the participant goes next
  return 0;
}

int runTty(const PersonOptions& o) {
  if (!o.experiment.empty()) arl::validateExperimentId(o.experiment);
  const std::string expert_id = o.expert_id.empty() ? defaultExpertId() : o.expert_id;
  arl::RatingDesk desk(connectAs(o, expert_id), expert_id, o.experiment, "tty",
                       std::chrono::milliseconds(3000),
                       std::chrono::milliseconds(static_cast<long>(o.replace_after * 1000)));
  std::atomic<bool> done{false};
  std::thread dds([&] {
    while (!done && !arl::shutdownRequested()) desk.poll(20ms);
  });
  arl::TtyExpert tty(desk, STDIN_FILENO, std::cout);
  const int code = tty.run();
  done = true;
  dds.join();
  arl::dds::leaveIfDeletionHangs();  // the work is done: the participant goes next
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"arl-expert: an expert that rates the queries of ARL experiments"};
  app.require_subcommand(1);
  CLI::App* programmed =
      app.add_subcommand("programmed", "True reward + N(0, sigma^2) (the paper's evaluation)");
  arl::ServiceOptions options;
  arl::addServiceOptions(*programmed, options);
  std::string expert_id;
  bool any_experiment = false;
  programmed->add_option("--expert-id", expert_id, "Name in ratings (default: programmed)");
  programmed->add_flag("--any-experiment", any_experiment,
                       "Rate the queries of every experiment on the domain");
  double replace_after = 10.0;
  arl::addReplaceAfterOption(*programmed, replace_after, "a reward service reading ratings");

  PersonOptions person;
  CLI::App* web = app.add_subcommand("web", "Serve the rating page through which a person rates");
  addPersonOptions(*web, person);
  web->add_option("--listen", person.listen, "HOST:PORT of the page (port 0: any free port)")
      ->capture_default_str();
  web->add_option("--token-file", person.token_file,
                  "File holding the page's access token (required unless bound to loopback)");
  PersonOptions tty_person;
  CLI::App* tty = app.add_subcommand("tty", "Rate in this terminal (works over ssh)");
  addPersonOptions(*tty, tty_person);
  CLI11_PARSE(app, argc, argv);
  try {
    arl::installShutdownHandlers();
    if (*web) arl::dds::exitProcess(runWeb(person));
    if (*tty) arl::dds::exitProcess(runTty(tty_person));
    const arl::pb::ExperimentConfig config = arl::loadServiceConfig(options);
    // One name for the paper's programmed expert wherever it runs, so that the record of a run
    // over DDS equals the in-process one (queries-K.csv names the expert).
    if (expert_id.empty()) expert_id = arl::kProgrammedExpertId;
    arl::ExpertClient client(
        [&] {
          return std::make_unique<arl::dds::Participant>(options.domain, "arl-expert/" + expert_id,
                                                         options.security);
        },
        expert_id, any_experiment ? "" : options.experiment, std::chrono::milliseconds(3000),
        std::chrono::milliseconds(static_cast<long>(replace_after * 1000)));
    client.run(arl::programmedRatings(config.expert().noise_std(), config.seed()));
    client.reportAcknowledged();
    arl::dds::leaveIfDeletionHangs();  // the work is done: the participant goes next
  } catch (const std::exception& e) {
    std::cerr << "arl-expert: error: " << e.what() << "\n";
    arl::dds::exitProcess(2);
  }
  arl::dds::exitProcess(0);
}
