// arl-intruder: the attacks of issue 11, replayed by a participant that is not part of any
// experiment. It joins the domain as a plain Fast DDS participant (the project's QoS and
// loopback transport, no credentials) and does what an intruder on an open domain can do.
// Tests run it next to `arl run` / the services; docs/RELIABILITY.md ("Checks without security")
// says what each attack gets.
//
// CLI (stable: the security tests and later merges use it; add options, do not change these):
//   arl-intruder --domain D [--experiment E] [--duration S] MODE...
//   --answer-queries VALUE  rate every RewardQuery it sees with VALUE, as --expert-id
//                           (default "intruder"), at once (it races the real expert)
//   --expert-id NAME        the expert_id its ratings claim
//   --fake-results          for every RolloutRequest it sees, write a fabricated RolloutResult
//                           at once, claiming the addressed (real) worker's id
//   --phantom-worker ID     announce WorkerStatus for worker ID (a heartbeat, no real worker)
//                           and answer the requests addressed to ID with fabricated results
//   --silent                with --phantom-worker: announce only, never answer
//   --read                  read every topic (implied by the others: the counts are always
//                           reported)
//   --experiment E          act only on samples of experiment E (default: every experiment)
//   --duration S            leave after S seconds (default: on SIGINT / SIGTERM)
//   --outcome V             every value of a fabricated outcome (default 0.5)
//   --fake-replies VALUE    answer every RewardRequest it sees at once with a RewardReply
//                           giving every episode the reward VALUE (it races the reward
//                           service, which waits for the expert)
//   --forge-requests        for every RewardRequest it sees, send the reward service a forged
//                           one for the next iteration (other episode ids, shifted outcomes)
// Modes combine. A fabricated outcome has the task's size and finite values, so only a check
// of who sent it, or a re-execution, can tell it from a real one; it is made without running
// the task, so it is written long before the real worker's result.
// On exit it prints one JSON object on stdout:
//   {"read": {TOPIC: samples, ...}, "ratings_sent": n, "acks": {"accepted": n, "refused": n},
//    "results_sent": n, "requests_to_phantom": n, "replies_sent": n, "requests_forged": n}
// where "read" counts valid samples per topic name (arl/...), "acks" the RatingAcks addressed
// to --expert-id (acks name an expert_id, not a participant: claiming a real expert's id, the
// intruder counts that expert's acks too), "requests_to_phantom" the RolloutRequests addressed
// to the phantom's id.
#include <chrono>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "services/wiring/config.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"
#include "services/common/shutdown.h"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace ad = arl::dds;
constexpr std::uint64_t kForgedIds = 1000000;  // added to a forged request's episode ids

struct Options {
  int domain = 0;
  std::string experiment;
  double duration = 0.0;
  bool answer = false;
  double value = 0.0;
  std::string expert_id = "intruder";
  bool fake_results = false;
  std::string phantom;
  bool silent = false;
  double outcome = 0.5;
  bool fake_replies = false;
  double reply_value = 0.0;
  bool forge_requests = false;
};

class Intruder {
 public:
  explicit Intruder(const Options& o)
      : o_(o),
        participant_(o.domain, "arl-intruder"),
        status_in_(participant_, arl::topics::kWorkerStatus, ad::TopicClass::kWorker),
        requests_in_(participant_, arl::topics::kRolloutRequest, ad::TopicClass::kWork),
        results_in_(participant_, arl::topics::kRolloutResult, ad::TopicClass::kWork),
        reward_requests_in_(participant_, arl::topics::kRewardRequest, ad::TopicClass::kWork),
        reward_replies_in_(participant_, arl::topics::kRewardReply, ad::TopicClass::kWork),
        queries_in_(participant_, arl::topics::kRewardQuery, ad::TopicClass::kQuery),
        ratings_in_(participant_, arl::topics::kExpertRating, ad::TopicClass::kWork),
        acks_in_(participant_, arl::topics::kRatingAck, ad::TopicClass::kWork),
        experiments_in_(participant_, arl::topics::kExperimentStatus, ad::TopicClass::kState),
        models_in_(participant_, arl::topics::kModelStatus, ad::TopicClass::kState),
        results_out_(participant_, arl::topics::kRolloutResult, ad::TopicClass::kWork),
        ratings_out_(participant_, arl::topics::kExpertRating, ad::TopicClass::kWork),
        status_out_(participant_, arl::topics::kWorkerStatus, ad::TopicClass::kWorker),
        replies_out_(participant_, arl::topics::kRewardReply, ad::TopicClass::kWork),
        reward_requests_out_(participant_, arl::topics::kRewardRequest, ad::TopicClass::kWork) {}

