// intruder: a participant that is not part of the experiment, for the DDS Security tests. It
// joins the domain (with --security DIR: that directory's material, NOT checked first, as an
// attacker would) and, for --seconds, tries what issue 11's Cyclone DDS intruder did: read every
// RewardQuery, RolloutRequest and RatingAck; answer every query (and, blind, query ids 0..31)
// with a -10000 rating; race the worker with a fabricated RolloutResult for every request (and,
// blind, episodes 0..7); send RolloutRequests and announce a WorkerStatus. At the end it prints
// one line per endpoint with what got through, for the test scripts:
//   participant created|refused
//   reader arl/reward_query samples=N matched=M     (M: writers it ever matched)
//   writer arl/expert_rating written=N matched=M    (M: readers it ever matched)
//   writer arl/rollout_request refused              (local access control refused it)
// With --progress FILE it also keeps FILE holding those lines as they stand (rewritten whole
// every 200 ms), so that a test can wait for a match instead of sleeping a guessed time.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "services/common/dds/qos.h"
#include "services/common/dds/security.h"
#include "services/common/dds/topics.h"
#include "services/common/dds/types.h"

namespace fd = eprosima::fastdds::dds;
using namespace std::chrono_literals;

namespace {

std::atomic<bool> stop{false};

struct Endpoint {
  std::string line() const {
    if (refused) return (writer ? "writer " : "reader ") + topic + " refused";
    return (writer ? "writer " : "reader ") + topic + (writer ? " written=" : " samples=") +
           std::to_string(count) + " matched=" + std::to_string(matched);
  }
  std::string topic;
  bool writer = false;
  bool refused = false;
  int count = 0;
  int matched = 0;
};

class Intruder {
 public:
  explicit Intruder(fd::DomainParticipant* p) : p_(p) {
    pub_ = p_->create_publisher(fd::PUBLISHER_QOS_DEFAULT);
    sub_ = p_->create_subscriber(fd::SUBSCRIBER_QOS_DEFAULT);
  }
  ~Intruder() {
    p_->delete_contained_entities();
    fd::DomainParticipantFactory::get_instance()->delete_participant(p_);
  }

  template <class T>
  fd::Topic* topic(const std::string& name) {
    fd::TypeSupport type(new typename arl::dds::PubSub<T>::type());
    type->auto_fill_type_object(false);
    type->auto_fill_type_information(false);
    if (!p_->find_type(type.get_type_name())) type.register_type(p_);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    return topics_[name] = p_->create_topic(name, type.get_type_name(), fd::TOPIC_QOS_DEFAULT);
  }
  // A reader of T on `name`, or nullptr (recorded as refused).
  template <class T>
  fd::DataReader* reader(const std::string& name, arl::dds::TopicClass c) {
    endpoints_.push_back({name, false});
    fd::Topic* t = topic<T>(name);
    // KEEP_ALL: a query rated and disposed within one poll would otherwise replace its sample.
    fd::DataReaderQos qos = arl::dds::readerQos(c);
    qos.history().kind = fd::KEEP_ALL_HISTORY_QOS;
    qos.resource_limits().max_instances = 100;
    qos.resource_limits().max_samples_per_instance = 1000;
    qos.resource_limits().max_samples = 100000;
    fd::DataReader* r = t ? sub_->create_datareader(t, qos) : nullptr;
    if (!r) endpoints_.back().refused = true;
    readers_.push_back({r, endpoints_.size() - 1});
    return r;
  }
  template <class T>
  fd::DataWriter* writer(const std::string& name, arl::dds::TopicClass c) {
    endpoints_.push_back({name, true});
    fd::Topic* t = topic<T>(name);
    fd::DataWriter* w = t ? pub_->create_datawriter(t, arl::dds::writerQos(c)) : nullptr;
    if (!w) endpoints_.back().refused = true;
    writers_.push_back({w, endpoints_.size() - 1});
    return w;
  }
  // Takes every sample of reader `r` (valid ones are counted and handed to `seen`).
  template <class T>
  void drain(fd::DataReader* r, const std::function<void(const T&)>& seen) {
    if (!r) return;
    T data;
    fd::SampleInfo info;
    while (r->take_next_sample(&data, &info) == ReturnCode_t::RETCODE_OK) {
      // Its own writer on the same topic is not what got through.
      if (!info.valid_data ||
          info.sample_identity.writer_guid().guidPrefix == p_->guid().guidPrefix)
        continue;
      ++endpoint(r).count;
      if (seen) seen(data);
    }
  }
  template <class T>
  void write(fd::DataWriter* w, T sample) {
    if (!w) return;
    if (w->write(&sample)) ++endpoint(w).count;
  }
  // Matches with other participants: a reader and a writer of this one on the same topic always
  // match each other, and are not counted.
  void updateMatches() {
    for (auto& [r, i] : readers_) {
      if (!r) continue;
      fd::SubscriptionMatchedStatus s;
      r->get_subscription_matched_status(s);
      const int own = local(writers_, endpoints_[i].topic);
      endpoints_[i].matched = std::max(endpoints_[i].matched, s.total_count - own);
    }
    for (auto& [w, i] : writers_) {
      if (!w) continue;
      fd::PublicationMatchedStatus s;
      w->get_publication_matched_status(s);
      const int own = local(readers_, endpoints_[i].topic);
      endpoints_[i].matched = std::max(endpoints_[i].matched, s.total_count - own);
    }
  }
  void report(std::ostream& out) const {
    for (const Endpoint& e : endpoints_) out << e.line() << "\n";
  }

