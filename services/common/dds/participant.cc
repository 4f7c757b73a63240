#include "services/common/dds/participant.h"

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include <fastdds/dds/log/Log.hpp>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "arlTypeObject.h"
#include "services/common/dds/security.h"
#include "services/common/dds/worker_filter.h"

namespace arl::dds {

Participant::Participant(int domain, const std::string& name, double lease_seconds)
    : Participant(domain, name, std::string(), lease_seconds) {}

Participant::Participant(int domain, const std::string& name, const std::string& security_dir,
                         double lease_seconds)
    : name_(name), security_dir_(security_dir) {
  // The DDSSQL content filter (workers read only their own requests) needs the TypeObjects.
  static const bool registered = (registerarlTypes(), true);
  (void)registered;
  auto* factory = fd::DomainParticipantFactory::get_instance();
  fd::DomainParticipantQos qos = participantQos(name, lease_seconds);
  if (secure()) {
    // Fast DDS reports bad security material only as an initialization error: check first.
    const SecurityIdentity id = checkSecurityFiles(security_dir_);
    addSecurityProperties(qos, security_dir_);
    // Said once per process, so that an operator (or `docker logs`) can tell a secured service
    // from one started without --security.
    std::cerr << "[" << name << "] DDS Security on: identity " << id.subject << " (valid until "
              << id.not_after << ")\n";
  }
  participant_ = factory->create_participant(domain, qos);
  if (!participant_) {
    throw std::runtime_error(
        "DDS: cannot create participant '" + name + "' on domain " + std::to_string(domain) +
        (secure() ? " with --security " + security_dir_ +
                        " (the files passed their checks; Fast DDS's log above says more)"
                  : ""));
  }
  // Every participant knows the worker filter: writers then filter before sending.
  static WorkerFilterFactory worker_filter;  // outlives every participant
  participant_->register_content_filter_factory(kWorkerFilterClass, &worker_filter);
  publisher_ = participant_->create_publisher(fd::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fd::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    factory->delete_participant(participant_);
    throw std::runtime_error("DDS: cannot create publisher/subscriber for '" + name + "'");
  }
}

namespace {

std::atomic<long long> deletion_limit_ms{0};  // 0: no watch (leaveIfDeletionHangs)

// Watches one deletion from a thread of its own; see leaveIfDeletionHangs.
class DeletionWatch {
 public:
  DeletionWatch(const std::string& name, std::chrono::milliseconds limit, int code)
      : thread_([this, name, limit, code] {
          std::unique_lock<std::mutex> lock(mutex_);
          if (done_cv_.wait_for(lock, limit, [this] { return done_; })) return;
          std::cerr << "[" << name << "] Fast DDS did not delete this participant within "
                    << limit.count() / 1000.0
                    << " s (a deadlock inside Fast DDS 2.9.1): leaving without it\n";
          std::cout.flush();
          std::cerr.flush();
          std::fflush(nullptr);
          std::_Exit(code);
        }) {}
  ~DeletionWatch() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    done_cv_.notify_all();
    thread_.join();
  }
  DeletionWatch(const DeletionWatch&) = delete;
  DeletionWatch& operator=(const DeletionWatch&) = delete;

 private:
  std::mutex mutex_;
  std::condition_variable done_cv_;
  bool done_ = false;
  std::thread thread_;  // last: started once the members it uses exist
};

}  // namespace

void leaveIfDeletionHangs(std::chrono::milliseconds limit) { deletion_limit_ms = limit.count(); }

Participant::~Participant() {
  std::optional<DeletionWatch> watch;
  if (const long long limit = deletion_limit_ms.load(); limit > 0) {
    watch.emplace(name_, std::chrono::milliseconds(limit), std::uncaught_exceptions() > 0 ? 2 : 0);
  }
  participant_->delete_contained_entities();
  fd::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fd::Topic* Participant::createTopic(const std::string& name, const std::string& type) {
  fd::Topic* t = participant_->create_topic(name, type, fd::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("DDS: cannot create topic '" + name + "'");
  return t;
}

fd::ContentFilteredTopic* Participant::filteredTopic(fd::Topic* related, const std::string& name,
                                                     const std::string& expression,
                                                     const std::vector<std::string>& parameters,
                                                     const char* filter_class) {
  fd::ContentFilteredTopic* t = participant_->create_contentfilteredtopic(name, related, expression,
                                                                          parameters, filter_class);
  if (!t) {
    throw std::runtime_error("DDS: cannot create content filter '" + expression + "' on '" +
                             related->get_name() + "'");
  }
  return t;
}

fd::DataWriter* Participant::createWriter(fd::Topic* topic, TopicClass c,
                                          fd::DataWriterListener* listener) {
  fd::DataWriterQos qos = writerQos(c);
  // A profile of the class's name in the loaded XML replaces the compiled-in preset.
  publisher_->get_datawriter_qos_from_profile(profileName(c), qos);
  fd::DataWriter* w = publisher_->create_datawriter(
      topic, qos, listener,
      listener ? fd::StatusMask::publication_matched() : fd::StatusMask::all());
  if (!w) throw std::runtime_error(grantHint("writer", topic->get_name()));
  return w;
}

fd::DataReader* Participant::createReader(fd::TopicDescription* topic, TopicClass c,
                                          fd::DataReaderListener* listener) {
  fd::DataReaderQos qos = readerQos(c);
  subscriber_->get_datareader_qos_from_profile(profileName(c), qos);
  fd::DataReader* r = subscriber_->create_datareader(
      topic, qos, listener,
      listener ? fd::StatusMask::subscription_matched() : fd::StatusMask::all());
  if (!r) throw std::runtime_error(grantHint("reader", topic->get_name()));
  return r;
}

std::string Participant::grantHint(const std::string& what, const std::string& topic) const {
  std::string m = "DDS: cannot create " + what + " on '" + topic + "'";
  if (secure()) {
    m += ": does " + security_dir_ + "/permissions.smime grant " +
         (what == "writer" ? "publish" : "subscribe") + " on '" + topic +
         "'? (each role may use only its own topics: deploy/security/make-pki.sh)";
  }
  return m;
}

void exitProcess(int code) {
  eprosima::fastdds::dds::Log::Flush();
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  std::_Exit(code);
}

bool waitForReaders(fd::DataWriter* writer, int count, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    fd::PublicationMatchedStatus s;
    writer->get_publication_matched_status(s);
    if (s.current_count >= count) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool waitForWriters(fd::DataReader* reader, int count, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    fd::SubscriptionMatchedStatus s;
    reader->get_subscription_matched_status(s);
    if (s.current_count >= count) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void DataWaiter::attach(fd::DataReader* reader) {
  fd::StatusCondition& c = reader->get_statuscondition();
  c.set_enabled_statuses(fd::StatusMask::data_available());
  waitset_.attach_condition(c);
}

void DataWaiter::wait(std::chrono::milliseconds timeout) {
  fd::ConditionSeq active;
  waitset_.wait(active,
                eprosima::fastrtps::Duration_t(static_cast<double>(timeout.count()) / 1000.0));
}

}  // namespace arl::dds