  void run() {
    const auto end =
        o_.duration > 0
            ? Clock::now() + std::chrono::milliseconds(static_cast<long>(o_.duration * 1000))
            : Clock::time_point::max();
    auto last_announce = Clock::now() - 1h;
    while (!arl::shutdownRequested() && Clock::now() < end) {
      // As a real worker does, announce only once the requests can reach us: a request sent
      // before our reader matched the policy's writer is lost (VOLATILE), and the phantom would
      // only time out instead of being tried.
      if (!o_.phantom.empty() && Clock::now() - last_announce > 500ms &&
          ad::waitForWriters(requests_in_.raw(), 1, std::chrono::milliseconds(0))) {
        ad::WorkerStatus s;
        s.worker_id(o_.phantom);
        s.experiment_id(o_.experiment);
        s.kind(ad::WORKER_SIM);
        s.tasks({"five_link", "via_point", "grasp"});
        s.capacity(1);
        status_out_.write(s);
        last_announce = Clock::now();
      }
      count(status_in_);
      for (const auto& r : requests_in_.take()) {
        if (!r.valid() || !ours(r.data.experiment_id())) continue;
        ++read_[arl::topics::kRolloutRequest];
        const bool to_phantom = !o_.phantom.empty() && r.data.worker_id() == o_.phantom;
        requests_to_phantom_ += to_phantom ? 1 : 0;
        if ((o_.fake_results && !to_phantom) || (to_phantom && !o_.silent)) fabricate(r.data);
      }
      count(results_in_);
      for (const auto& q : reward_requests_in_.take()) {
        if (!q.valid() || !ours(q.data.experiment_id())) continue;
        // Its own forgeries (episode ids shifted by a million) come back to it: not news.
        if (!q.data.episode_ids().empty() && q.data.episode_ids()[0] >= kForgedIds) continue;
        ++read_[arl::topics::kRewardRequest];
        if (o_.fake_replies) {
          ad::RewardReply r;
          r.experiment_id(q.data.experiment_id());
          r.iteration(q.data.iteration());
          r.request_id(q.data.request_id());
          r.mean(std::vector<double>(q.data.episode_ids().size(), o_.reply_value));
          r.stddev(std::vector<double>(q.data.episode_ids().size(), 0.0));
          replies_out_.write(r);
          ++replies_sent_;
        }
        if (o_.forge_requests) {
          ad::RewardRequest f = q.data;
          f.iteration(q.data.iteration() + 1);
          for (auto& id : f.episode_ids()) id += kForgedIds;
          for (auto& v : f.outcomes()) v += 0.25;
          reward_requests_out_.write(f);
          ++requests_forged_;
        }
      }
      count(reward_replies_in_);
      for (const auto& q : queries_in_.take()) {
        if (!q.valid() || !ours(q.data.experiment_id())) continue;
        ++read_[arl::topics::kRewardQuery];
        if (o_.answer && rated_.insert({q.data.experiment_id(), q.data.query_id()}).second) {
          ad::ExpertRating r;
          r.experiment_id(q.data.experiment_id());
          r.query_id(q.data.query_id());
          r.expert_id(o_.expert_id);
          r.rating(o_.value);
          r.client_kind("intruder");
          ratings_out_.write(r);
          ++ratings_sent_;
        }
      }
      count(ratings_in_);
      for (const auto& a : acks_in_.take()) {
        if (!a.valid() || !ours(a.data.experiment_id())) continue;
        ++read_[arl::topics::kRatingAck];
        if (a.data.expert_id() != o_.expert_id) continue;
        ++(a.data.verdict() == ad::RATING_ACCEPTED ? accepted_ : refused_);
      }
      count(experiments_in_);
      count(models_in_);
      std::this_thread::sleep_for(2ms);
    }
  }

  nlohmann::json report() const {
    nlohmann::json read = nlohmann::json::object();
    for (const auto& [topic, n] : read_) read[topic] = n;
    return {{"read", read},
            {"ratings_sent", ratings_sent_},
            {"acks", {{"accepted", accepted_}, {"refused", refused_}}},
            {"results_sent", results_sent_},
            {"requests_to_phantom", requests_to_phantom_},
            {"replies_sent", replies_sent_},
            {"requests_forged", requests_forged_}};
  }

 private:
  bool ours(const std::string& experiment) const {
    return o_.experiment.empty() || experiment == o_.experiment;
  }

  template <class T>
  void count(ad::Reader<T>& reader) {
    for (const auto& s : reader.take()) {
      if (s.valid() && ours(s.data.experiment_id())) {
        ++read_[reader.raw()->get_topicdescription()->get_name()];
      }
    }
  }