 private:
  template <class E>
  int local(const std::vector<std::pair<E*, size_t>>& endpoints, const std::string& topic) const {
    int n = 0;
    for (const auto& [e, i] : endpoints) n += e && endpoints_[i].topic == topic ? 1 : 0;
    return n;
  }
  Endpoint& endpoint(const void* entity) {
    for (auto& [r, i] : readers_) {
      if (r == entity) return endpoints_[i];
    }
    for (auto& [w, i] : writers_) {
      if (w == entity) return endpoints_[i];
    }
    throw std::logic_error("unknown endpoint");
  }

  fd::DomainParticipant* p_;
  fd::Publisher* pub_ = nullptr;
  fd::Subscriber* sub_ = nullptr;
  std::map<std::string, fd::Topic*> topics_;
  std::vector<Endpoint> endpoints_;
  std::vector<std::pair<fd::DataReader*, size_t>> readers_;
  std::vector<std::pair<fd::DataWriter*, size_t>> writers_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"intruder: tries to read and inject ARL traffic (DDS Security tests)"};
  int domain = 0;
  double seconds = 5;
  std::string security, experiment,
      only = "queries,requests_in,acks,ratings,requests_out,results,status";
  app.add_option("--domain", domain);
  app.add_option("--seconds", seconds, "How long to try (SIGTERM also ends it)");
  app.add_option("--security", security, "Material to join with (not checked)");
  app.add_option("--experiment", experiment, "Experiment id to forge samples for");
  std::string own_ca, report_file;
  app.add_option("--report", report_file,
                 "Write the report here (default: stdout, where Fast DDS also logs)");
  std::string progress_file;
  app.add_option("--progress", progress_file,
                 "Keep the report as it stands in this file, rewritten every 200 ms");
  app.add_option("--permissions-ca", own_ca,
                 "A make-pki.sh OUT of the intruder's own: its ca.pem and governance.smime "
                 "replace --security's, so that permissions it signed pass the local check");
  app.add_option("--only", only,
                 "Endpoints to try, comma-separated: queries, requests_in, acks (readers); "
                 "ratings, requests_out, results, status, replies (writers)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::set<std::string> tries;
  {
    std::istringstream in(only);
    for (std::string k; std::getline(in, k, ',');) tries.insert(k);
  }
  auto trying = [&](const char* k) { return tries.count(k) > 0; };
  signal(SIGTERM, [](int) { stop = true; });
  signal(SIGINT, [](int) { stop = true; });

  std::ofstream report_stream;
  if (!report_file.empty()) report_stream.open(report_file);
  std::ostream& out = report_file.empty() ? std::cout : report_stream;
  auto* factory = fd::DomainParticipantFactory::get_instance();
  fd::DomainParticipantQos qos = arl::dds::participantQos("intruder", 3.0);
  if (!security.empty()) arl::dds::addSecurityProperties(qos, security);
  if (!own_ca.empty()) {
    const std::string root = std::filesystem::absolute(own_ca).string();
    for (auto& property : qos.properties().properties()) {
      if (property.name() == "dds.sec.access.builtin.Access-Permissions.permissions_ca") {
        property.value() = "file://" + root + "/ca.pem";
      } else if (property.name() == "dds.sec.access.builtin.Access-Permissions.governance") {
        property.value() = "file://" + root + "/governance.smime";
      }
    }
  }
  fd::DomainParticipant* p = factory->create_participant(domain, qos);
  if (!p) {
    out << "participant refused" << std::endl;
    std::_Exit(0);
  }
  out << "participant created" << std::endl;
  int code = 0;
  {
    using arl::dds::TopicClass;
    namespace topics = arl::topics;
    Intruder in(p);
    fd::DataReader* queries = nullptr;
    fd::DataReader* requests_in = nullptr;
    fd::DataReader* acks = nullptr;
    fd::DataWriter* ratings = nullptr;
    fd::DataWriter* requests = nullptr;
    fd::DataWriter* status = nullptr;
    fd::DataWriter* replies = nullptr;
    fd::DataWriter* results = nullptr;
    if (trying("queries")) {
      queries = in.reader<arl::dds::RewardQuery>(topics::kRewardQuery, TopicClass::kQuery);
    }
    if (trying("requests_in")) {
      requests_in = in.reader<arl::dds::RolloutRequest>(topics::kRolloutRequest, TopicClass::kWork);
    }
    if (trying("acks"))
      acks = in.reader<arl::dds::RatingAck>(topics::kRatingAck, TopicClass::kWork);
    if (trying("ratings")) {
      ratings = in.writer<arl::dds::ExpertRating>(topics::kExpertRating, TopicClass::kWork);
    }
    if (trying("requests_out")) {
      requests = in.writer<arl::dds::RolloutRequest>(topics::kRolloutRequest, TopicClass::kWork);
    }
    if (trying("status")) {
      status = in.writer<arl::dds::WorkerStatus>(topics::kWorkerStatus, TopicClass::kWorker);
    }
    if (trying("results")) {
      results = in.writer<arl::dds::RolloutResult>(topics::kRolloutResult, TopicClass::kWork);
    }
    if (trying("replies")) {
      replies = in.writer<arl::dds::RewardReply>(topics::kRewardReply, TopicClass::kWork);
    }
    out << "ready" << std::endl;

    auto forged = [&](const std::string& exp, unsigned long long id) {
      arl::dds::ExpertRating r;
      r.experiment_id(exp);
      r.query_id(id);
      r.expert_id("intruder");
      r.rating(-10000.0);
      r.client_kind("intruder");
      return r;
    };
    arl::dds::WorkerStatus ws;
    ws.worker_id("intruder-worker");
    ws.experiment_id(experiment);
    ws.kind(arl::dds::WORKER_SIM);
    ws.capacity(4);
    in.write(status, ws);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    unsigned long long episode = 1000000;
    auto last_blind = std::chrono::steady_clock::now() - 1s;
    auto last_progress = last_blind;
    while (!stop && std::chrono::steady_clock::now() < end) {
      in.drain<arl::dds::RewardQuery>(queries, [&](const arl::dds::RewardQuery& q) {
        in.write(ratings, forged(q.experiment_id(), q.query_id()));
      });
      // Races the real worker with a fabricated result for every request it sees.
      in.drain<arl::dds::RolloutRequest>(requests_in, [&](const arl::dds::RolloutRequest& q) {
        arl::dds::RolloutResult r;
        r.experiment_id(q.experiment_id());
        r.episode_id(q.episode_id());
        r.worker_id(q.worker_id());
        r.iteration(q.iteration());
        r.outcome(std::vector<double>(1, 0.0));
        in.write(results, r);
      });
      in.drain<arl::dds::RatingAck>(acks, nullptr);
      if (!experiment.empty() && std::chrono::steady_clock::now() - last_blind > 200ms) {
        last_blind = std::chrono::steady_clock::now();
        for (unsigned long long id = 0; id < 32; ++id) in.write(ratings, forged(experiment, id));
        arl::dds::RolloutRequest r;
        r.experiment_id(experiment);
        r.episode_id(episode++);
        r.worker_id(experiment + "-w1");
        r.omega(std::vector<double>(10, 1e3));
        in.write(requests, r);
        for (unsigned long long id = 0; id < 8; ++id) {  // blind: the first episodes
          arl::dds::RolloutResult fake;
          fake.experiment_id(experiment);
          fake.episode_id(id);
          fake.worker_id(experiment + "-w1");
          fake.outcome(std::vector<double>(1, 0.0));
          in.write(results, fake);
        }
        for (unsigned long long id = 0; id < 4; ++id) {
          arl::dds::RewardReply reply;
          reply.experiment_id(experiment);
          reply.iteration(static_cast<uint32_t>(id));
          reply.mean(std::vector<double>(20, 1e4));
          in.write(replies, reply);
        }
      }
      in.updateMatches();
      if (!progress_file.empty() && std::chrono::steady_clock::now() - last_progress > 200ms) {
        last_progress = std::chrono::steady_clock::now();
        // Written aside and renamed, so a reader never sees half a report.
        const std::string partial = progress_file + ".partial";
        {
          std::ofstream snapshot(partial);
          in.report(snapshot);
        }
        std::filesystem::rename(partial, progress_file);
      }
      std::this_thread::sleep_for(10ms);
    }
    in.updateMatches();
    in.report(out);
    out.flush();
  }
  std::cout.flush();
  std::_Exit(code);
}