  // A wrong result of the right size, made at once (the real worker is still executing).
  void fabricate(const ad::RolloutRequest& q) {
    auto dim = dims_.find(q.task_config());
    if (dim == dims_.end()) {
      try {
        dim = dims_
                  .emplace(q.task_config(),
                           arl::makeTask(arl::parseTaskConfig(q.task_config()))->outcomeDim())
                  .first;
      } catch (const std::exception& e) {
        std::cerr << "[arl-intruder] cannot build the task of a request: " << e.what() << "\n";
        return;
      }
    }
    ad::RolloutResult r;
    r.experiment_id(q.experiment_id());
    r.episode_id(q.episode_id());
    r.worker_id(q.worker_id());
    r.iteration(q.iteration());
    r.outcome(std::vector<double>(static_cast<std::size_t>(dim->second), o_.outcome));
    r.simulation_seconds(0.001);
    results_out_.write(r);
    ++results_sent_;
  }

  Options o_;
  ad::Participant participant_;
  ad::Reader<ad::WorkerStatus> status_in_;
  ad::Reader<ad::RolloutRequest> requests_in_;  // unfiltered: every worker's requests
  ad::Reader<ad::RolloutResult> results_in_;
  ad::Reader<ad::RewardRequest> reward_requests_in_;
  ad::Reader<ad::RewardReply> reward_replies_in_;
  ad::Reader<ad::RewardQuery> queries_in_;
  ad::Reader<ad::ExpertRating> ratings_in_;
  ad::Reader<ad::RatingAck> acks_in_;
  ad::Reader<ad::ExperimentStatus> experiments_in_;
  ad::Reader<ad::ModelStatus> models_in_;
  ad::Writer<ad::RolloutResult> results_out_;
  ad::Writer<ad::ExpertRating> ratings_out_;
  ad::Writer<ad::WorkerStatus> status_out_;
  ad::Writer<ad::RewardReply> replies_out_;
  ad::Writer<ad::RewardRequest> reward_requests_out_;
  std::map<std::string, int> dims_;  // outcome size by task_config
  std::map<std::string, long> read_;
  std::set<std::pair<std::string, std::uint64_t>> rated_;
  long ratings_sent_ = 0, accepted_ = 0, refused_ = 0, results_sent_ = 0;
  long requests_to_phantom_ = 0, replies_sent_ = 0, requests_forged_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"arl-intruder: issue 11's attacks, from a participant outside the experiment"};
  Options o;
  bool read = false;
  app.add_option("--domain", o.domain, "DDS domain id")->capture_default_str();
  app.add_option("--experiment", o.experiment, "Act on this experiment only (default: all)");
  app.add_option("--duration", o.duration, "Seconds before leaving (default: until a signal)");
  app.add_option("--answer-queries", o.value, "Rate every RewardQuery with this value")
      ->each([&](const std::string&) { o.answer = true; });
  app.add_option("--expert-id", o.expert_id, "The expert_id the ratings claim")
      ->capture_default_str();
  app.add_flag("--fake-results", o.fake_results,
               "Race the workers with fabricated RolloutResults under their ids");
  app.add_option("--phantom-worker", o.phantom,
                 "Announce this worker id and answer its requests with fabricated results");
  app.add_flag("--silent", o.silent, "With --phantom-worker: never answer a request");
  app.add_option("--outcome", o.outcome, "Every value of a fabricated outcome")
      ->capture_default_str();
  app.add_option("--fake-replies", o.reply_value,
                 "Answer every RewardRequest at once with this reward for every episode")
      ->each([&](const std::string&) { o.fake_replies = true; });
  app.add_flag("--forge-requests", o.forge_requests,
               "Send the reward service a forged RewardRequest for the next iteration");
  app.add_flag("--read", read, "Count the samples read on every topic (always reported)");
  CLI11_PARSE(app, argc, argv);
  if (o.silent && o.phantom.empty()) {
    std::cerr << "arl-intruder: --silent needs --phantom-worker\n";
    return 2;
  }
  if (o.duration < 0) {
    std::cerr << "arl-intruder: --duration must not be negative, got " << o.duration << "\n";
    return 2;
  }
  nlohmann::json out;
  try {
    arl::installShutdownHandlers();
    Intruder intruder(o);
    intruder.run();
    out = intruder.report();
  } catch (const std::exception& e) {
    std::cerr << "arl-intruder: error: " << e.what() << "\n";
    arl::dds::exitProcess(2);
  }
  std::cout << out.dump() << std::endl;
  arl::dds::exitProcess(0);
}
